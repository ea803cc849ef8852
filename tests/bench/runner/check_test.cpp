// The regression gate (bench/runner/check.h) on the hand-made fixture
// testdata/results_small.json and doctored copies of it.
#include "bench/runner/check.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/rd_table.h"
#include "tests/bench/runner/results_fixture.h"

namespace famc {
namespace {

using test::FixtureJson;
using test::kFixture;
using test::Table;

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

TEST_CASE("check: the JSON verdict carries every failure with its numbers", "[runner]") {
  // One byte count 5 % up, one BD-rate 4.5 pp lost, one point missing.
  const CheckReport r = CheckDoctored([](nlohmann::json& j) {
    auto& bytes = PointOf(j, "chicken40", "lift", 6)["rate"]["bytes"];
    bytes = bytes.get<double>() * 1.05;
    for (auto& p : j["points"])
      if (p["sequence"] == "cow100" && p["label"] == "dct") p["rate"]["kbps"] = p["rate"]["kbps"].get<double>() * 1.05;
    auto& points = j["points"];
    for (size_t i = 0; i < points.size(); ++i)
      if (points[i]["label"] == "none" && points[i]["sequence"] == "chicken40") points.erase(i);
  });
  const nlohmann::json j = nlohmann::json::parse(CheckJson(r).dump());
  CHECK(j["ok"] == false);
  CHECK(j["exit_status"] == 1);
  CHECK(j["new"] == "new.json");
  CHECK(j["reference"] == "ref.json");
  CHECK(j["points_checked"] == 31);
  CHECK(j["bd_rates_checked"] == 2);
  CHECK(j["tolerances"] == nlohmann::json::parse(TolerancesJson(CheckTolerances{}).dump()));
  REQUIRE(j["failures"].size() == 3);
  std::map<std::string, nlohmann::json> by_figure;
  for (const auto& f : j["failures"]) by_figure[f["figure"].get<std::string>()] = f;
  const auto& bytes = by_figure.at("rate.bytes");
  CHECK(bytes["point"] == "lift:qCoord=6,qAT=12");
  CHECK(bytes["new"].get<double>() == Approx(bytes["reference"].get<double>() * 1.05).epsilon(1e-12));
  CHECK(bytes["change"].get<double>() == Approx(0.05).epsilon(1e-9));
  CHECK(bytes["limit"] == 0.02);
  CHECK(bytes["unit"] == "fraction");
  CHECK(bytes["hint"] == "regression");
  CHECK(bytes["change_text"] == "+5.00 %");
  const auto& bd = by_figure.at("bd_rate.da_vertex");
  CHECK(bd["unit"] == "pp");
  CHECK(bd["reference"].get<double>() == Approx(-10.0).margin(1e-6));
  CHECK(bd["change"].get<double>() == Approx(bd["new"].get<double>() - bd["reference"].get<double>()).margin(1e-12));
  CHECK(bd["change"].get<double>() > 1.0);
  CHECK(bd["limit"] == 1.0);
  const auto& point = by_figure.at("point");
  CHECK(point["reference"].is_null());
  CHECK(point["new"].is_null());
  CHECK(point["unit"].is_null());
  CHECK(point["new_text"] == "missing");

  const nlohmann::json pass = nlohmann::json::parse(CheckJson(CheckDoctored([](nlohmann::json&) {})).dump());
  CHECK(pass["ok"] == true);
  CHECK(pass["exit_status"] == 0);
  CHECK(pass["failures"].empty());
}

TEST_CASE("check: TolerancesJson reads back as the same tolerances", "[runner]") {
  CheckTolerances t;
  t.bytes_rel = 0.01;
  t.distortion_rel = 0.005;
  t.distortion_metrics = {ErrorMetric::kRmseRel, ErrorMetric::kKgVertexMean};
  t.bd_rate_margin_pct = 0.25;
  t.require_all_points = false;
  t.bd_metric = ErrorMetric::kKg;
  t.bd_rate_axis = RateAxis::kBpvf;
  t.bd_method = BdMethod::kAkima;
  auto back = ParseTolerances(TolerancesJson(t).dump(), "tol.json");
  INFO(back.status().ToString());
  REQUIRE(back.ok());
  CHECK(back->bytes_rel == t.bytes_rel);
  CHECK(back->distortion_rel == t.distortion_rel);
  CHECK(back->distortion_metrics == t.distortion_metrics);
  CHECK(back->bd_rate_margin_pct == t.bd_rate_margin_pct);
  CHECK(back->require_all_points == t.require_all_points);
  CHECK(back->bd_metric == t.bd_metric);
  CHECK(back->bd_rate_axis == t.bd_rate_axis);
  CHECK(back->bd_method == t.bd_method);
}

TEST_CASE("check: exit statuses tell a regression from bad input and from an internal error", "[runner]") {
  CHECK(static_cast<int>(CheckExitOf(CheckDoctored([](nlohmann::json&) {}))) == 0);
  const CheckReport failed = CheckDoctored([](nlohmann::json& j) {
    auto& bytes = PointOf(j, "cow100", "lift", 6)["rate"]["bytes"];
    bytes = bytes.get<double>() * 0.9;  // an improvement beyond the tolerance fails too
  });
  CHECK(static_cast<int>(CheckExitOf(failed)) == 1);
  for (const Status& bad : {InvalidArgumentError("r.json: points[3]: ..."), IoError("r.json: cannot open"),
                            CorruptStreamError("x"), UnimplementedError("x")})
    CHECK(static_cast<int>(CheckExitOf(StatusOr<CheckReport>(bad))) == 2);
  CHECK(static_cast<int>(CheckExitOf(StatusOr<CheckReport>(InternalError("invariant")))) == 3);
  // A check that cannot run on its input is bad input, never a verdict.
  CheckTolerances t;
  t.bytes_rel = 2;
  const ResultsTable ref = Table(FixtureJson(), "ref.json");
  CHECK(CheckExitOf(Check(ref, ref, t)) == CheckExit::kBadInput);
}

TEST_CASE("check: a reference point that failed in NEW is missing, with its message", "[runner]") {
  // cow100 lift at qCoord 6 failed in the new sweep: not a point, a failed one.
  auto fail = [](nlohmann::json& j) {
    auto& points = j["points"];
    for (size_t i = 0; i < points.size(); ++i)
      if (points[i]["sequence"] == "cow100" && points[i]["descriptor"] == "lift:qCoord=6,qAT=12") points.erase(i);
    j["failed_points"] =
        nlohmann::json::array({test::FailedPointJson("cow100", "lift", 6, "lift: out of memory\nmore detail"),
                               test::FailedPointJson("chicken40", "dct", 9, "a new point that failed")});
  };
  const CheckReport r = CheckDoctored(fail);
  REQUIRE(r.failures.size() == 1);
  const CheckFailure& f = r.failures[0];
  CHECK(f.sequence == "cow100");
  CHECK(f.point == "lift:qCoord=6,qAT=12");
  CHECK(f.figure == "point");
  CHECK(f.value == "failed");
  CHECK(f.hint == "its run failed: lift: out of memory");
  REQUIRE(r.failed.size() == 2);
  const std::string text = CheckText(r);
  CHECK_THAT(text, Catch::Contains("its run failed: lift: out of memory"));
  CHECK_THAT(text, Catch::EndsWith("failed points (not measured, so not checked; a reference point among them fails "
                                   "above):\n"
                                   "  NEW new.json: 2 failed point(s), not in any curve:\n"
                                   "    cow100 / lift (lift:qCoord=6,qAT=12): lift: out of memory\n"
                                   "    chicken40 / dct (dct:qCoord=9,qAT=12): a new point that failed\n"));
  const nlohmann::json j = nlohmann::json::parse(CheckJson(r).dump());
  CHECK(j["failures"][0]["new_text"] == "failed");
  REQUIRE(j["failed_points"].size() == 1);
  CHECK(j["failed_points"][0]["file"] == "NEW new.json");
  CHECK(j["failed_points"][0]["count"] == 2);
  CHECK(j["failed_points"][0]["points"][0]["message"] == "lift: out of memory\nmore detail");

  CheckTolerances lax;
  lax.require_all_points = false;
  const CheckReport ok = CheckDoctored(fail, lax);
  CHECK(ok.ok());
  REQUIRE_FALSE(ok.notes.empty());
  CHECK(ok.notes[0] ==
        "not in NEW (require_all_points is false): cow100 lift:qCoord=6,qAT=12 (its run failed: lift: "
        "out of memory)");
  // The same file as both: each role's failed points, named by role.
  nlohmann::json both = FixtureJson();
  fail(both);
  auto same = Check(Table(both, "r.json"), Table(both, "r.json"), {});
  REQUIRE(same.ok());
  CHECK(same->ok());
  REQUIRE(same->failed.size() == 4);
  CHECK_THAT(CheckText(*same), Catch::Contains("\n  NEW r.json: 2 failed point(s)") &&
                                   Catch::Contains("\n  reference r.json: 2 failed point(s)"));
  // Without failed points nothing is added to the outputs.
  const CheckReport pass = CheckDoctored([](nlohmann::json&) {});
  CHECK(pass.failed.empty());
  CHECK_FALSE(CheckJson(pass).contains("failed_points"));
}

TEST_CASE("check: BD-rates go on the rate with frame 0 when either file has a curve without it", "[runner]") {
  nlohmann::json external = FixtureJson();
  test::MakeFrame0Unknown(external, "dct", "dct");
  // The reference with the external curve against itself: its BD-rates are
  // computed (on kbps_with_frame0), not n/a for the null kbps.
  auto self = Check(Table(external, "new.json"), Table(external, "ref.json"), {});
  REQUIRE(self.ok());
  CHECK(self->ok());
  CHECK(self->bd_rates_checked == 2);
  REQUIRE(self->notes.size() == 1);
  CHECK(self->notes[0] ==
        "BD-rates on kbps_with_frame0 (every curve, instead of kbps: the frame-0 share of external 'dct' is unknown)");
  CHECK_THAT(CheckText(*self), Catch::Contains("note: BD-rates on kbps_with_frame0"));

  // Only NEW lacks frame 0: both files go on kbps_with_frame0, where dct's
  // rates are the reference's, so it passes. (Each on its own axis, the
  // reference's -10 % on kbps against NEW's few percent with frame 0 would
  // be a loss of over 5 pp.)
  auto one = Check(Table(external, "new.json"), Table(FixtureJson(), "ref.json"), {});
  REQUIRE(one.ok());
  INFO(CheckText(*one));
  CHECK(one->ok());
  CHECK(one->bd_rates_checked == 2);
  CheckTolerances bytes;
  bytes.bd_rate_axis = RateAxis::kBytes;  // counts frame 0: kept, nothing said
  auto kept = Check(Table(external, "new.json"), Table(FixtureJson(), "ref.json"), bytes);
  REQUIRE(kept.ok());
  CHECK(kept->notes.empty());
}

}  // namespace
}  // namespace famc
