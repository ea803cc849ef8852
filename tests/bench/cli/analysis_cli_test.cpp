// `famcbench compare`, `famcbench check` (the real binary, FAMC_CLI_PATH) and
// scripts/plot_rd.py on the hand-made fixture
// tests/bench/runner/testdata/results_small.json and doctored copies of it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/results_fixture.h"

namespace fs = std::filesystem;

namespace {

using famc::test::kFixture;
// The RD gate's committed reference (configs/ci.json swept): real curves of
// every registered coder.
const std::string kCiReference = FAMC_SOURCE_DIR "/results/reference/ci.json";

using famc::test::RunResult;

// The CLI tests' scratch folder, plus running famcbench itself.
class AnalysisDir : public famc::test::ScratchDir {
 public:
  AnalysisDir() : ScratchDir("famc_analysis_cli") {}
  RunResult Famcbench(const std::string& args) const { return Exec(FAMC_CLI_PATH, args); }
};

// The fixture with every byte count of cow100's lift point at qCoord 6 x `factor`.
std::string DoctoredBytes(const AnalysisDir& d, double factor) {
  std::ifstream f(kFixture);
  nlohmann::json j = nlohmann::json::parse(f);
  for (auto& p : j["points"])
    if (p["sequence"] == "cow100" && p["label"] == "lift" && p["params"]["qCoord"] == 6)
      p["rate"]["bytes"] = std::round(p["rate"]["bytes"].get<double>() * factor);
  return d.Write("doctored.json", j.dump());
}

// The fixture with every rate of `label`'s points x `factor` (all axes).
std::string ScaledRates(const AnalysisDir& d, const std::string& label, double factor) {
  std::ifstream f(kFixture);
  nlohmann::json j = nlohmann::json::parse(f);
  for (auto& p : j["points"])
    if (p["label"] == label)
      for (const char* axis : {"kbps", "bpvf", "bytes"}) p["rate"][axis] = p["rate"][axis].get<double>() * factor;
  return d.Write("scaled.json", j.dump());
}

// The widest line of `text` before `stop` (the legend), after `skip` lines.
size_t WidestTableLine(const std::string& text, const std::string& stop, int skip) {
  std::istringstream lines(text.substr(0, text.find(stop)));
  std::string line;
  size_t widest = 0;
  for (int i = 0; std::getline(lines, line); ++i)
    if (i >= skip) widest = std::max(widest, line.size());
  return widest;
}

}  // namespace

TEST_CASE("analysis_cli: compare prints the BD-rate table of every sequence", "[cli]") {
  AnalysisDir d;
  RunResult r = d.Famcbench("compare '" + kFixture + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("BD-rate against \"lift\""));
  CHECK_THAT(r.out, Catch::Contains("cow100"));
  CHECK_THAT(r.out, Catch::Contains("chicken40"));
  CHECK_THAT(r.out, Catch::Contains("-10.0 % (100 %)"));
  CHECK_THAT(r.out, Catch::Contains("n/a (no overlap)"));

  r = d.Famcbench("compare '" + kFixture +
                  "' --anchor dct --metric kg --rate bpvf --method "
                  "akima --json");
  REQUIRE(r.exit_status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["anchor"] == "dct");
  CHECK(j["metric"] == "kg");
  CHECK(j["rate"] == "bpvf");
  CHECK(j["method"] == "akima");
  CHECK(j["sequences"][1]["sequence"] == "chicken40");
  CHECK(j["averages"][0]["label"] == "lift");
  CHECK(j["averages"][0]["bd_rate_percent"].get<double>() == Approx(100.0 / 9).margin(1e-6));
}

TEST_CASE("analysis_cli: compare refuses bad input with exit 2 naming it", "[cli]") {
  AnalysisDir d;
  RunResult r = d.Famcbench("compare '" + kFixture + "' --anchor nosuch");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("\"nosuch\""));
  r = d.Famcbench("compare '" + d.Write("bad.json", "{\"schema\": 3}") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.json: schema: expected an object"));
  r = d.Famcbench("compare '" + d.Path("missing.json") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("missing.json"));
  r = d.Famcbench("compare '" + kFixture + "' --metric psnr");
  CHECK(r.exit_status == 2);
}

