// End-to-end tests of what famcbench does to the files at its outputs
// (docs/hostile_input.md, "Output files"): a failed decode keeps every old
// frame, stale frames are refused or removed, a folder as -o is named as
// such, long names work, symlinks are written through.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "codec/io/animation_io.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/cli/sweep_config.h"
#include "tests/codec/io/io_test_util.h"

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;

RunResult Cli(const ScratchDir& dir, const std::string& args) { return dir.Exec(FAMC_CLI_PATH, args); }

// `name`.famc: a `frames`-frame synthetic animation coded with `none`.
std::string Stream(const ScratchDir& dir, const std::string& name, int frames) {
  fs::create_directories(dir.Path(name + "_in"));
  REQUIRE(famc::WriteAnimation(famc::testing::SmallAnimation(frames), dir.Path(name + "_in/f_%d.obj")).ok());
  const std::string out = dir.Path(name + ".famc");
  const RunResult r = Cli(dir, "encode '" + dir.Path(name + "_in/f_%d.obj") + "' -o '" + out + "' --coder none");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  return out;
}

// Name -> content of every file in `folder` (hidden ones too; folders as "<dir>").
std::map<std::string, std::string> Snapshot(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(folder))
    files[e.path().filename().string()] = e.is_directory() ? "<dir>" : ScratchDir::Slurp(e.path().string());
  return files;
}

}  // namespace

TEST_CASE("output cli: a failed decode to an OBJ pattern leaves every old frame intact", "[cli]") {
  ScratchDir dir("famc_output_cli");
  const std::string s = Stream(dir, "s", 10);
  fs::create_directories(dir.Path("out"));
  for (int k = 1; k <= 10; ++k)
    if (k != 4) dir.Write("out/f_" + std::to_string(k) + ".obj", "old frame " + std::to_string(k));
  fs::create_directories(dir.Path("out/f_4.obj"));
  const auto before = Snapshot(dir.Path("out"));
  const RunResult r = Cli(dir, "decode '" + s + "' -o '" + dir.Path("out/f_%d.obj") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains(dir.Path("out/f_4.obj") + ": is a folder"));
  CHECK(Snapshot(dir.Path("out")) == before);  // f_1..f_3 too; no temporary, no backup
}

TEST_CASE("output cli: stale frames beyond the decoded ones exit 2 naming them, --remove-stale removes them", "[cli]") {
  ScratchDir dir("famc_output_cli");
  const std::string s10 = Stream(dir, "s10", 10);
  const std::string s20 = Stream(dir, "s20", 20);
  fs::create_directories(dir.Path("out"));
  const std::string pattern = dir.Path("out/f_%d.obj");
  REQUIRE(Cli(dir, "decode '" + s20 + "' -o '" + pattern + "'").exit_status == 0);
  const auto twenty = Snapshot(dir.Path("out"));
  REQUIRE(twenty.size() == 20);

  const RunResult refused = Cli(dir, "decode '" + s10 + "' -o '" + pattern + "'");
  CHECK(refused.exit_status == 2);
  CHECK_THAT(refused.err, Catch::Contains("10 older frame files outside the 10 frames written") &&
                              Catch::Contains(dir.Path("out/f_11.obj")) && Catch::Contains(dir.Path("out/f_20.obj")) &&
                              Catch::Contains("--remove-stale"));
  CHECK(Snapshot(dir.Path("out")) == twenty);
  const RunResult convert = Cli(dir, "convert '" + s10 + "' '" + pattern + "'");
  CHECK(convert.exit_status == 2);
  CHECK_THAT(convert.err, Catch::Contains("--remove-stale"));

  const RunResult removed = Cli(dir, "decode '" + s10 + "' -o '" + pattern + "' --remove-stale");
  INFO(removed.err);
  REQUIRE(removed.exit_status == 0);
  CHECK(Snapshot(dir.Path("out")).size() == 10);
  for (const std::string& input : {pattern, dir.Path("out")}) {
    const auto back = famc::ReadAnimation(input);
    REQUIRE(back.ok());
    CHECK(back->positions() == famc::testing::SmallAnimation(10).positions());
  }
}

