// Fault injection into `famcbench sweep` (FAMC_CLI_PATH): a small Faerie
// sweep killed many times at random moments (SIGKILL, or SIGTERM which the
// sweep handles), resumed each time with --resume. After every kill the
// results file must be absent, the one before the kill, or a valid complete
// results file whose points are a subset of the uninterrupted run's with the
// same figures; the last --resume must end with every point exactly once.
// The random seed is printed; FAMC_FAULT_SEED=<n> replays a run.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <sys/wait.h>
#include <thread>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/cli/sweep_config.h"

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kKills = 30;
constexpr unsigned kDefaultSeed = 20240619;

// A point's figures: everything but what differs run to run.
Json Figures(Json point) {
  point.erase("timings");
  point.erase("peak_rss_bytes");
  return point;
}

std::string Identity(const Json& point) {
  return point["sequence"].get<std::string>() + "|" + point["descriptor"].get<std::string>();
}

// Checks a results text against the uninterrupted run: valid JSON of the
// results schema, every point once, each equal to the reference's. Returns
// the number of points.
size_t CheckPartial(const std::string& text, const std::map<std::string, Json>& reference,
                    const Json& reference_sequences) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const std::exception& e) {
    FAIL("the results file is not valid JSON (" << text.size() << " bytes): " << e.what());
  }
  REQUIRE(j["schema"]["name"] == "famcbench-results");
  std::set<std::string> seen;
  for (const Json& p : j["points"]) {
    const std::string id = Identity(p);
    INFO("point " << id);
    CHECK(seen.insert(id).second);
    REQUIRE(reference.count(id) == 1);
    CHECK(Figures(p) == reference.at(id));
  }
  if (!j["points"].empty()) CHECK(j["sequences"] == reference_sequences);
  return seen.size();
}

}  // namespace

TEST_CASE("sweep fault injection: random SIGKILL/SIGTERM and --resume give the uninterrupted figures", "[cli][fault]") {
  const char* env_seed = std::getenv("FAMC_FAULT_SEED");
  const unsigned seed = env_seed != nullptr ? static_cast<unsigned>(std::strtoul(env_seed, nullptr, 10)) : kDefaultSeed;
  std::cout << "sweep fault injection: seed " << seed << " (FAMC_FAULT_SEED=" << seed << " replays it)" << std::endl;
  INFO("seed " << seed);
  std::mt19937 rng(seed);

  ScratchDir dir("famc_sweep_fault");
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4, 5, 6, 8]", 12));
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult ref = dir.Exec(FAMC_CLI_PATH, "sweep '" + cfg + "' -o '" + dir.Path("ref.json") + "'");
  const double full_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  INFO(ref.err);
  REQUIRE(ref.exit_status == 0);
  const Json ref_json = Json::parse(ScratchDir::Slurp(dir.Path("ref.json")));
  std::map<std::string, Json> reference;
  for (const Json& p : ref_json["points"]) reference[Identity(p)] = Figures(p);
  REQUIRE(reference.size() == 5);

  const std::string out = dir.Path("out.json");
  std::string previous;  // the file before the current run ("" = absent)
  size_t previous_points = 0;
  int complete_rounds = 0, unchanged = 0, partial = 0;
  // Up to one uninterrupted run: kills before, during and after the
  // points and their saves (a run with points already saved is shorter).
  std::uniform_real_distribution<double> delay_ms(0, full_ms);
  for (int kill = 0; kill < kKills; ++kill) {
    const int sig = rng() % 2 == 0 ? SIGKILL : SIGTERM;
    const double delay = delay_ms(rng);
    INFO("kill " << kill << ": signal " << sig << " after " << delay << " ms");
    const pid_t pid = dir.Spawn(FAMC_CLI_PATH, {"sweep", cfg, "-o", out, "--resume"}, "stderr_run.txt");
    REQUIRE(pid > 0);
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay));
    ::kill(pid, sig);  // a zombie if it already ended: harmless
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    INFO("stderr: " << ScratchDir::Slurp(dir.Path("stderr_run.txt")));
    // Killed, or ended by itself: done (0) or interrupted by the handled SIGTERM (128 + 15).
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == sig;
    const bool ended = WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 128 + SIGTERM);
    CHECK((killed || ended));

    std::error_code ec;
    if (!fs::exists(out, ec)) {
      CHECK(previous.empty());  // a results file once written never disappears
      ++unchanged;
      continue;
    }
    const std::string now = ScratchDir::Slurp(out);
    if (now == previous) {
      ++unchanged;
      continue;
    }
    const size_t points = CheckPartial(now, reference, ref_json["sequences"]);
    CHECK(points >= previous_points);  // a finished point is never lost
    previous = now;
    previous_points = points;
    if (points < reference.size()) ++partial;
    if (points == reference.size()) {
      // Complete: start again from nothing, for more kills in every phase.
      ++complete_rounds;
      fs::remove(out);
      previous.clear();
      previous_points = 0;
    }
  }
  // The last round to the end.
  const RunResult last = dir.Exec(FAMC_CLI_PATH, "sweep '" + cfg + "' -o '" + out + "' --resume");
  INFO(last.err);
  REQUIRE(last.exit_status == 0);
  CHECK(CheckPartial(ScratchDir::Slurp(out), reference, ref_json["sequences"]) == reference.size());
  // Only what a SIGKILL in the middle of a save leaves: hidden temporaries
  // (and the lock file of a killed holder, removed by the next holder).
  for (const auto& e : fs::directory_iterator(dir.Path(""))) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".out.json.", 0) == 0) CHECK(name.ends_with(".tmp"));
  }
  std::cout << "sweep fault injection: " << kKills << " kills: " << unchanged << " left the file as it was, " << partial
            << " a partial file, " << complete_rounds << " a complete one; uninterrupted run " << full_ms << " ms"
            << std::endl;
}