TEST_CASE("analysis_cli: check passes on the reference, fails on doctored bytes", "[cli]") {
  AnalysisDir d;
  RunResult r = d.Famcbench("check '" + kFixture + "' --against '" + kFixture + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK(r.out == "checked 32 points, 2 BD-rates: all within tolerances\n");

  for (double factor : {1.05, 0.95}) {
    r = d.Famcbench("check '" + DoctoredBytes(d, factor) + "' --against '" + kFixture + "'");
    CHECK(r.exit_status == 1);
    CHECK_THAT(r.out, Catch::Contains("cow100"));
    CHECK_THAT(r.out, Catch::Contains("lift:qCoord=6,qAT=12"));
    CHECK_THAT(r.out, Catch::Contains("rate.bytes"));
    CHECK_THAT(r.out, Catch::Contains(factor > 1 ? "regression" : "improvement? regenerate"));
  }
  // A wider tolerance lets the 5 % through.
  const std::string tol = d.Write("tol.json", "{\"bytes_rel\": 0.06}");
  r = d.Famcbench("check '" + DoctoredBytes(d, 1.05) + "' --against '" + kFixture + "' --tolerances '" + tol + "'");
  CHECK(r.exit_status == 0);
}

TEST_CASE("analysis_cli: check exits 2 on an unknown tolerance key or a bad file", "[cli]") {
  AnalysisDir d;
  const std::string tol = d.Write("tol.json", "{\"bytes_rel\": 0.02, \"byte_rel\": 0.1}");
  RunResult r = d.Famcbench("check '" + kFixture + "' --against '" + kFixture + "' --tolerances '" + tol + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("tol.json: byte_rel: unknown tolerance key"));
  r = d.Famcbench("check '" + d.Write("trunc.json", "{\"points\": [") + "' --against '" + kFixture + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("trunc.json: line 1, column 13 (byte 12): points[0]: invalid JSON"));
  r = d.Famcbench("check '" + kFixture + "'");  // --against is required
  CHECK(r.exit_status == 2);
}

TEST_CASE("analysis_cli: plot_rd.py renders every plot of the fixture", "[cli]") {
  AnalysisDir d;
  const RunResult probe = d.Exec("/usr/bin/python3", "-c 'import matplotlib, numpy'");
  INFO(probe.err);
  if (probe.exit_status != 0)
    FAIL(
        "/usr/bin/python3 with matplotlib and numpy is needed (scripts/install-deps.sh "
        "installs python3-matplotlib python3-numpy)");
  const std::string script = FAMC_SOURCE_DIR "/scripts/plot_rd.py";
  RunResult r =
      d.Exec("/usr/bin/python3", "'" + script + "' '" + kFixture + "' -o '" + d.Path("plots") + "' --formats png,svg " +
                                     "--per-frame lift=4 --per-frame dct=dct:qCoord=8,qAT=12");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  for (const char* seq : {"cow100", "chicken40"}) {
    for (const char* kind : {"rd_da_vertex", "rd_kg", "per_frame", "stages", "chunks"}) {
      for (const char* ext : {"png", "svg"}) {
        const fs::path p = fs::path(d.Path("plots")) / (std::string(seq) + "_" + kind + "." + ext);
        INFO(p);
        REQUIRE(fs::exists(p));
        CHECK(fs::file_size(p) > 1000);
      }
    }
  }
  // da_surface only where it was computed.
  CHECK(fs::exists(fs::path(d.Path("plots")) / "cow100_rd_da_surface.png"));
  CHECK_FALSE(fs::exists(fs::path(d.Path("plots")) / "chicken40_rd_da_surface.png"));

  r = d.Exec("/usr/bin/python3",
             "'" + script + "' '" + d.Write("bad.json", "{\"schema\": {}}") + "' -o '" + d.Path("p2") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.json: schema.name"));
  r = d.Exec("/usr/bin/python3", "'" + script + "' '" + kFixture + "' -o '" + d.Path("p3") + "' --per-frame lift=99");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--per-frame lift=99: no such point"));
}

TEST_CASE("analysis_cli: compare of the CI reference with itself gives 0.0 % for every coder", "[cli]") {
  AnalysisDir d;
  // The CI question: after (a fresh sweep) against before (the reference);
  // with nothing changed, every BD-rate is exactly 0.
  RunResult r = d.Famcbench("compare before='" + kCiReference + "' after='" + kCiReference + "' --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["mode"] == "against");
  CHECK(j["against"] == "before");  // the first file, by default
  REQUIRE(j["curves"].size() == 10);
  size_t computed = 0;
  for (const auto& seq : j["sequences"]) {
    for (const auto& cell : seq["results"]) {
      INFO(seq["sequence"] << " " << cell.dump());
      const std::string label = cell["label"];
      CHECK(cell["anchor"] == "before/" + label.substr(std::string("after/").size()));
      if (label == "after/none") {  // one point: no BD-rate
        CHECK(cell["unavailable"] == "too few points");
        continue;
      }
      REQUIRE(cell["bd_rate_percent"].is_number());
      CHECK(cell["bd_rate_percent"].get<double>() == 0.0);
      ++computed;
    }
  }
  CHECK(computed == 2 * 9);
  for (const auto& avg : j["averages"])
    if (avg["label"] != "after/none") CHECK(avg["bd_rate_percent"].get<double>() == 0.0);

  // The same table for people: 10 rows, one per coder, within 100 columns.
  r = d.Famcbench("compare before='" + kCiReference + "' after='" + kCiReference + "' --against before");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("after/lift-opt          +0.0 % (100 %)        +0.0 % (100 %)   +0.0 %\n"));
  CHECK_THAT(r.out, Catch::Contains("after/none        n/a (too few points)  n/a (too few points)      n/a\n"));
  CHECK(WidestTableLine(r.out, "\nlegend", 4) <= 100);
  r = d.Famcbench("compare before='" + kCiReference + "' after='" + kCiReference + "' --md");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out,
             Catch::Contains("\n| after/kg-pca     |       +0.0 % (100 %) |       +0.0 % (100 %) |  +0.0 % |\n"));
  CHECK(WidestTableLine(r.out, "\nLegend", 3) <= 100);
}

TEST_CASE("analysis_cli: compare of a changed run gives the sign of the change", "[cli]") {
  AnalysisDir d;
  RunResult r = d.Famcbench("compare old='" + kFixture + "' new='" + ScaledRates(d, "dct", 1.1) + "' --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["against"] == "old");
  CHECK(j["averages"][1]["label"] == "new/dct");
  CHECK(j["averages"][1]["bd_rate_percent"].get<double>() == Approx(10.0).margin(1e-9));
  CHECK(j["averages"][0]["bd_rate_percent"].get<double>() == 0.0);  // lift unchanged
  // --against the second name: old against new, the opposite sign.
  r = d.Famcbench("compare old='" + kFixture + "' new='" + ScaledRates(d, "dct", 1.1) + "' --against new --json");
  REQUIRE(r.exit_status == 0);
  j = nlohmann::json::parse(r.out);
  CHECK(j["averages"][1]["label"] == "old/dct");
  CHECK(j["averages"][1]["bd_rate_percent"].get<double>() == Approx(-100.0 / 11).margin(1e-9));
  // A plain path is named by its stem; one file keeps its labels.
  r = d.Famcbench("compare '" + kFixture + "' '" + ScaledRates(d, "dct", 1.1) + "'");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("against its namesake in \"results_small\""));
  CHECK_THAT(r.out, Catch::Contains("\nscaled/dct "));
}

TEST_CASE("analysis_cli: compare refuses bad names and files with exit 2 and no output", "[cli]") {
  AnalysisDir d;
  const std::string not_results = d.Write("config.json", R"({"name": "ci", "sequences": [], "coders": []})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"'=" + kFixture + "'", "'=' without a name"},
      {"a='" + kFixture + "' b=", "\"b=\": no file after"},
      {"x='" + kFixture + "' x='" + kFixture + "'", "have the same name \"x\""},
      {"'" + kFixture + "' '" + kFixture + "'", "same name \"results_small\" (a plain path is named by its file stem)"},
      {"a='" + kFixture + "' b='" + d.Path("gone.json") + "'", d.Path("gone.json")},
      {"a='" + kFixture + "' b='" + not_results + "'", not_results + ": schema: missing"},
      {"a='" + kFixture + "' b='" + kFixture + "' --against c", "no results file of that name (names: a, b)"},
      {"'" + kFixture + "' --against x", "needs two or more results files"},
      {"a='" + kFixture + "' b='" + kFixture + "' --anchor a/lift --against b", "excludes"},
      {"'" + kFixture + "' --md --json", "excludes"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args);
    const RunResult r = d.Famcbench("compare " + args);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
    CHECK(r.out.empty());
  }
}

TEST_CASE("analysis_cli: check --json and its exit statuses", "[cli]") {
  AnalysisDir d;
  RunResult r = d.Famcbench("check '" + kFixture + "' --against '" + kFixture + "' --json");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["ok"] == true);
  CHECK(j["exit_status"] == 0);
  CHECK(j["points_checked"] == 32);
  CHECK(j["failures"].empty());

  r = d.Famcbench("check '" + DoctoredBytes(d, 1.05) + "' --against '" + kFixture + "' --json");
  CHECK(r.exit_status == 1);
  j = nlohmann::json::parse(r.out);
  CHECK(j["ok"] == false);
  CHECK(j["exit_status"] == 1);
  REQUIRE(j["failures"].size() == 1);
  CHECK(j["failures"][0]["figure"] == "rate.bytes");
  CHECK(j["failures"][0]["change"].get<double>() == Approx(0.05).epsilon(1e-3));
  CHECK(j["failures"][0]["unit"] == "fraction");

  // Bad input: 2, whether --json or not, with nothing on stdout.
  for (const char* json : {"", " --json"}) {
    r = d.Famcbench("check '" + d.Path("gone.json") + "' --against '" + kFixture + "'" + json);
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains("gone.json"));
    CHECK(r.out.empty());
  }
  r = d.Famcbench("check --help");
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("1 some check failed") && Catch::Contains("2 bad input") &&
                        Catch::Contains("3 internal error"));
}

