// Hostile input through the real binary (FAMC_CLI_PATH): configs and results
// files nested 150,000 levels deep, repeated keys, numbers out of range, file
// names that are not UTF-8, an MDD whose frame times give an absurd fps.
// Each gives exit 2 with a message naming the file (and the line and key
// path for JSON) and writes nothing, or, for the file names, succeeds.
// docs/hostile_input.md lists the rules these check.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "codec/core/byte_io.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"

namespace fs = std::filesystem;

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";
const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

constexpr size_t kDeep = 150000;  // the depth of the reported crash (300 KB of brackets)

std::string Nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

RunResult Famcbench(const ScratchDir& dir, const std::string& args) { return dir.Exec(FAMC_CLI_PATH, args); }

// A one-point config over Faerie frames [0, 8); `extra` goes after the name.
std::string Config(const std::string& extra = "") {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  return R"({"name": "hostile")" + extra + R"(, "threads": 1,
  "sequences": [{"name": "faerie", "path": ")" +
         kFaerie + R"(", "frames": [0, 8]}],
  "coders": [{"coder": "none"}]})";
}

// Runs `sweep cfg -o out.json` and checks exit 2, the message and no output.
void RequireSweepRefused(const ScratchDir& dir, const std::string& config_text, const std::string& message) {
  const std::string cfg = dir.Write("c.json", config_text);
  const std::string out = dir.Path("out.json");
  const RunResult r = Famcbench(dir, "sweep '" + cfg + "' -o '" + out + "'");
  INFO(r.err.substr(0, 2000));
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains(cfg + ": " + message));
  CHECK_FALSE(fs::exists(out));
}

// The fixture with a config nested kDeep levels below "config".
std::string DeepResults(const ScratchDir& dir) {
  std::string text = ScratchDir::Slurp(kFixture);
  const size_t at = text.find("\"config\": {");
  REQUIRE(at != std::string::npos);
  text.insert(at + 11, "\"deep\": " + Nested(kDeep) + ", ");
  return dir.Write("deep.json", text);
}

}  // namespace

TEST_CASE("hostile input cli: a config nested 150,000 levels deep exits 2 naming file, line and path", "[cli]") {
  ScratchDir dir("famc_hostile_cli");
  RequireSweepRefused(dir, "{\"name\": " + Nested(kDeep) + "}", "line 1, column 73 (byte 72): name[0][0][0]");
  // Deep under a key the config does not know, after valid keys.
  std::string config = Config();
  config.insert(config.size() - 1, ", \"x\": [" + Nested(kDeep) + "]");
  RequireSweepRefused(dir, config, "line 3, column ");
  const RunResult r = Famcbench(dir, "sweep '" + dir.Path("c.json") + "' -o '" + dir.Path("out.json") + "'");
  CHECK_THAT(r.err, Catch::Contains("nested deeper than 64 levels"));
}

TEST_CASE("hostile input cli: repeated keys and numbers out of range in a config exit 2", "[cli]") {
  ScratchDir dir("famc_hostile_cli");
  RequireSweepRefused(dir, Config(",\n  \"fps\": 25, \"fps\": 30"),
                      "line 2, column 14 (byte 33): fps: duplicate key \"fps\" (first on line 2)");
  RequireSweepRefused(dir, Config(",\n  \"fps\": 1e400"),
                      "line 2, column 10 (byte 29): fps: number 1e400 is out of range");
  RequireSweepRefused(dir, Config(",\n  \"repetitions\": 9223372036854775808"),
                      "repetitions: value 9223372036854775808 is outside [1, 1000]");
  std::string threads = Config();
  threads.replace(threads.find("\"threads\": 1"), 12, "\"threads\": 9223372036854775808");
  RequireSweepRefused(dir, threads, "threads: value 9223372036854775808 is outside [1, 4096]");
  // --jobs is a flag: CLI11 refuses what does not fit an int.
  const std::string cfg = dir.Write("ok.json", Config());
  const RunResult jobs =
      Famcbench(dir, "sweep '" + cfg + "' -o '" + dir.Path("out.json") + "' --jobs 9223372036854775808");
  CHECK(jobs.exit_status == 2);
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
}