TEST_CASE("output cli: -o naming an existing folder says so in every command", "[cli]") {
  ScratchDir dir("famc_output_cli");
  const std::string s = Stream(dir, "s", 3);
  const std::string folder = dir.Path("out.famc");
  fs::create_directories(folder);
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4]"));
  dir.Write("r.json", "{}");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"encode '" + s + "' -o '" + folder + "' --coder none", ": is a folder; the output must be a file"},
      {"decode '" + s + "' -o '" + folder + "'", ": is a folder; name the frame files in it with a printf pattern"},
      {"convert '" + s + "' '" + folder + "'", ": is a folder; name the frame files in it with a printf pattern"},
      {"sweep '" + cfg + "' -o '" + folder + "'", ": is a folder; the output must be a file"},
      {"merge '" + dir.Path("r.json") + "' -o '" + folder + "'", ": is a folder; the output must be a file"}};
  for (const auto& [args, message] : cases) {
    const RunResult r = Cli(dir, args);
    INFO(args << "\n" << r.err);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(folder + message));
  }
  CHECK(fs::is_empty(folder));
}

TEST_CASE("output cli: output names of 246 to 255 bytes work in encode, decode and sweep", "[cli]") {
  ScratchDir dir("famc_output_cli");
  const std::string s = Stream(dir, "s", 3);
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4]", 8));
  for (const size_t length : {246, 251, 255}) {
    const std::string stem(length - 5, 'o');
    const std::string famc = dir.Path(stem + ".famc"), pc2 = dir.Path(stem + ".pc2"), json = dir.Path(stem + ".json");
    RunResult r = Cli(dir, "encode '" + s + "' -o '" + famc + "' --coder none");
    INFO(r.err);
    CHECK(r.exit_status == 0);
    r = Cli(dir, "decode '" + famc + "' -o '" + pc2 + "'");
    CHECK(r.exit_status == 0);
    r = Cli(dir, "sweep '" + cfg + "' -o '" + json + "' --filter 'faerie/none'");
    CHECK(r.exit_status == 0);
    r = Cli(dir, "sweep '" + cfg + "' -o '" + json + "' --resume");  // the lock name too is within NAME_MAX
    CHECK(r.exit_status == 0);
    CHECK(nlohmann::json::parse(ScratchDir::Slurp(json))["points"].size() == 2);
  }
}

TEST_CASE("output cli: a symlink as output is written through, also a dangling one", "[cli]") {
  ScratchDir dir("famc_output_cli");
  const std::string s = Stream(dir, "s", 3);
  fs::create_directories(dir.Path("real"));
  dir.Write("real/target.famc", "old");
  fs::create_symlink("real/target.famc", dir.Path("link.famc"));
  RunResult r = Cli(dir, "encode '" + s + "' -o '" + dir.Path("link.famc") + "' --coder none");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK(fs::is_symlink(dir.Path("link.famc")));
  CHECK(ScratchDir::Slurp(dir.Path("real/target.famc")) == ScratchDir::Slurp(s));
  CHECK(Snapshot(dir.Path("real")).size() == 1);

  // Dangling: its target is created; into a missing folder: exit 2 naming both.
  fs::create_symlink("real/new.pc2", dir.Path("dangling.pc2"));
  r = Cli(dir, "decode '" + s + "' -o '" + dir.Path("dangling.pc2") + "'");
  REQUIRE(r.exit_status == 0);
  CHECK(fs::is_symlink(dir.Path("dangling.pc2")));
  CHECK(famc::ReadAnimation(dir.Path("real/new.pc2")).ok());
  fs::create_symlink("nowhere/x.famc", dir.Path("lost.famc"));
  r = Cli(dir, "encode '" + s + "' -o '" + dir.Path("lost.famc") + "' --coder none");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains(dir.Path("lost.famc") + " (a link to ") && Catch::Contains("does not exist"));

  // A sweep through a link: the results (and the lock) are beside the target.
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4]", 8));
  fs::create_symlink("real/results.json", dir.Path("results.json"));
  r = Cli(dir, "sweep '" + cfg + "' -o '" + dir.Path("results.json") + "' --filter 'faerie/none'");
  REQUIRE(r.exit_status == 0);
  r = Cli(dir, "sweep '" + cfg + "' -o '" + dir.Path("results.json") + "' --resume");
  REQUIRE(r.exit_status == 0);
  CHECK(fs::is_symlink(dir.Path("results.json")));
  CHECK(nlohmann::json::parse(ScratchDir::Slurp(dir.Path("real/results.json")))["points"].size() == 2);
  CHECK(Snapshot(dir.Path("real")).size() == 3);  // target.famc, new.pc2, results.json: no lock, no temporary
}