TEST_CASE("analysis_cli: plot_rd.py takes named runs side by side", "[cli]") {
  AnalysisDir d;
  const std::string script = FAMC_SOURCE_DIR "/scripts/plot_rd.py";
  RunResult r = d.Exec("/usr/bin/python3", "'" + script + "' before='" + kFixture + "' after='" + kFixture + "' -o '" +
                                               d.Path("plots") + "' --per-frame after/lift=6");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  for (const char* kind : {"rd_da_vertex", "rd_kg", "per_frame", "stages", "chunks"})
    CHECK(fs::file_size(fs::path(d.Path("plots")) / (std::string("cow100_") + kind + ".png")) > 1000);
  // The curves are NAME/label (one file: the labels as they are).
  const std::string labels = "-c 'import sys; sys.path.insert(0, \"" FAMC_SOURCE_DIR
                             "/scripts\"); import plot_rd; "
                             "print(\",\".join(plot_rd.load(plot_rd.parse_inputs(sys.argv[1:]))[2]))' ";
  r = d.Exec("/usr/bin/python3", labels + "before='" + kFixture + "' '" + ScaledRates(d, "dct", 1.1) + "'");
  REQUIRE(r.exit_status == 0);
  CHECK(r.out == "before/lift,before/dct,before/pca,before/none,scaled/lift,scaled/dct,scaled/pca,scaled/none\n");
  r = d.Exec("/usr/bin/python3", labels + "'" + kFixture + "'");
  REQUIRE(r.exit_status == 0);
  CHECK(r.out == "lift,dct,pca,none\n");
  // Names are refused as compare refuses them, with exit 2.
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"'=" + kFixture + "'", "'=' without a name"},
           {"'" + kFixture + "' '" + kFixture + "'", "the same name \"results_small\""},
           {"a='" + kFixture + "' b='" + d.Path("gone.json") + "'", "gone.json: cannot read"}}) {
    INFO(args);
    r = d.Exec("/usr/bin/python3", "'" + script + "' " + args + " -o '" + d.Path("p2") + "'");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
  }
}

