// End-to-end tests of what users of Unix tools expect from famcbench
// (FAMC_CLI_PATH): --version, a mistyped command or option named with the
// nearest valid one, and --quiet / --verbose on the long commands.
#include <cstdio>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "codec/pipeline/stream_ids.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/cli/sweep_config.h"

namespace {

using famc::test::FaerieConfig;
using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;

// HEAD of the source tree as git reports it now, "unknown" without git.
std::string SourceCommit() {
  std::FILE* pipe = ::popen("git -C '" FAMC_SOURCE_DIR "' rev-parse HEAD 2>/dev/null", "r");
  if (pipe == nullptr) return "unknown";
  char buf[64] = {};
  const size_t n = std::fread(buf, 1, sizeof(buf) - 1, pipe);
  const bool ok = ::pclose(pipe) == 0 && n >= 40;
  return ok ? std::string(buf, 40) : "unknown";
}

// `path` in single quotes, for the shell command line. Built with += : GCC
// 12's -Wrestrict misfires on "'" + path + "'".
std::string Quoted(const std::string& path) {
  std::string s = "'";
  s += path;
  s += "'";
  return s;
}

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ScratchDir::Slurp(path)); }

}  // namespace

TEST_CASE("usability cli: --version prints version, commit and stream format version, exit 0", "[cli]") {
  ScratchDir dir("famc_usability_cli");
  const RunResult r = dir.Exec(FAMC_CLI_PATH, "--version");
  INFO(r.out << r.err);
  CHECK(r.exit_status == 0);
  CHECK(r.err.empty());
  CHECK(r.out.rfind(std::string("famcbench ") + FAMC_VERSION + "\n", 0) == 0);
  CHECK_THAT(r.out, Catch::Contains("git commit: " + SourceCommit()));
  CHECK_THAT(r.out, Catch::Contains("stream format version: " + std::to_string(famc::kFormatVersion) + "\n"));
  CHECK_THAT(r.out, Catch::Contains("compiler: "));
  // Listed in the top-level help.
  CHECK_THAT(dir.Exec(FAMC_CLI_PATH, "--help").out, Catch::Contains("--version"));
}

TEST_CASE("usability cli: an unknown command is named with the closest valid one, exit 2", "[cli]") {
  ScratchDir dir("famc_usability_cli");
  RunResult r = dir.Exec(FAMC_CLI_PATH, "sweeep c.json -o out.json");
  CHECK(r.exit_status == 2);
  CHECK(r.err == "famcbench: error: unknown command 'sweeep'; did you mean 'sweep'?\n");
  CHECK(r.out.empty());
  r = dir.Exec(FAMC_CLI_PATH, "bdrat a.csv b.csv");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown command 'bdrat'; did you mean 'bdrate'?"));
  // Nothing close: no guess, the valid commands instead.
  r = dir.Exec(FAMC_CLI_PATH, "zzzzzzzz");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown command 'zzzzzzzz' (valid: info, encode, decode") &&
                        !Catch::Contains("did you mean"));
}

TEST_CASE("usability cli: a mistyped long option is named with the closest one, exit 2, nothing run", "[cli]") {
  ScratchDir dir("famc_usability_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4]"));
  RunResult r = dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(dir.Path("out.json")) + " --jbos 2");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("famcbench: error: sweep: unknown option '--jbos'; did you mean '--jobs'?"));
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
  r = dir.Exec(FAMC_CLI_PATH, "bdrate --metod=all a.csv b.csv");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("bdrate: unknown option '--metod'; did you mean '--method'?"));
  r = dir.Exec(FAMC_CLI_PATH, "--verison");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown option '--verison'; did you mean '--version'?"));
  // Any other usage error keeps the parser's message, prefixed like every error.
  r = dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg));
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("famcbench: error: ") && Catch::Contains("--output is required") &&
                        Catch::Contains("famcbench sweep --help"));
}

