// compare and rd_table on the hand-made fixture testdata/results_small.json
// (made by testdata/make_fixtures.py from formulas, not by the runner): "dct"
// is "lift" (the anchor) with every rate x 0.9, "pca" has errors 1000x
// smaller (disjoint quality ranges), "none" has one point, and sequence
// chicken40 has da_surface null.
#include "bench/runner/compare.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/rd_table.h"

namespace famc {
namespace {

namespace fs = std::filesystem;

const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

nlohmann::json FixtureJson() {
  std::ifstream f(kFixture);
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

ResultsTable Table(const nlohmann::json& j, const std::string& name = "doctored.json") {
  auto t = ParseResults(j.dump(), name);
  INFO(t.status().ToString());
  REQUIRE(t.ok());
  return *t;
}

size_t Col(const CompareReport& r, const std::string& label) {
  for (size_t i = 0; i < r.labels.size(); ++i)
    if (r.labels[i] == label) return i;
  FAIL("no label " << label);
  return 0;
}

CompareReport Run(const ResultsTable& t, CompareOptions o = {}) {
  auto r = Compare(t, o);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  return *r;
}

TEST_CASE("compare: rates x 0.9 of the anchor give BD-rate -10 % on every sequence", "[runner]") {
  auto table = ReadResults(kFixture);
  REQUIRE(table.ok());
  REQUIRE(table->anchor == std::optional<std::string>("lift"));
  REQUIRE(table->sequences == std::vector<std::string>{"cow100", "chicken40"});
  REQUIRE(table->labels == std::vector<std::string>{"lift", "dct", "pca", "none"});
  for (ErrorMetric metric : {ErrorMetric::kDaVertex, ErrorMetric::kKg, ErrorMetric::kRmseRel}) {
    for (RateAxis rate : {RateAxis::kKbps, RateAxis::kBpvf}) {
      for (BdMethod method : {BdMethod::kPchip, BdMethod::kCubic, BdMethod::kAkima}) {
        CompareOptions o;
        o.metric = metric;
        o.rate = rate;
        o.method = method;
        const CompareReport r = Run(*table, o);
        CHECK(r.anchor == "lift");
        const size_t dct = Col(r, "dct");
        for (size_t s = 0; s < 2; ++s) {
          const BdCell& c = r.cell(s, dct);
          REQUIRE(c.ok());
          CHECK(c.points == 5);
          CHECK(c.result.bd_rate_percent == Approx(-10.0).margin(1e-6));
          CHECK(c.result.overlap_fraction == Approx(1.0).margin(1e-12));
        }
        REQUIRE(r.averages[dct].ok);
        CHECK(r.averages[dct].average.bd_rate_percent == Approx(-10.0).margin(1e-6));
        CHECK(r.averages[dct].average.sequences == 2);
      }
    }
  }
}

TEST_CASE("compare: disjoint quality ranges and one-point curves are n/a with the reason", "[runner]") {
  const CompareReport r = Run(*ReadResults(kFixture));
  const size_t pca = Col(r, "pca"), none = Col(r, "none");
  for (size_t s = 0; s < 2; ++s) {
    CHECK(r.cell(s, pca).unavailable == BdUnavailable::kNoOverlap);
    CHECK_THAT(r.cell(s, pca).reason, Catch::Contains("do not overlap"));
    CHECK(r.cell(s, none).unavailable == BdUnavailable::kTooFewPoints);
    CHECK_THAT(r.cell(s, none).reason, Catch::Contains("1 point(s)"));
  }
  CHECK_FALSE(r.averages[pca].ok);
  CHECK_THAT(r.averages[pca].reason, Catch::Contains("cow100, chicken40"));

  const std::string text = CompareText(r);
  CHECK_THAT(text, Catch::Contains("cow100"));
  CHECK_THAT(text, Catch::Contains("chicken40"));
  CHECK_THAT(text, Catch::Contains("-10.0 % (100 %)"));
  CHECK_THAT(text, Catch::Contains("n/a (no overlap)"));
  CHECK_THAT(text, Catch::Contains("n/a (too few points)"));
  CHECK_THAT(text, Catch::Contains("average"));
  // Columns are aligned: every table row has the same length.
  std::istringstream lines(text);
  std::string line;
  std::vector<size_t> lengths;
  while (std::getline(lines, line))
    if (line.rfind("cow100", 0) == 0 || line.rfind("chicken40", 0) == 0) lengths.push_back(line.size());
  REQUIRE(lengths.size() == 2);
  CHECK(lengths[0] == lengths[1]);

  const FiguresJson j = ToJson(r);
  CHECK(j["anchor"] == "lift");
  CHECK(j["sequences"][0]["results"][Col(r, "dct")]["bd_rate_percent"].get<double>() == Approx(-10.0).margin(1e-6));
  CHECK(j["sequences"][0]["results"][pca]["unavailable"] == "no overlap");
  CHECK(j["averages"][pca]["unavailable"] == "n/a");
}

TEST_CASE("compare: a metric the sweep did not compute is n/a on that sequence only", "[runner]") {
  CompareOptions o;
  o.metric = ErrorMetric::kDaSurface;
  const CompareReport r = Run(*ReadResults(kFixture), o);
  const size_t dct = Col(r, "dct");
  CHECK(r.cell(0, dct).ok());  // cow100 has da_surface
  CHECK(r.cell(0, dct).result.bd_rate_percent == Approx(-10.0).margin(1e-6));
  CHECK(r.cell(1, dct).unavailable == BdUnavailable::kMissingFigure);
  CHECK_THAT(r.cell(1, dct).reason, Catch::Contains("distortion.da_surface: null"));
  CHECK_FALSE(r.averages[dct].ok);
  CHECK_THAT(r.averages[dct].reason, Catch::Contains("chicken40"));
}

TEST_CASE(
    "compare: a non-monotone curve is refused naming the curve, --anchor overrides the "
    "config",
    "[runner]") {
  nlohmann::json j = FixtureJson();
  // dct's second point on cow100 (qCoord 5) gets the error of its first.
  int seen = 0;
  for (auto& p : j["points"]) {
    if (p["sequence"] == "cow100" && p["label"] == "dct" && seen++ == 1)
      p["distortion"]["da_vertex"] = j["points"][0]["distortion"]["da_vertex"].get<double>() * 1.5;
  }
  const CompareReport r = Run(Table(j));
  const BdCell& c = r.cell(0, Col(r, "dct"));
  CHECK(c.unavailable == BdUnavailable::kRefused);
  CHECK_THAT(c.reason, Catch::Contains("label \"dct\""));
  CHECK(r.cell(1, Col(r, "dct")).ok());

  CompareOptions o;
  o.anchor = "dct";
  const CompareReport flipped = Run(*ReadResults(kFixture), o);
  CHECK(flipped.anchor == "dct");
  // lift needs 1/0.9 the rate of dct: +11.1 %.
  CHECK(flipped.cell(1, Col(flipped, "lift")).result.bd_rate_percent == Approx(100.0 / 9).margin(1e-6));
}

TEST_CASE("compare: errors name the file and the key", "[runner]") {
  const ResultsTable t = *ReadResults(kFixture);
  CompareOptions o;
  o.anchor = "nosuch";
  auto r = Compare(t, o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Catch::Contains("results_small.json"));
  CHECK_THAT(r.status().message(), Catch::Contains("\"nosuch\""));
  CHECK_THAT(r.status().message(), Catch::Contains("lift, dct, pca, none"));

  nlohmann::json j = FixtureJson();
  j["config"].erase("anchor");
  r = Compare(Table(j), {});
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Catch::Contains("no --anchor"));

  auto bad = [](const nlohmann::json& doc) { return ParseResults(doc.dump(), "bad.json").status(); };
  j = FixtureJson();
  j["points"][3]["rate"]["kbps"] = "fast";
  CHECK_THAT(bad(j).message(), Catch::Contains("bad.json: points[3].rate.kbps: expected a number"));
  j = FixtureJson();
  j["points"][4]["distortion"]["kg"] = "x";
  CHECK_THAT(bad(j).message(), Catch::Contains("points[4].distortion.kg: expected a number or null"));
  j = FixtureJson();
  j["points"][2].erase("descriptor");
  CHECK_THAT(bad(j).message(), Catch::Contains("points[2].descriptor: missing"));
  j = FixtureJson();
  j["points"][5]["sequence"] = "horse";
  CHECK_THAT(bad(j).message(), Catch::Contains("points[5].sequence: \"horse\" is not in"));
  j = FixtureJson();
  j["points"][1]["descriptor"] = j["points"][0]["descriptor"];
  CHECK_THAT(bad(j).message(), Catch::Contains("points[1]: the same (sequence, descriptor) as points[0]"));
  j = FixtureJson();
  j["schema"]["version"] = 3;
  CHECK_THAT(bad(j).message(), Catch::Contains("schema.version must be 1 to 2"));
  const Status s = ParseResults("{\"schema\": [1,", "trunc.json").status();
  CHECK_THAT(s.message(),
             Catch::Contains("trunc.json: line 1, column 15 (byte 14): ") && Catch::Contains("invalid JSON"));
  CHECK(ReadResults("/nonexistent/r.json").status().code() == StatusCode::kIoError);
}

TEST_CASE("rd_table: two files read as one table, split curves and twin points refused", "[runner]") {
  const fs::path dir = fs::temp_directory_path() / ("famc_rd_table_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const nlohmann::json all = FixtureJson();
  auto write = [&](const std::string& name, const std::string& keep_sequence, bool keep_if) {
    nlohmann::json j = all;
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : all["points"])
      if ((p["sequence"] == keep_sequence) == keep_if) points.push_back(p);
    j["points"] = points;
    std::ofstream((dir / name).string()) << j.dump();
    return (dir / name).string();
  };
  const std::string cow = write("cow.json", "cow100", true);
  const std::string chicken = write("chicken.json", "cow100", false);
  const std::vector<std::string> both = {cow, chicken};
  auto table = ReadResultsFiles(both);
  REQUIRE(table.ok());
  CHECK(table->points.size() == 32);
  CHECK(table->source == cow + ", " + chicken);
  const CompareReport r = Run(*table);
  CHECK(r.averages[Col(r, "dct")].average.bd_rate_percent == Approx(-10.0).margin(1e-6));

  const std::vector<std::string> twice = {cow, cow};
  auto dup = ReadResultsFiles(twice);
  REQUIRE_FALSE(dup.ok());
  CHECK_THAT(dup.status().message(), Catch::Contains("the same (sequence, descriptor)"));

  // One point of cow100's dct curve moved to the other file.
  nlohmann::json extra = all;
  nlohmann::json moved = nlohmann::json::array();
  for (const auto& p : all["points"])
    if (p["sequence"] == "cow100" && p["label"] == "dct" && moved.empty()) moved.push_back(p);
  extra["points"] = moved;
  std::ofstream((dir / "extra.json").string()) << extra.dump();
  nlohmann::json rest = all;
  rest["points"] = nlohmann::json::array();
  for (const auto& p : all["points"])
    if (p != moved[0]) rest["points"].push_back(p);
  std::ofstream((dir / "rest.json").string()) << rest.dump();
  const std::vector<std::string> split = {(dir / "rest.json").string(), (dir / "extra.json").string()};
  auto refused = ReadResultsFiles(split);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.status().message(), Catch::Contains("label \"dct\") is also in"));
  fs::remove_all(dir);
}

TEST_CASE("rd_table: rate axis and metric names round-trip, unknown ones list the known", "[runner]") {
  for (RateAxis a : {RateAxis::kKbps, RateAxis::kBpvf, RateAxis::kBytes}) CHECK(*ParseRateAxis(RateAxisName(a)) == a);
  for (ErrorMetric m : {ErrorMetric::kDaVertex, ErrorMetric::kKg, ErrorMetric::kKgVertexMean, ErrorMetric::kRmseRel,
                        ErrorMetric::kDaSurface})
    CHECK(*ParseErrorMetric(ErrorMetricName(m)) == m);
  CHECK_THAT(ParseRateAxis("kbit").status().message(), Catch::Contains("kbps, bpvf, bytes"));
  CHECK_THAT(ParseErrorMetric("psnr").status().message(), Catch::Contains("da_vertex, kg"));
}

}  // namespace
}  // namespace famc