TEST_CASE("analysis_cli: a curve without frame-0 bytes and failed points: compare, check and plot_rd.py say so",
          "[cli]") {
  AnalysisDir d;
  nlohmann::json j = famc::test::FixtureJson();
  famc::test::MakeFrame0Unknown(j, "dct", "draco-cli");
  j["failed_points"] = nlohmann::json::array(
      {famc::test::FailedPointJson("cow100", "draco-cli", 3, "external 'draco-cli': exit status 1\nstderr: ...")});
  const std::string ext = d.Write("ext.json", j.dump());
  const std::string note =
      "rate: kbps_with_frame0 (every curve, instead of kbps: the frame-0 share of external 'draco-cli' is unknown)";
  RunResult r = d.Famcbench("compare '" + ext + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains(note));
  CHECK_THAT(r.out, Catch::Contains("\nfailed points (in no curve: their runs failed):\n  " + ext +
                                    ": 1 failed point(s), not in any curve:\n    cow100 / draco-cli "
                                    "(draco-cli:qCoord=3,qAT=12): external 'draco-cli': exit status 1\n"));
  r = d.Famcbench("compare '" + ext + "' --md");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains(note));
  CHECK_THAT(r.out, Catch::Contains("\nFailed points (in no curve: their runs failed):\n\n- "));
  r = d.Famcbench("compare '" + ext + "' --json");
  REQUIRE(r.exit_status == 0);
  const nlohmann::json switched = nlohmann::json::parse(r.out);
  CHECK(switched["rate"] == "kbps_with_frame0");
  CHECK(switched["rate_requested"] == "kbps");
  CHECK(switched["failed_points"][0]["count"] == 1);
  // Asked for directly: the same BD-rates, nothing to say about the axis.
  r = d.Famcbench("compare '" + ext + "' --rate kbps_with_frame0 --json");
  REQUIRE(r.exit_status == 0);
  const nlohmann::json asked = nlohmann::json::parse(r.out);
  CHECK_FALSE(asked.contains("rate_note"));
  CHECK(asked["averages"][0]["bd_rate_percent"] == switched["averages"][0]["bd_rate_percent"]);
  CHECK(asked["averages"][0]["bd_rate_percent"].get<double>() < 0);

  r = d.Famcbench("check '" + ext + "' --against '" + ext + "'");
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::StartsWith("checked 32 points, 2 BD-rates: all within tolerances\n"
                                      "note: BD-rates on kbps_with_frame0 (every curve, instead of kbps"));
  // A fresh run in which a reference point failed: a regression naming why.
  nlohmann::json fresh = famc::test::FixtureJson();
  auto& points = fresh["points"];
  for (size_t i = 0; i < points.size(); ++i)
    if (points[i]["sequence"] == "cow100" && points[i]["descriptor"] == "dct:qCoord=6,qAT=12") points.erase(i);
  fresh["failed_points"] = nlohmann::json::array({famc::test::FailedPointJson("cow100", "dct", 6, "dct: timeout")});
  r = d.Famcbench("check '" + d.Write("fresh.json", fresh.dump()) + "' --against '" + kFixture + "'");
  CHECK(r.exit_status == 1);
  CHECK_THAT(r.out, Catch::Contains("dct:qCoord=6,qAT=12") && Catch::Contains("failed") &&
                        Catch::Contains("its run failed: dct: timeout"));

  const std::string script = FAMC_SOURCE_DIR "/scripts/plot_rd.py";
  r = d.Exec("/usr/bin/python3", "'" + script + "' '" + ext + "' -o '" + d.Path("plots") + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Catch::Contains("plot_rd.py: note: " + ext + ": 1 failed point(s), in no plot:\n"));
  CHECK_THAT(r.err, Catch::Contains("note: cow100: every curve against the rate with frame 0 (kbps_with_frame0, "
                                    "bpvf_with_frame0): the frame-0 share of 'draco-cli' is unknown\n"));
  for (const char* kind : {"rd_da_vertex", "rd_kg", "rd_da_surface", "per_frame", "stages", "chunks"})
    CHECK(fs::file_size(fs::path(d.Path("plots")) / (std::string("cow100_") + kind + ".png")) > 1000);
  // Side by side with a run whose frame 0 is known: one basis per plot.
  r = d.Exec("/usr/bin/python3",
             "'" + script + "' before='" + kFixture + "' after='" + ext + "' -o '" + d.Path("runs") + "'");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.err, Catch::Contains("the frame-0 share of 'after/draco-cli' is unknown"));
}

