// `famcbench compare`, `famcbench check` (the real binary, FAMC_CLI_PATH) and
// scripts/plot_rd.py on the hand-made fixture
// tests/bench/runner/testdata/results_small.json and doctored copies of it.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/bench/cli/scratch_dir.h"

namespace fs = std::filesystem;

namespace {

const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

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