TEST_CASE("hostile input cli: a results file with a config nested 150,000 deep exits 2 in check, merge, compare",
          "[cli]") {
  ScratchDir dir("famc_hostile_cli");
  const std::string deep = DeepResults(dir);
  const std::string where = deep + ": line 18, column ";
  const RunResult check = Famcbench(dir, "check '" + deep + "' --against '" + kFixture + "'");
  CHECK(check.exit_status == 2);
  CHECK_THAT(check.err, Catch::Contains(where) && Catch::Contains("config.deep[0][0]") &&
                            Catch::Contains("nested deeper than 64 levels"));
  const RunResult against = Famcbench(dir, "check '" + kFixture + "' --against '" + deep + "'");
  CHECK(against.exit_status == 2);
  CHECK_THAT(against.err, Catch::Contains(where));
  const RunResult merge =
      Famcbench(dir, "merge '" + kFixture + "' '" + deep + "' -o '" + dir.Path("merged.json") + "'");
  CHECK(merge.exit_status == 2);
  CHECK_THAT(merge.err, Catch::Contains(where));
  CHECK_FALSE(fs::exists(dir.Path("merged.json")));
  const RunResult compare = Famcbench(dir, "compare '" + deep + "'");
  CHECK(compare.exit_status == 2);
  CHECK_THAT(compare.err, Catch::Contains(where));
  // --resume reads the old output the same way.
  const std::string cfg = dir.Write("ok.json", Config());
  const RunResult resume = Famcbench(dir, "sweep '" + cfg + "' -o '" + deep + "' --resume");
  CHECK(resume.exit_status == 2);
  CHECK_THAT(resume.err, Catch::Contains(where));
}

TEST_CASE("hostile input cli: a config path and an input file name that are not UTF-8 work", "[cli]") {
  ScratchDir dir("famc_hostile_cli");
  const std::string cfg = dir.Write("cfg\xff.json", Config());
  const std::string out = dir.Path("out\xfe.json");
  const RunResult sweep = Famcbench(dir, "sweep '" + cfg + "' -o '" + out + "'");
  INFO(sweep.err);
  REQUIRE(sweep.exit_status == 0);
  const nlohmann::json results = nlohmann::json::parse(ScratchDir::Slurp(out));
  CHECK(results["provenance"]["config_path"] == dir.Path("cfg\xEF\xBF\xBD.json"));
  CHECK(results["points"].size() == 1);

  REQUIRE(fs::exists(kFaerie));
  const std::string model = dir.Path("f\xff.md2");
  fs::copy_file(kFaerie, model);
  const RunResult info = Famcbench(dir, "info --json '" + model + "'");
  INFO(info.err);
  REQUIRE(info.exit_status == 0);
  CHECK(nlohmann::json::parse(info.out)["animation"]["source"] == dir.Path("f\xEF\xBF\xBD.md2"));
  const RunResult text = Famcbench(dir, "info '" + model + "'");
  CHECK(text.exit_status == 0);
}

TEST_CASE("hostile input cli: an MDD whose frame times give an absurd fps exits 2 naming the file", "[cli]") {
  ScratchDir dir("famc_hostile_cli");
  famc::ByteWriter w;
  w.PutI32BE(2);  // frames
  w.PutI32BE(1);  // points
  w.PutF32BE(0.0f);
  w.PutF32BE(1e-45f);  // 7e44 fps
  for (int i = 0; i < 6; ++i) w.PutF32BE(static_cast<float>(i));
  const std::vector<uint8_t> bytes = w.Take();
  const std::string mdd = dir.Path("tiny.mdd");
  std::ofstream(mdd, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  for (const std::string& command : {"info '" + mdd + "'", "info --json '" + mdd + "'",
                                     "encode '" + mdd + "' --coder none -o '" + dir.Path("x.famc") + "'"}) {
    INFO(command);
    const RunResult r = Famcbench(dir, command);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(mdd + ": frame times 0 .. ") && Catch::Contains("fps, above 1e+06"));
  }
  CHECK_FALSE(fs::exists(dir.Path("x.famc")));
  // An fps given on the command line has the same bound.
  const RunResult fps =
      Famcbench(dir, "encode '" + kFaerie + "' --coder none --fps 2e7 -o '" + dir.Path("x.famc") + "'");
  CHECK(fps.exit_status == 2);
  CHECK_THAT(fps.err, Catch::Contains("--fps") && Catch::Contains("(0, 1e6]"));
  CHECK_FALSE(fs::exists(dir.Path("x.famc")));
}