TEST_CASE("analysis_cli: ladders_table.py and paper_bdrate.py take the rate with frame 0 and list failed points",
          "[cli]") {
  AnalysisDir d;
  nlohmann::json j = famc::test::FixtureJson();
  famc::test::MakeFrame0Unknown(j, "dct", "dct");
  j["failed_points"] = nlohmann::json::array({famc::test::FailedPointJson("cow100", "dct", 3, "dct: timeout\n...")});
  const std::string ext = d.Write("ext.json", j.dump());
  RunResult r = d.Exec("/usr/bin/python3", "'" FAMC_SOURCE_DIR "/scripts/ladders_table.py' '" + ext + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("bpvf and kbps with frame 0 for every coder: the frame-0 share of dct is unknown"));
  CHECK_THAT(r.out, Catch::Contains("| coder | parameter | bytes | bpvf (with frame 0) | kbps (with frame 0) |"));
  CHECK_THAT(r.out, Catch::Contains("\n- dct qCoord=3: dct: timeout\n"));
  CHECK_FALSE(Catch::Contains("None").match(r.out));
  // lift's first point on cow100: 115856 bytes, 100 frames at 25 fps.
  CHECK_THAT(r.out, Catch::Contains("| lift | qCoord=4 | 115856 | 3.192 | 226.3 |"));

  r = d.Exec("/usr/bin/python3", "'" FAMC_SOURCE_DIR "/scripts/paper_bdrate.py' '" + ext + "' '" FAMC_CLI_PATH "'");
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out,
             Catch::Contains("| cow100 | pca vs dct | da_vertex (vs kbps with frame 0: a frame-0 share unknown) |"));
  CHECK_THAT(r.out, Catch::Contains("\n1 failed point(s) of " + ext + " are in no curve"));
  // The pair without the external curve stays on kbps.
  CHECK_THAT(r.out, Catch::Contains("| cow100 | pca vs lift | da_vertex |"));
}

