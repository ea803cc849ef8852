// The regression gate (bench/runner/check.h) on the hand-made fixture
// testdata/results_small.json and doctored copies of it.
#include "bench/runner/check.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/rd_table.h"

namespace famc {
namespace {

const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

nlohmann::json FixtureJson() {
  std::ifstream f(kFixture);
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

ResultsTable Table(const nlohmann::json& j, const std::string& name) {
  auto t = ParseResults(j.dump(), name);
  INFO(t.status().ToString());
  REQUIRE(t.ok());
  return *t;
}

// Checks a copy of the fixture changed by `doctor` against the fixture.
CheckReport CheckDoctored(const std::function<void(nlohmann::json&)>& doctor, const CheckTolerances& tolerances = {}) {
  const nlohmann::json reference = FixtureJson();
  nlohmann::json now = reference;
  doctor(now);
  auto r = Check(Table(now, "new.json"), Table(reference, "ref.json"), tolerances);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  return *r;
}

// The point of `label` at qCoord `q` on `sequence`.
nlohmann::json& PointOf(nlohmann::json& j, const std::string& sequence, const std::string& label, int q) {
  for (auto& p : j["points"])
    if (p["sequence"] == sequence && p["label"] == label && p["params"]["qCoord"] == q) return p;
  FAIL("no such point");
  return j;
}

TEST_CASE("check: the reference against itself passes", "[runner]") {
  const CheckReport r = CheckDoctored([](nlohmann::json&) {});
  CHECK(r.ok());
  CHECK(r.points_checked == 32);
  CHECK(r.bd_rates_checked == 2);  // dct on both sequences; pca and none are n/a
  CHECK(CheckText(r) == "checked 32 points, 2 BD-rates: all within tolerances\n");
}

TEST_CASE("check: bytes 5 % up or 5 % down fail (bounds cut both ways)", "[runner]") {
  for (double factor : {1.05, 0.95}) {
    const CheckReport r = CheckDoctored([&](nlohmann::json& j) {
      auto& bytes = PointOf(j, "cow100", "lift", 6)["rate"]["bytes"];
      bytes = std::round(bytes.get<double>() * factor);
    });
    REQUIRE(r.failures.size() == 1);
    const CheckFailure& f = r.failures[0];
    CHECK(f.sequence == "cow100");
    CHECK(f.point == "lift:qCoord=6,qAT=12");
    CHECK(f.figure == "rate.bytes");
    CHECK(f.limit == "+-2.00 %");
    CHECK(f.change == (factor > 1 ? "+5.00 %" : "-5.00 %"));
    CHECK(f.hint == (factor > 1 ? "regression" : "improvement? regenerate the reference"));
    const std::string text = CheckText(r);
    CHECK_THAT(text, Catch::Contains("lift:qCoord=6,qAT=12"));
    CHECK_THAT(text, Catch::Contains("1 check(s) failed"));
  }
  // Within the tolerance: 1.5 % up passes.
  CHECK(CheckDoctored([](nlohmann::json& j) {
          auto& bytes = PointOf(j, "chicken40", "dct", 4)["rate"]["bytes"];
          bytes = std::round(bytes.get<double>() * 1.015);
        }).ok());
}

TEST_CASE("check: an error 5 % up or down fails for each listed metric only", "[runner]") {
  for (const char* metric : {"kg", "da_vertex"}) {
    for (double factor : {1.05, 0.95}) {
      const CheckReport r = CheckDoctored([&](nlohmann::json& j) {
        auto& d = PointOf(j, "chicken40", "dct", 8)["distortion"][metric];
        d = d.get<double>() * factor;
      });
      REQUIRE(r.failures.size() >= 1);
      CHECK(r.failures[0].figure == std::string("distortion.") + metric);
      CHECK(r.failures[0].change == (factor > 1 ? "+5.00 %" : "-5.00 %"));
      for (const CheckFailure& f : r.failures)  // the BD-rate moves less than 1 pp
        CHECK(f.figure.rfind("bd_rate", 0) != 0);
    }
  }
  // rmse_rel is not in the default list.
  CHECK(CheckDoctored([](nlohmann::json& j) {
          auto& d = PointOf(j, "cow100", "lift", 5)["distortion"]["rmse_rel"];
          d = d.get<double>() * 1.5;
        }).ok());
}

TEST_CASE("check: a missing point fails unless require_all_points is false", "[runner]") {
  auto drop = [](nlohmann::json& j) {
    auto& points = j["points"];
    for (size_t i = 0; i < points.size(); ++i)
      if (points[i]["label"] == "none" && points[i]["sequence"] == "cow100") points.erase(i);
  };
  const CheckReport r = CheckDoctored(drop);
  REQUIRE(r.failures.size() == 1);
  CHECK(r.failures[0].figure == "point");
  CHECK(r.failures[0].point == "none");
  CHECK(r.failures[0].value == "missing");
  CHECK(r.points_checked == 31);
  CheckTolerances lax;
  lax.require_all_points = false;
  const CheckReport ok = CheckDoctored(drop, lax);
  CHECK(ok.ok());
  REQUIRE(ok.notes.size() == 1);
  CHECK_THAT(ok.notes[0], Catch::Contains("cow100 none"));
}

TEST_CASE("check: a BD-rate lost by more than the margin fails, a gain does not", "[runner]") {
  // Every dct rate on cow100 x 1.05: BD-rate -10 % -> -5.5 %, 4.5 pp lost.
  auto slower = [](double factor) {
    return [factor](nlohmann::json& j) {
      for (auto& p : j["points"])
        if (p["sequence"] == "cow100" && p["label"] == "dct")
          p["rate"]["kbps"] = p["rate"]["kbps"].get<double>() * factor;
    };
  };
  const CheckReport r = CheckDoctored(slower(1.05));
  REQUIRE(r.failures.size() == 1);
  const CheckFailure& f = r.failures[0];
  CHECK(f.figure == "bd_rate.da_vertex");
  CHECK(f.point == "dct vs lift");
  CHECK(f.reference == "-10.000 %");
  CHECK(f.value == "-5.500 %");
  CHECK(f.change == "+4.50 pp");
  CHECK(f.limit == "<= +1.00 pp");
  CheckTolerances wide;
  wide.bd_rate_margin_pct = 5;
  CHECK(CheckDoctored(slower(1.05), wide).ok());
  CHECK(CheckDoctored(slower(0.9)).ok());  // a BD gain is not a regression
}

TEST_CASE("check: a different input (input_sha256) fails", "[runner]") {
  const CheckReport r =
      CheckDoctored([](nlohmann::json& j) { j["sequences"][1]["input_sha256"] = std::string(64, 'f'); });
  REQUIRE(r.failures.size() == 1);
  CHECK(r.failures[0].sequence == "chicken40");
  CHECK(r.failures[0].figure == "input_sha256");
}

TEST_CASE("check: tolerance files: defaults, every key, errors naming the key", "[runner]") {
  auto d = ParseTolerances("{}", "tol.json");
  REQUIRE(d.ok());
  CHECK(d->bytes_rel == 0.02);
  CHECK(d->distortion_rel == 0.02);
  CHECK(d->distortion_metrics == std::vector<ErrorMetric>{ErrorMetric::kKg, ErrorMetric::kDaVertex});
  CHECK(d->bd_rate_margin_pct == 1.0);
  CHECK(d->require_all_points);

  auto t = ParseTolerances(
      R"({"bytes_rel": 0.01, "distortion_rel": 0.03, "distortion_metrics": ["rmse_rel"],
          "bd_rate_margin_pct": 0.5, "require_all_points": false, "bd_metric": "kg",
          "bd_rate_axis": "bpvf", "bd_method": "akima"})",
      "tol.json");
  REQUIRE(t.ok());
  CHECK(t->bytes_rel == 0.01);
  CHECK(t->distortion_rel == 0.03);
  CHECK(t->distortion_metrics == std::vector<ErrorMetric>{ErrorMetric::kRmseRel});
  CHECK(t->bd_rate_margin_pct == 0.5);
  CHECK_FALSE(t->require_all_points);
  CHECK(t->bd_metric == ErrorMetric::kKg);
  CHECK(t->bd_rate_axis == RateAxis::kBpvf);
  CHECK(t->bd_method == BdMethod::kAkima);