TEST_CASE("usability cli: sweep --quiet prints nothing, --verbose adds the plan and per-point detail", "[cli]") {
  ScratchDir dir("famc_usability_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4]"));
  const RunResult normal = dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(dir.Path("normal.json")));
  INFO(normal.err);
  REQUIRE(normal.exit_status == 0);
  CHECK_THAT(normal.err, Catch::Contains("[2/2] faerie/lift:qCoord=4: ") && Catch::Contains("2 points (2 run now"));
  CHECK_THAT(normal.err, !Catch::Contains("peak RSS") && !Catch::Contains("points planned"));

  const RunResult quiet =
      dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(dir.Path("quiet.json")) + " --quiet");
  CHECK(quiet.exit_status == 0);
  CHECK(quiet.err.empty());
  CHECK(quiet.out.empty());

  const RunResult verbose =
      dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(dir.Path("verbose.json")) + " -v");
  INFO(verbose.err);
  REQUIRE(verbose.exit_status == 0);
  CHECK_THAT(verbose.err, Catch::Contains("famcbench sweep " + cfg + " -o " + dir.Path("verbose.json") + " --jobs 1"));
  CHECK_THAT(verbose.err, Catch::Contains("2 points planned, 2 selected (--shard 1/1), 2 to run with --jobs 1"));
  CHECK_THAT(verbose.err, Catch::Contains("[2/2] faerie/lift:qCoord=4: ") && Catch::Contains("(encode ") &&
                              Catch::Contains(", segmentation ") && Catch::Contains(", decode ") &&
                              Catch::Contains("; peak RSS "));
  CHECK_THAT(verbose.err, Catch::Contains("2 points (2 run now"));

  // The results do not depend on the level.
  const nlohmann::json a = ReadJson(dir.Path("normal.json")), b = ReadJson(dir.Path("quiet.json")),
                       c = ReadJson(dir.Path("verbose.json"));
  REQUIRE(a["points"].size() == 2);
  for (const nlohmann::json* j : {&b, &c}) {
    REQUIRE((*j)["points"].size() == 2);
    for (size_t i = 0; i < 2; ++i) {
      CHECK((*j)["points"][i]["descriptor"] == a["points"][i]["descriptor"]);
      CHECK((*j)["points"][i]["rate"]["bytes"] == a["points"][i]["rate"]["bytes"]);
    }
  }

  const RunResult both =
      dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(dir.Path("both.json")) + " -q -v");
  CHECK(both.exit_status == 2);
  CHECK_THAT(both.err, Catch::Contains("--quiet excludes --verbose"));
  CHECK_FALSE(fs::exists(dir.Path("both.json")));
}

TEST_CASE("usability cli: merge --quiet prints nothing, --verbose names each input's provenance", "[cli]") {
  ScratchDir dir("famc_usability_cli");
  const std::string cfg = dir.Write("c.json", FaerieConfig("[4]"));
  const std::string in = Quoted(dir.Path("s.json"));
  REQUIRE(dir.Exec(FAMC_CLI_PATH, "sweep -q " + Quoted(cfg) + " -o " + in).exit_status == 0);
  const RunResult normal = dir.Exec(FAMC_CLI_PATH, "merge " + in + " -o " + Quoted(dir.Path("n.json")));
  REQUIRE(normal.exit_status == 0);
  CHECK(normal.err == dir.Path("n.json") + ": 2 points from 1 files\n");
  const RunResult quiet = dir.Exec(FAMC_CLI_PATH, "merge " + in + " -o " + Quoted(dir.Path("q.json")) + " --quiet");
  REQUIRE(quiet.exit_status == 0);
  CHECK(quiet.err.empty());
  CHECK(ReadJson(dir.Path("q.json"))["points"].size() == 2);
  const RunResult verbose = dir.Exec(FAMC_CLI_PATH, "merge " + in + " -o " + Quoted(dir.Path("v.json")) + " --verbose");
  INFO(verbose.err);
  REQUIRE(verbose.exit_status == 0);
  const nlohmann::json prov = ReadJson(dir.Path("s.json"))["provenance"];
  CHECK_THAT(verbose.err,
             Catch::Contains(dir.Path("s.json") + ": shard 1/1, git commit " + prov["git_commit"].get<std::string>()) &&
                 Catch::Contains("config_sha256 " + prov["config_sha256"].get<std::string>()) &&
                 Catch::Contains("2 points from 1 files"));
}
