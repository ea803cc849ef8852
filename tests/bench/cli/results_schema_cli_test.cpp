// The results schema end to end (FAMC_CLI_PATH, results/README.md): a sweep
// writes version 2 (units, machine, versions, typed parameters, the
// per-frame section); the committed version 1 files still feed merge, check
// and scripts/plot_rd.py; `famcbench export --csv` writes a table that
// csv.DictReader and pandas read unchanged, and refuses bad input with
// nothing written.
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/cli/sweep_config.h"

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;

const std::string kReference = FAMC_SOURCE_DIR "/results/reference/ci.json";  // version 1, as committed

RunResult Cli(const ScratchDir& dir, const std::string& args) { return dir.Exec(FAMC_CLI_PATH, args); }

// The committed reference rewritten by `merge` (the current schema).
std::string ReferenceAsVersion2(const ScratchDir& dir) {
  const RunResult r = Cli(dir, "merge '" + kReference + "' -o '" + dir.Path("ci_v2.json") + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  return dir.Path("ci_v2.json");
}

void RequirePython(const ScratchDir& dir, const std::string& modules, const std::string& packages) {
  const RunResult probe = dir.Exec("/usr/bin/python3", "-c 'import " + modules + "'");
  INFO(probe.err);
  if (probe.exit_status != 0)
    FAIL("/usr/bin/python3 with " + modules + " is needed (scripts/install-deps.sh installs " + packages + ")");
}

}  // namespace

TEST_CASE("results schema cli: a sweep writes version 2 with typed parameters", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4, 6]"));
  const RunResult r = Cli(dir, "sweep '" + cfg + "' -o '" + dir.Path("out.json") + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const std::string text = ScratchDir::Slurp(dir.Path("out.json"));
  CHECK_THAT(text, Catch::Contains("\"qCoord\": 4,"));
  CHECK_THAT(text, Catch::Contains("\"clusters\": 4,"));
  CHECK_FALSE(Catch::Contains("\"qCoord\": 4.0").match(text));
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j["schema"]["version"] == 2);
  CHECK(j["points"][1]["swept"]["value"].is_number_integer());
  CHECK(j["points"][1]["params"]["globalRMSE"].is_number_float());
  CHECK(j["units"]["rate"]["kbps"]["bits_per_kilobit"] == 1024);
  CHECK(j["units"]["rate"]["kbps"]["fps"] == 25.0);
  CHECK(j["provenance"]["machine"]["logical_cores"].is_number_integer());
  CHECK(j["provenance"]["versions"]["famcbench"].is_string());
  REQUIRE(j["per_frame"].size() == 3);
  CHECK(j["per_frame"][2]["descriptor"] == j["points"][2]["descriptor"]);
  CHECK(j["per_frame"][2]["per_frame_rmse"].size() == 24);
  CHECK_FALSE(j["points"][2]["distortion"].contains("per_frame_rmse"));
}

TEST_CASE("results schema cli: the committed version 1 reference checks against its version 2 form", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  const std::string v2 = ReferenceAsVersion2(dir);
  CHECK(nlohmann::json::parse(ScratchDir::Slurp(v2))["schema"]["version"] == 2);
  for (const auto& [now, ref] : {std::pair{v2, kReference}, std::pair{kReference, v2}}) {
    const RunResult r = Cli(dir, "check '" + now + "' --against '" + ref + "'");
    INFO(r.out << r.err);
    CHECK(r.exit_status == 0);
    CHECK_THAT(r.out, Catch::StartsWith("checked 66 points, "));
  }
}

TEST_CASE("results schema cli: plot_rd.py draws the same per-frame plot from version 1 and 2", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  RequirePython(dir, "matplotlib, numpy", "python3-matplotlib python3-numpy");
  const std::string v2 = ReferenceAsVersion2(dir);
  const std::string script = FAMC_SOURCE_DIR "/scripts/plot_rd.py";
  for (const auto& [file, out] : {std::pair{kReference, "p1"}, std::pair{v2, "p2"}}) {
    const RunResult r = dir.Exec("/usr/bin/python3",
                                 "'" + script + "' '" + file + "' -o '" + dir.Path(out) +
                                     "' --formats png --per-frame lift=7 --per-frame none=none --per-frame pca=250");
    INFO(r.err);
    REQUIRE(r.exit_status == 0);
  }
  for (const char* seq : {"cow100", "faerie"}) {
    const std::string name = std::string(seq) + "_per_frame.png";
    INFO(name);
    REQUIRE(fs::exists(dir.Path("p2/" + name)));
    CHECK(ScratchDir::Slurp(dir.Path("p1/" + name)) == ScratchDir::Slurp(dir.Path("p2/" + name)));
  }
  // A version 2 file whose per-frame section is broken is refused naming it.
  nlohmann::json j = nlohmann::json::parse(ScratchDir::Slurp(v2));
  j["per_frame"][3].erase("per_frame_rmse");
  const RunResult bad = dir.Exec(
      "/usr/bin/python3", "'" + script + "' '" + dir.Write("bad.json", j.dump()) + "' -o '" + dir.Path("p3") + "'");
  CHECK(bad.exit_status == 2);
  CHECK_THAT(bad.err, Catch::Contains("bad.json: per_frame[3].per_frame_rmse"));
}