TEST_CASE("analysis_cli: paper_bdrate.py --metrics takes da_surface and refuses a curve without it", "[cli]") {
  AnalysisDir d;
  // cow100 has da_surface on every point, chicken40 on none. Its lift curve
  // stands in for pca, so that "pca vs dct" is a pair whose curves overlap.
  nlohmann::json j = famc::test::FixtureJson();
  nlohmann::json cow = j;
  cow["points"] = nlohmann::json::array();
  for (auto p : j["points"]) {
    if (p["sequence"] != "cow100") continue;
    if (p["label"] == "pca") continue;
    if (p["label"] == "lift") p["label"] = "pca";
    cow["points"].push_back(p);
  }
  const std::string with = d.Write("cow.json", cow.dump());
  const std::string script = "'" FAMC_SOURCE_DIR "/scripts/paper_bdrate.py' ";
  RunResult r = d.Exec("/usr/bin/python3", script + "'" + with + "' '" FAMC_CLI_PATH "' --metrics da_surface,kg");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  // The same figure as famcbench compare on da_surface (lift against dct: +11.1 %).
  RunResult c = d.Famcbench("compare '" + kFixture + "' --anchor dct --metric da_surface --json");
  REQUIRE(c.exit_status == 0);
  const nlohmann::json compared = nlohmann::json::parse(c.out);
  double lift_vs_dct = 0;
  for (const auto& row : compared["sequences"])
    if (row["sequence"] == "cow100")
      for (const auto& res : row["results"])
        if (res["label"] == "lift") lift_vs_dct = res["bd_rate_percent"].get<double>();
  char figure[32];
  std::snprintf(figure, sizeof figure, "%+.1f %%", lift_vs_dct);
  CHECK(lift_vs_dct > 5);
  CHECK_THAT(r.out, Catch::Contains("| cow100 | pca vs dct | da_surface | " + std::string(figure) + " | "));
  // Rows in the order the metrics are named; da_vertex is not asked for.
  CHECK(r.out.find("| pca vs dct | da_surface |") < r.out.find("| pca vs dct | kg |"));
  CHECK_FALSE(Catch::Contains("da_vertex").match(r.out));

  // A curve with a point without da_surface: exit 2 naming it, nothing written.
  const std::string out = d.Write("table.md", "the previous table\n");
  r = d.Exec("/usr/bin/python3",
             script + "'" + kFixture + "' '" FAMC_CLI_PATH "' --metrics kg,da_surface -o '" + out + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err,
             Catch::Contains("point chicken40 / dct (dct:") &&
                 Catch::Contains("has no positive da_surface: null (a sweep has it only with metrics.surface on)"));
  CHECK(r.out.empty());
  CHECK(d.Slurp(out) == "the previous table\n");
  r = d.Exec("/usr/bin/python3", script + "'" + with + "' '" FAMC_CLI_PATH "' --metrics kg,da_surfaces");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--metrics: unknown metric 'da_surfaces' (known: da_surface, da_vertex, kg,"));
  r = d.Exec("/usr/bin/python3", script + "'" + with + "' '" FAMC_CLI_PATH "' --metrics kg,kg");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--metrics: a metric is named twice in 'kg,kg'"));
  r = d.Exec("/usr/bin/python3", script + "'" + d.Write("bad.json", "{\"points\": 3") + "' '" FAMC_CLI_PATH "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.json: not a famcbench results file (JSONDecodeError"));
}

