// Runs the real famcbench binary (FAMC_CLI_PATH) on CSV files written to a
// temporary folder and checks its output and exit status.
#include <cmath>
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"

namespace {

using famc::test::RunResult;

std::string Exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A scratch folder that runs `famcbench bdrate`.
class BdrateCliDir : public famc::test::ScratchDir {
 public:
  BdrateCliDir() : ScratchDir("famc_bdrate_cli") {}
  RunResult Run(const std::string& args) const { return Exec(FAMC_CLI_PATH, "bdrate " + args); }
};

// DESIGN.md §8 golden curves, deliberately not in rate order.
const char* kAnchorCsv = "rate_kbps,psnr_db\n1358.24,34.851\n9487.76,40.037\n\n4593.60,38.615\n2486.44,36.845\n";
const char* kTestCsv = "rate_kbps,psnr_db\n9787.80,40.121\n4469.00,38.651\n2451.52,36.970\n1356.24,34.987\n";

}  // namespace

TEST_CASE("bdrate_cli: golden curves print the DESIGN.md values", "[cli]") {
  BdrateCliDir d;
  const std::string a = d.Write("anchor.csv", kAnchorCsv), t = d.Write("test.csv", kTestCsv);
  RunResult r = d.Run("'" + a + "' '" + t + "'");
  INFO(r.out << r.err);
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("pchip") && Catch::Contains("-4.4175") && Catch::Contains("+0.1197") &&
                        Catch::Contains("95.8%"));
  CHECK_THAT(r.out, !Catch::Contains("cubic"));  // pchip only by default
  CHECK(r.err.empty());

  r = d.Run("'" + a + "' '" + t + "' --method all");
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("-4.4175") && Catch::Contains("-4.4205") && Catch::Contains("-4.4252"));

  r = d.Run("--method cubic --method akima '" + a + "' '" + t + "' --json");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["results"].size() == 2);
  CHECK(j["results"][0]["method"] == "cubic");
  CHECK(j["results"][0]["bd_rate_percent"].get<double>() == Approx(-4.4205).margin(1e-3));
  CHECK(j["results"][1]["method"] == "akima");
  CHECK(j["results"][1]["bd_rate_percent"].get<double>() == Approx(-4.4252).margin(1e-3));
  CHECK(j["value_kind"] == "quality");
  CHECK(j["anchor_points"] == 4);
  CHECK(j["results"][0]["warnings"].empty());
}

TEST_CASE("bdrate_cli: error metric and overlap warning on stderr", "[cli]") {
  BdrateCliDir d;
  // Errors 10^-PSNR/10 of the golden curves: same BD-rate as the PSNR curves.
  std::string a_err = "rate,rmse\n", t_err = "rate,rmse\n";
  for (auto [rate, q] : {std::pair{9487.76, 40.037}, {4593.60, 38.615}, {2486.44, 36.845}, {1358.24, 34.851}}) {
    a_err += Exact(rate) + "," + Exact(std::pow(10.0, -q / 10)) + "\n";
  }
  for (auto [rate, q] : {std::pair{9787.80, 40.121}, {4469.00, 38.651}, {2451.52, 36.970}, {1356.24, 34.987}}) {
    t_err += Exact(rate) + "," + Exact(std::pow(10.0, -q / 10)) + "\n";
  }
  const std::string a = d.Write("a.csv", a_err), t = d.Write("t.csv", t_err);
  RunResult r = d.Run("--error --json '" + a + "' '" + t + "'");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["value_kind"] == "error");
  CHECK(j["results"][0]["bd_rate_percent"].get<double>() == Approx(-4.4175).margin(1e-3));
  CHECK(j["bd_quality_unit"] == "dB of -10*log10(error)");

  // A test curve covering a third of the anchor's quality range.
  const std::string high = d.Write("high.csv", "rate,psnr\n5000,38\n7000,39\n9000,40\n12000,41\n");
  r = d.Run("'" + d.Write("anchor.csv", kAnchorCsv) + "' '" + high + "'");
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.err, Catch::Contains("warning") && Catch::Contains("overlap by only 33.1 %"));
  r = d.Run("'" + d.Path("anchor.csv") + "' '" + high + "' --min-overlap 0.2");
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.err, !Catch::Contains("quality ranges overlap"));
}