TEST_CASE("results schema cli: export --csv writes every point, to a file or stdout", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  const std::string v2 = ReferenceAsVersion2(dir);
  RunResult r = Cli(dir, "export '" + v2 + "' --csv -o '" + dir.Path("points.csv") + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Catch::Contains("points.csv: 66 points, "));
  const std::string csv = ScratchDir::Slurp(dir.Path("points.csv"));
  CHECK_THAT(csv, Catch::StartsWith("sequence,label,coder,descriptor,param."));
  CHECK_THAT(csv, Catch::Contains(",swept.key,swept.value,rate.bytes,"));
  CHECK_THAT(csv, Catch::Contains(",rate.bytes_by_chunk.residual,"));
  CHECK_THAT(csv, Catch::Contains(",timings.encode_seconds.median,"));
  CHECK_THAT(csv, Catch::Contains(",peak_rss_bytes\r\n"));
  CHECK_THAT(csv, Catch::Contains(",\"dct:qDCT=3,"));  // descriptors quoted (commas)
  // The version 1 file gives the same table; -o - writes it to stdout.
  r = Cli(dir, "export '" + kReference + "' --csv -o -");
  REQUIRE(r.exit_status == 0);
  CHECK(r.out == csv);
}

TEST_CASE("results schema cli: csv.DictReader and pandas read the export unchanged", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  RequirePython(dir, "pandas", "python3-pandas");
  const std::string v2 = ReferenceAsVersion2(dir);
  RunResult r = Cli(dir, "export '" + v2 + "' --csv -o '" + dir.Path("points.csv") + "'");
  REQUIRE(r.exit_status == 0);
  r = dir.Exec("/usr/bin/python3", "'" FAMC_SOURCE_DIR "/tests/bench/cli/check_export_csv.py' '" +
                                       dir.Path("points.csv") + "' '" + v2 + "'");
  INFO(r.out << r.err);
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("66 rows x "));
}

TEST_CASE("results schema cli: export refuses bad input with exit 2 and writes nothing", "[cli]") {
  ScratchDir dir("famc_schema_cli");
  const std::string keep = dir.Write("keep.csv", "mine");
  struct Case {
    std::string input;
    std::string message;
  };
  const Case cases[] = {
      {dir.Path("missing.json"), "missing.json"},
      {dir.Write("config.json", famc::test::FaerieConfig("[4]")), "config.json: schema: missing"},
      {dir.Write("other.json", R"({"schema": {"name": "x", "version": 1}})"), "other.json: schema.name"},
      {dir.Write("v9.json", R"({"schema": {"name": "famcbench-results", "version": 9}})"), "v9.json: schema.version 9"},
      {dir.Write("trunc.json", "{\"schema\": "), "trunc.json: line 1"},
  };
  for (const Case& c : cases) {
    INFO(c.input);
    for (const std::string& out : {dir.Path("new.csv"), keep}) {
      const RunResult r = Cli(dir, "export '" + c.input + "' --csv -o '" + out + "'");
      CHECK(r.exit_status == 2);
      CHECK_THAT(r.err, Catch::Contains(c.message));
    }
    CHECK_FALSE(fs::exists(dir.Path("new.csv")));
    CHECK(ScratchDir::Slurp(keep) == "mine");
  }
  // The input as the output, a missing --csv or -o: refused, the input intact.
  const std::string v2 = ReferenceAsVersion2(dir);
  const std::string before = ScratchDir::Slurp(v2);
  RunResult r = Cli(dir, "export '" + v2 + "' --csv -o '" + v2 + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("is the input file"));
  CHECK(ScratchDir::Slurp(v2) == before);
  r = Cli(dir, "export '" + v2 + "' -o '" + dir.Path("new.csv") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--csv"));
  r = Cli(dir, "export '" + v2 + "' --csv");
  CHECK(r.exit_status == 2);
  CHECK_FALSE(fs::exists(dir.Path("new.csv")));
}