TEST_CASE("analysis_cli: segments_experiment.py sums the segments' bytes and refuses what it cannot cut", "[cli]") {
  AnalysisDir d;
  // A 5 x 5 grid waving over 12 frames, as an OBJ folder.
  std::filesystem::create_directories(d.Path("data/grid"));
  for (int t = 0; t < 12; ++t) {
    std::ostringstream obj;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) obj << "v " << i << " " << j << " " << 0.3 * std::sin(0.7 * i + 0.4 * t) << "\n";
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const int a = j * 5 + i + 1;
        obj << "f " << a << " " << a + 1 << " " << a + 6 << "\nf " << a << " " << a + 6 << " " << a + 5 << "\n";
      }
    d.Write("data/grid/" + std::to_string(t + 1) + ".obj", obj.str());
  }
  const std::string script = "'" FAMC_SOURCE_DIR "/scripts/segments_experiment.py' '" FAMC_CLI_PATH "' ";
  const std::string args = "--data-dir '" + d.Path("data") + "' --coder lift --set clusters=2 --ladder qCoord=3,5 ";
  RunResult r =
      d.Exec("/usr/bin/python3", script + args + "--sequence grid --segments 2 3 -o '" + d.Path("t.md") + "'");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("| 2 | 6–6 | "));
  CHECK_THAT(r.out, Catch::Contains("| 3 | 4–4 | "));
  CHECK(d.Slurp(d.Path("t.md")) == r.out);

  // The one-segment column is the whole sequence's stream without frame 0.
  r = d.Famcbench("encode '" + d.Path("data/grid") + "' -o '" + d.Path("s.famc") +
                  "' --coder lift --set qCoord=3 --set clusters=2");
  REQUIRE(r.exit_status == 0);
  r = d.Famcbench("info '" + d.Path("s.famc") + "' --json");
  REQUIRE(r.exit_status == 0);
  const nlohmann::json info = nlohmann::json::parse(r.out);
  const int without_frame0 =
      info["stream"]["bytes"].get<int>() - info["stream"]["bytes_by_category"]["frame0"].get<int>();
  CHECK_THAT(d.Slurp(d.Path("t.md")), Catch::Contains("| 3 | " + std::to_string(without_frame0) + ", "));

  r = d.Exec("/usr/bin/python3", script + args + "--sequence grid --segments 1");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--segments: every count must be >= 2"));
  r = d.Exec("/usr/bin/python3", script + args + "--sequence grid --segments 7");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("grid has 12 frames, at most 6 segments"));
  r = d.Exec("/usr/bin/python3", script + args + "--set bogus=1 --sequence grid --segments 2");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown parameter 'bogus'"));
  CHECK_THAT(r.err, Catch::Contains("famcbench sweep of the segments failed (exit status 2"));
  std::filesystem::create_directories(d.Path("data/gap"));
  d.Write("data/gap/1.obj", "");
  d.Write("data/gap/3.obj", "");
  r = d.Exec("/usr/bin/python3", script + args + "--sequence gap --segments 2 -o '" + d.Path("t.md") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("gap: not an OBJ folder of frames 1.obj .. F.obj"));
  // A failed run leaves the table of the last good one.
  CHECK_THAT(d.Slurp(d.Path("t.md")), Catch::Contains("| 3 | " + std::to_string(without_frame0) + ", "));
}