  auto err = [](const char* text) { return ParseTolerances(text, "tol.json").status().message(); };
  CHECK_THAT(err(R"({"bytes_rell": 0.02})"), Catch::Contains("tol.json: bytes_rell: unknown tolerance key"));
  CHECK_THAT(err(R"({"distortion_metrics": ["kg", "psnr"]})"),
             Catch::Contains("tol.json: distortion_metrics[1]: unknown error metric \"psnr\""));
  CHECK_THAT(err(R"({"bytes_rel": "2%"})"), Catch::Contains("tol.json: bytes_rel: expected a number"));
  CHECK_THAT(err(R"({"bytes_rel": -0.1})"), Catch::Contains("bytes_rel = -0.1 must be in [0, 1)"));
  CHECK_THAT(err(R"({"require_all_points": 1})"), Catch::Contains("require_all_points: expected true or false"));
  CHECK_THAT(err(R"({"distortion_metrics": ["kg", "kg"]})"), Catch::Contains("\"kg\" twice"));
  CHECK_THAT(err(R"([1])"), Catch::Contains("expected a JSON object"));
  CHECK_THAT(err(R"({"bytes_rel": )"),
             Catch::Contains("tol.json: line 1, column 15 (byte 14): bytes_rel: invalid JSON"));
}

}  // namespace
}  // namespace famc
