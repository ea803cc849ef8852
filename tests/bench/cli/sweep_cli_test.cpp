// End-to-end tests of `famcbench sweep` and `famcbench merge` (FAMC_CLI_PATH)
// on slices of the Faerie MD2 model: exit statuses, refusing to overwrite,
// progress lines, and a SIGINT that keeps the finished points for --resume.
#include <chrono>
#include <filesystem>
#include <signal.h>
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

using famc::test::FaerieConfig;

RunResult Sweep(const ScratchDir& dir, const std::string& args) { return dir.Exec(FAMC_CLI_PATH, "sweep " + args); }

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ScratchDir::Slurp(path)); }

}  // namespace

TEST_CASE("sweep cli: writes results and one progress line per point when stderr is a file", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4, 6]"));
  const RunResult r = Sweep(dir, "'" + cfg + "' -o '" + dir.Path("out.json") + "' --jobs 2");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Catch::Contains("[1/3] "));
  CHECK_THAT(r.err, Catch::Contains("[3/3] "));
  CHECK_THAT(r.err, Catch::Contains(" bytes, "));
  CHECK_THAT(r.err, Catch::Contains(" kbps, kg "));
  const nlohmann::json j = ReadJson(dir.Path("out.json"));
  CHECK(j["schema"]["name"] == "famcbench-results");
  REQUIRE(j["points"].size() == 3);
  CHECK(j["points"][1]["swept"]["value"] == 4);
  CHECK(j["points"][2]["descriptor"].get<std::string>().rfind("lift:qCoord=6,", 0) == 0);
}

TEST_CASE("sweep cli: an existing output without --resume exits 2 and is left unchanged", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4]"));
  const std::string out = dir.Write("out.json", "mine");
  const RunResult r = Sweep(dir, "'" + cfg + "' -o '" + out + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("use --resume"));
  CHECK(ScratchDir::Slurp(out) == "mine");
}

TEST_CASE("sweep cli: config errors exit 2 naming the key path and write no output", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4, 99]"));
  const RunResult r = Sweep(dir, "'" + cfg + "' -o '" + dir.Path("out.json") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("c.json: coders[1].ladder.qCoord[1]"));
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
  const RunResult shard = Sweep(dir, "'" + cfg + "' -o '" + dir.Path("out.json") + "' --shard 3/2");
  CHECK(shard.exit_status == 2);
  CHECK_THAT(shard.err, Catch::Contains("--shard '3/2'"));
}