TEST_CASE("bdrate_cli: bad input exits 2 naming the file and line", "[cli]") {
  BdrateCliDir d;
  const std::string a = d.Write("anchor.csv", kAnchorCsv);
  // Missing file.
  RunResult r = d.Run("'" + a + "' '" + d.Path("missing.csv") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("missing.csv"));
  CHECK(r.out.empty());
  // A bad line.
  const std::string bad = d.Write("bad.csv", "rate,psnr\n100,30\n200 31\n300,32\n");
  r = d.Run("'" + a + "' '" + bad + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.csv line 3"));
  // Non-monotone points: line 4 has more bits than line 3 but less quality.
  const std::string nm = d.Write("nm.csv", "rate,psnr\n100,30\n200,31\n300,30.5\n400,33\n");
  r = d.Run("'" + a + "' '" + nm + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("non-monotone") && Catch::Contains("nm.csv line 4") && Catch::Contains("rate 300"));
  // A non-positive error under --error.
  const std::string zero = d.Write("zero.csv", "rate,kg\n100,0.5\n200,0\n");
  r = d.Run("--error '" + zero + "' '" + zero + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("zero.csv line 3"));
  // Too few points for the cubic fit.
  const std::string three = d.Write("three.csv", "rate,psnr\n100,30\n200,31\n400,33\n");
  r = d.Run("--method cubic '" + a + "' '" + three + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("three.csv") && Catch::Contains("at least 4"));
  // Usage errors: unknown method, --error with --quality.
  CHECK(d.Run("--method spline '" + a + "' '" + a + "'").exit_status == 2);
  CHECK(d.Run("--error --quality '" + a + "' '" + a + "'").exit_status == 2);
}

TEST_CASE("bdrate_cli: help explains every option", "[cli]") {
  BdrateCliDir d;
  const RunResult r = d.Run("--help");
  CHECK(r.exit_status == 0);
  for (const char* opt : {"--error", "--quality", "--method", "--json", "--min-overlap", "pchip", "cubic", "akima",
                          "all", "-10*log10(error)"}) {
    CHECK_THAT(r.out, Catch::Contains(opt));
  }
}

TEST_CASE("bdrate_cli: error values without --error (and qualities with it) are refused with the cure", "[cli]") {
  BdrateCliDir d;
  // KG-like errors, falling as the rate rises, as every error curve does.
  const std::string a = d.Write("a_kg.csv", "rate,kg\n100,0.5\n200,0.3\n400,0.1\n800,0.05\n");
  const std::string t = d.Write("t_kg.csv", "rate,kg\n110,0.45\n210,0.28\n390,0.12\n780,0.04\n");
  RunResult r = d.Run("'" + a + "' '" + t + "'");
  CHECK(r.exit_status == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("a_kg.csv and ") && Catch::Contains("t_kg.csv: on both curves the value falls") &&
                        Catch::EndsWith("add --error\n"));
  r = d.Run("--quality '" + a + "' '" + t + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::EndsWith("use --error instead of --quality\n"));
  // The cure works.
  r = d.Run("--error '" + a + "' '" + t + "'");
  INFO(r.err);
  CHECK(r.exit_status == 0);
  // Qualities under --error: the reverse hint.
  r = d.Run("--error '" + d.Write("anchor.csv", kAnchorCsv) + "' '" + d.Write("test.csv", kTestCsv) + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("the value rises with the rate") && Catch::EndsWith("drop --error\n"));
  // Only one curve falls: --error would not help, so the plain refusal stays.
  r = d.Run("'" + a + "' '" + d.Path("test.csv") + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("non-monotone") && !Catch::Contains("--error"));
  // Falling values that are not all > 0 cannot be errors either.
  const std::string neg = d.Write("neg.csv", "rate,snr\n100,-1\n200,-2\n400,-3\n");
  r = d.Run("'" + neg + "' '" + neg + "'");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("non-monotone") && !Catch::Contains("--error"));
}

TEST_CASE("bdrate_cli: --method all with 3 points marks cubic n/a with the reason and exits 0", "[cli]") {
  BdrateCliDir d;
  // 3 points: enough for pchip and akima (MinPointsFor 2), not for cubic (4).
  const std::string a = d.Write("a3.csv", "rate,psnr\n100,30\n200,31\n400,33\n");
  const std::string t = d.Write("t3.csv", "rate,psnr\n120,30.2\n220,31.5\n380,32.6\n");
  RunResult r = d.Run("--method all '" + a + "' '" + t + "'");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Matches("(.|\n)*\npchip +-[0-9.]+ +\\+[0-9.]+ +[0-9.]+% +[0-9.]+%\n(.|\n)*"));
  CHECK_THAT(r.out, Catch::Matches("(.|\n)*\ncubic +n/a +n/a +n/a +n/a\n(.|\n)*"));
  CHECK_THAT(r.out, Catch::Matches("(.|\n)*\nakima +-[0-9.]+ +\\+[0-9.]+ +[0-9.]+% +[0-9.]+%\n(.|\n)*"));
  CHECK_THAT(r.out, Catch::Contains("cubic: n/a: " + a + ": 3 RD points, the cubic BD fit needs at least 4"));
  CHECK(r.err.empty());

  r = d.Run("--method all --json '" + a + "' '" + t + "'");
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["results"].size() == 3);
  CHECK(j["results"][0]["bd_rate_percent"].is_number());
  CHECK_FALSE(j["results"][0].contains("not_computed"));
  CHECK(j["results"][1]["method"] == "cubic");
  CHECK(j["results"][1]["bd_rate_percent"].is_null());
  CHECK_THAT(j["results"][1]["not_computed"].get<std::string>(), Catch::Contains("at least 4"));
  CHECK(j["results"][2]["bd_rate_percent"].is_number());

  // No method computable (1 point each): the command fails, printing nothing.
  const std::string one = d.Write("one.csv", "rate,psnr\n100,30\n");
  r = d.Run("--method all '" + one + "' '" + one + "'");
  CHECK(r.exit_status == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("one.csv: 1 RD points"));
}