TEST_CASE("sweep cli: SIGINT keeps the finished points and --resume completes the sweep", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[1, 2, 3, 4, 5, 6, 7, 8]", 100));
  const std::string out = dir.Path("out.json");
  const std::string err_path = dir.Path("sigint_stderr.txt");
  const pid_t pid = dir.Spawn(FAMC_CLI_PATH, {"sweep", cfg, "-o", out}, "sigint_stderr.txt");
  REQUIRE(pid > 0);
  // Wait for the first saved point (at most 120 s), then interrupt.
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(out) && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  REQUIRE(fs::exists(out));
  REQUIRE(::kill(pid, SIGINT) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  const std::string err = ScratchDir::Slurp(err_path);
  INFO(err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGINT);
  CHECK_THAT(err, Catch::Contains("points saved in"));
  CHECK_THAT(err, Catch::Contains("--resume"));
  const size_t saved = ReadJson(out)["points"].size();
  CHECK(saved >= 1);
  CHECK(saved < 9);

  const RunResult resumed = Sweep(dir, "'" + cfg + "' -o '" + out + "' --resume");
  INFO(resumed.err);
  REQUIRE(resumed.exit_status == 0);
  CHECK_THAT(resumed.err, Catch::Contains(std::to_string(saved) + " of 9 points already there"));
  CHECK(ReadJson(out)["points"].size() == 9);
}

TEST_CASE("sweep cli: a second sweep or merge into an output being written exits 2 naming it", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  // About 3 s (Release) to 10 s (ASan) of points; killed once the others were refused.
  const std::string cfg =
      dir.Write("c.json", FaerieConfig("[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]", 198));
  const std::string out = dir.Path("out.json");
  const std::string lock = dir.Path(".out.json.lock");
  REQUIRE(Sweep(dir, "'" + cfg + "' -o '" + dir.Path("other.json") + "' --filter 'faerie/none'").exit_status == 0);
  const pid_t a = dir.Spawn(FAMC_CLI_PATH, {"sweep", cfg, "-o", out, "--filter", "faerie/lift"}, "a_stderr.txt");
  REQUIRE(a > 0);
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(lock) && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(fs::exists(lock));
  const std::string held = "another process (pid " + std::to_string(a) + ") is writing it";
  // A fresh sweep, a resumed one with another --filter, and a merge: all refused before any work.
  for (const std::string& args :
       {"sweep '" + cfg + "' -o '" + out + "'", "sweep '" + cfg + "' -o '" + out + "' --resume --filter 'faerie/none'",
        "merge '" + dir.Path("other.json") + "' -o '" + out + "'"}) {
    const RunResult r = dir.Exec(FAMC_CLI_PATH, args);
    INFO(args << "\n" << r.err);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(out + ": " + held) && Catch::Contains(lock));
  }
  int status = 0;
  INFO(ScratchDir::Slurp(dir.Path("a_stderr.txt")));
  REQUIRE(::waitpid(a, &status, WNOHANG) == 0);  // still running: the refusals above were the lock's
  REQUIRE(::kill(a, SIGKILL) == 0);
  REQUIRE(::waitpid(a, &status, 0) == a);
  // SIGKILL leaves the lock file, not the lock: the kernel released it.
  CHECK(fs::exists(lock));
  const RunResult c = Sweep(dir, "'" + cfg + "' -o '" + out + "' --resume --filter 'faerie/none'");
  INFO(c.err);
  CHECK(c.exit_status == 0);
  CHECK_FALSE(fs::exists(lock));  // removed by the holder that ends normally
  const nlohmann::json j = ReadJson(out);
  CHECK(j["points"][0]["descriptor"] == "none");
}

TEST_CASE("merge cli: shards merge and different configs exit 2 naming the field unless --force", "[cli]") {
  ScratchDir dir("famc_sweep_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4, 6]"));
  for (int i = 1; i <= 2; ++i) {
    // Built with += : GCC 12's -Wrestrict misfires on the one long + chain.
    const std::string shard = std::to_string(i);
    std::string args = "'" + cfg;
    args += "' -o '" + dir.Path("s" + shard + ".json");
    args += "' --shard " + shard + "/2";
    const RunResult r = Sweep(dir, args);
    INFO(r.err);
    REQUIRE(r.exit_status == 0);
  }
  RunResult m = dir.Exec(FAMC_CLI_PATH, "merge '" + dir.Path("s1.json") + "' '" + dir.Path("s2.json") + "' -o '" +
                                            dir.Path("all.json") + "'");
  INFO(m.err);
  REQUIRE(m.exit_status == 0);
  const nlohmann::json all = ReadJson(dir.Path("all.json"));
  REQUIRE(all["points"].size() == 3);
  CHECK(all["provenance"]["shard"] == "merged");
  CHECK(all["points"][0]["descriptor"] == "none");

  const std::string other = dir.Write("d.json", FaerieConfig("[5]"));
  REQUIRE(Sweep(dir, "'" + other + "' -o '" + dir.Path("d_out.json") + "'").exit_status == 0);
  m = dir.Exec(FAMC_CLI_PATH,
               "merge '" + dir.Path("all.json") + "' '" + dir.Path("d_out.json") + "' -o '" + dir.Path("x.json") + "'");
  CHECK(m.exit_status == 2);
  CHECK_THAT(m.err, Catch::Contains("provenance.config_sha256"));
  CHECK_FALSE(fs::exists(dir.Path("x.json")));
  m = dir.Exec(FAMC_CLI_PATH, "merge '" + dir.Path("all.json") + "' '" + dir.Path("d_out.json") + "' -o '" +
                                  dir.Path("x.json") + "' --force");
  INFO(m.err);
  CHECK(m.exit_status == 0);
  // The shared none point has identical figures in both; lift 4, 5, 6 are distinct.
  CHECK(ReadJson(dir.Path("x.json"))["points"].size() == 4);
}
