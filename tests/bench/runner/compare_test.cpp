// compare and rd_table on the hand-made fixture testdata/results_small.json
// (made by testdata/make_fixtures.py from formulas, not by the runner): "dct"
// is "lift" (the anchor) with every rate x 0.9, "pca" has errors 1000x
// smaller (disjoint quality ranges), "none" has one point, and sequence
// chicken40 has da_surface null.
#include "bench/runner/compare.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/rd_table.h"
#include "bench/runner/results_runs.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/results_fixture.h"

namespace famc {
namespace {

namespace fs = std::filesystem;

using test::FixtureJson;
using test::kFixture;
using test::Table;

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

// The fixture changed by `doctor`, written into `dir` as <name>.json; returns
// its path.
std::string Doctored(const test::ScratchDir& dir, const std::string& name,
                     const std::function<void(nlohmann::json&)>& doctor) {
  nlohmann::json j = FixtureJson();
  doctor(j);
  return dir.Write(name + ".json", j.dump());
}

// `words` (NAME=PATH or PATH) through ParseResultsInputs, ReadResultsRuns
// and CompareRuns.
StatusOr<CompareReport> CompareWords(const std::vector<std::string>& words, const CompareOptions& o = {}) {
  ASSIGN_OR_RETURN(const std::vector<ResultsInput> inputs, ParseResultsInputs(words));
  ASSIGN_OR_RETURN(const ResultsRuns runs, ReadResultsRuns(inputs));
  return CompareRuns(runs, o);
}

CompareReport RunWords(const std::vector<std::string>& words, const CompareOptions& o = {}) {
  auto r = CompareWords(words, o);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  return *r;
}

// Every point of `label` with its rates (every axis) x `rate` and its
// da_vertex x `error`.
void Scale(nlohmann::json& j, const std::string& label, double rate, double error) {
  for (auto& p : j["points"]) {
    if (p["label"] != label) continue;
    for (const char* axis : {"kbps", "bpvf", "bytes"}) p["rate"][axis] = p["rate"][axis].get<double>() * rate;
    p["distortion"]["da_vertex"] = p["distortion"]["da_vertex"].get<double>() * error;
  }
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
  // One row per curve, one column per sequence: the columns are aligned,
  // every table row has the same length.
  std::istringstream lines(text);
  std::string line;
  std::vector<size_t> lengths;
  while (std::getline(lines, line))
    if (line.rfind("dct ", 0) == 0 || line.rfind("pca ", 0) == 0 || line.rfind("none ", 0) == 0)
      lengths.push_back(line.size());
  REQUIRE(lengths.size() == 3);
  CHECK(lengths[0] == lengths[1]);
  CHECK(lengths[1] == lengths[2]);
  CHECK_THAT(text, Catch::Contains("\ncurve ") && Catch::Contains(" cow100 ") && Catch::Contains(" chicken40 "));
  CHECK_THAT(text, Catch::Contains("  anchor lift: lift:qAT=12 (qCoord swept)\n"));
  CHECK_THAT(text, Catch::Contains("  pca: lift:qAT=14 (qCoord swept)\n"));

  const FiguresJson j = ToJson(r);
  CHECK(j["mode"] == "anchor");
  CHECK(j["anchor"] == "lift");
  CHECK(j["against"].is_null());
  CHECK(j["sequences"][0]["results"][pca]["anchor"] == "lift");
  CHECK(j["curves"][pca]["descriptor"] == "lift:qAT=14 (qCoord swept)");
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
  const CompareReport r = Run(Table(j, "doctored.json"));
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
  r = Compare(Table(j, "doctored.json"), {});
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

TEST_CASE("rd_table: rate axis and metric names round-trip, unknown ones list the known", "[runner]") {
  for (RateAxis a : {RateAxis::kKbps, RateAxis::kBpvf, RateAxis::kBytes, RateAxis::kKbps1000, RateAxis::kKbpsWithFrame0,
                     RateAxis::kBpvfWithFrame0, RateAxis::kKbps1000WithFrame0})
    CHECK(*ParseRateAxis(RateAxisName(a)) == a);
  CHECK(std::string(RateAxisName(RateAxis::kKbps1000WithFrame0)) == "kbps_1000_with_frame0");
  for (ErrorMetric m : {ErrorMetric::kDaVertex, ErrorMetric::kKg, ErrorMetric::kKgVertexMean, ErrorMetric::kRmseRel,
                        ErrorMetric::kDaSurface})
    CHECK(*ParseErrorMetric(ErrorMetricName(m)) == m);
  CHECK_THAT(ParseRateAxis("kbit").status().message(),
             Catch::Contains("kbps, bpvf, bytes, kbps_1000, kbps_with_frame0"));
  CHECK_THAT(ParseErrorMetric("psnr").status().message(), Catch::Contains("da_vertex, kg"));
}

TEST_CASE("compare: a results file against itself under two names gives exactly 0 for every curve", "[runner]") {
  for (ErrorMetric metric : {ErrorMetric::kDaVertex, ErrorMetric::kKg, ErrorMetric::kRmseRel}) {
    for (BdMethod method : {BdMethod::kPchip, BdMethod::kCubic, BdMethod::kAkima}) {
      CompareOptions o;
      o.metric = metric;
      o.method = method;
      const CompareReport r = RunWords({"before=" + kFixture, "after=" + kFixture}, o);
      CHECK(r.against == "before");  // the first file by default
      CHECK(r.anchor.empty());
      REQUIRE(r.labels == std::vector<std::string>{"after/lift", "after/dct", "after/pca", "after/none"});
      CHECK(r.anchors == std::vector<std::string>{"before/lift", "before/dct", "before/pca", "before/none"});
      for (size_t s = 0; s < r.sequences.size(); ++s) {
        for (size_t l = 0; l < 3; ++l) {
          const BdCell& c = r.cell(s, l);
          INFO(c.sequence << " " << c.label << ": " << c.reason);
          REQUIRE(c.ok());
          // Exactly: the same points give the same fits and integrals.
          CHECK(c.result.bd_rate_percent == 0.0);
          CHECK(c.result.bd_quality == 0.0);
          CHECK(c.result.overlap_fraction == 1.0);
        }
        CHECK(r.cell(s, 3).unavailable == BdUnavailable::kTooFewPoints);  // none: one point
        CHECK_THAT(r.cell(s, 3).reason, Catch::Contains("namesake \"before/none\" has 1 point(s)"));
      }
      for (size_t l = 0; l < 3; ++l) {
        REQUIRE(r.averages[l].ok);
        CHECK(r.averages[l].average.bd_rate_percent == 0.0);
      }
      const std::string text = CompareText(r);
      CHECK_THAT(text, Catch::Contains("against its namesake in \"before\""));
      CHECK_THAT(text, Catch::Contains("after/lift        +0.0 % (100 %)        +0.0 % (100 %)   +0.0 %\n"));
      CHECK_THAT(text, !Catch::Contains("-0.0"));
    }
  }
}

TEST_CASE("compare: a changed run gets the sign and size of its change", "[runner]") {
  const test::ScratchDir scratch("famc_compare");
  // after: lift needs 0.9x the bits, dct has twice the error at each rate.
  const std::string after = Doctored(scratch, "after", [](nlohmann::json& j) {
    Scale(j, "lift", 0.9, 1.0);
    Scale(j, "dct", 1.0, 2.0);
  });
  const CompareReport r = RunWords({"before=" + kFixture, "after=" + after});
  for (size_t s = 0; s < 2; ++s) {
    REQUIRE(r.cell(s, Col(r, "after/lift")).ok());
    CHECK(r.cell(s, Col(r, "after/lift")).result.bd_rate_percent == Approx(-10.0).margin(1e-9));
    // Twice the error: Q 3.01 dB lower, so more bits for the same error.
    REQUIRE(r.cell(s, Col(r, "after/dct")).ok());
    CHECK(r.cell(s, Col(r, "after/dct")).result.bd_rate_percent > 10.0);
    CHECK(r.cell(s, Col(r, "after/dct")).result.bd_quality == Approx(-10 * std::log10(2.0)).margin(1e-9));
    CHECK(r.cell(s, Col(r, "after/pca")).result.bd_rate_percent == 0.0);
  }
  CHECK(r.averages[Col(r, "after/lift")].average.bd_rate_percent == Approx(-10.0).margin(1e-9));
  // The other way round: before against after needs 1/0.9 the bits.
  CompareOptions o;
  o.against = "after";
  const CompareReport back = RunWords({"before=" + kFixture, "after=" + after}, o);
  CHECK(back.labels[0] == "before/lift");
  CHECK(back.anchors[0] == "after/lift");
  CHECK(back.cell(0, 0).result.bd_rate_percent == Approx(100.0 / 9).margin(1e-9));
}

TEST_CASE("compare: curves without a namesake or lost by a run are n/a with the reason", "[runner]") {
  const test::ScratchDir scratch("famc_compare");
  // after: pca renamed pca2, dct gone from chicken40.
  const std::string after = Doctored(scratch, "after", [](nlohmann::json& j) {
    nlohmann::json kept = nlohmann::json::array();
    for (auto p : j["points"]) {
      if (p["label"] == "pca") p["label"] = "pca2";
      if (!(p["label"] == "dct" && p["sequence"] == "chicken40")) kept.push_back(p);
    }
    j["points"] = kept;
  });
  const CompareReport r = RunWords({"before=" + kFixture, "after=" + after});
  // The reference's labels first, then the run's own.
  REQUIRE(r.labels == std::vector<std::string>{"after/lift", "after/dct", "after/pca", "after/none", "after/pca2"});
  const size_t dct = Col(r, "after/dct"), pca = Col(r, "after/pca"), pca2 = Col(r, "after/pca2");
  for (size_t s = 0; s < 2; ++s) {
    CHECK(r.cell(s, pca).unavailable == BdUnavailable::kNoPoints);
    CHECK_THAT(r.cell(s, pca).reason, Catch::Contains("\"after/pca\" has no points"));
    CHECK(r.cell(s, pca2).unavailable == BdUnavailable::kNoNamesake);
    CHECK_THAT(r.cell(s, pca2).reason, Catch::Contains("\"before\" has no curve \"pca2\" on sequence \"" +
                                                       r.sequences[s] + "\" (no namesake of \"after/pca2\")"));
  }
  CHECK(r.cell(0, dct).ok());
  CHECK(r.cell(1, dct).unavailable == BdUnavailable::kNoPoints);
  CHECK_FALSE(r.averages[dct].ok);
  CHECK_THAT(r.averages[dct].reason, Catch::Contains("chicken40"));
  const std::string text = CompareText(r);
  CHECK_THAT(text, Catch::Contains("n/a (no namesake)"));
  CHECK_THAT(text, Catch::Contains("n/a (no points)"));
  CHECK_THAT(text, Catch::Contains("cow100 / after/pca2: n/a: \"before\" has no curve \"pca2\""));
}

TEST_CASE("compare: --anchor over several files, and the refused combinations", "[runner]") {
  CompareOptions o;
  o.anchor = "before/lift";
  const CompareReport r = RunWords({"before=" + kFixture, "after=" + kFixture}, o);
  CHECK(r.anchor == "before/lift");
  CHECK(r.against.empty());
  REQUIRE(r.labels.size() == 7);  // every curve of both runs but the anchor
  CHECK(r.cell(0, Col(r, "after/lift")).result.bd_rate_percent == 0.0);
  CHECK(r.cell(0, Col(r, "after/dct")).result.bd_rate_percent == Approx(-10.0).margin(1e-9));

  auto refused = [](const std::vector<std::string>& words, const CompareOptions& options) {
    auto rr = CompareWords(words, options);
    REQUIRE_FALSE(rr.ok());
    CHECK(rr.status().code() == StatusCode::kInvalidArgument);
    return rr.status().message();
  };
  const std::vector<std::string> two = {"before=" + kFixture, "after=" + kFixture};
  o.anchor = "lift";  // with several files a curve is NAME/label
  CHECK_THAT(refused(two, o),
             Catch::Contains("anchor label \"lift\" has no points") && Catch::Contains("before/lift, before/dct"));
  o.against = "after";
  CHECK_THAT(refused(two, o), Catch::Contains("exclude each other"));
  o.anchor.clear();
  o.against = "yesterday";
  CHECK_THAT(refused(two, o),
             Catch::Contains("--against yesterday: no results file of that name (names: before, after)"));
  o.against = "before";
  CHECK_THAT(refused({kFixture}, o), Catch::Contains("needs two or more results files"));
}

// The lines of a text table block and of the Markdown tables: everything
// between the header lines and the legend.
std::vector<std::string> TableLines(const std::string& text, bool markdown) {
  std::vector<std::string> out;
  std::istringstream lines(text.substr(0, text.find(markdown ? "\nLegend" : "\nlegend")));
  std::string line;
  for (int skip = markdown ? 3 : 4; skip > 0 && std::getline(lines, line);) --skip;
  while (std::getline(lines, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

// The cells of a Markdown table row ("| a | b \| c |" -> a, b | c), trimmed.
std::vector<std::string> MdCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

TEST_CASE("compare: tables fit in 100 columns, long names go to the legend", "[runner]") {
  // Seven sequences with names over 22 bytes (cow100's points under each)
  // and a label "dct|..." over 24 bytes with a '|' Markdown must escape.
  const std::string long_label = "dct|with-a-label-far-too-long-for-a-column";
  nlohmann::json j = FixtureJson();
  nlohmann::json points = nlohmann::json::array(), sequences = nlohmann::json::array();
  for (int k = 1; k <= 7; ++k) {
    const std::string name = "cow100-frames-0-to-100-copy-" + std::to_string(k);
    nlohmann::json facts = j["sequences"][0];
    facts["name"] = name;
    sequences.push_back(facts);
    for (auto p : j["points"]) {
      if (p["sequence"] != "cow100") continue;
      p["sequence"] = name;
      if (p["label"] == "dct") p["label"] = long_label;
      points.push_back(p);
    }
  }
  j["sequences"] = sequences;
  j["points"] = points;
  const CompareReport r = Run(Table(j, "wide.json"));
  REQUIRE(r.sequences.size() == 7);

  const std::string text = CompareText(r);
  const std::vector<std::string> lines = TableLines(text, false);
  size_t blocks = 0;
  for (const std::string& line : lines) {
    INFO(line);
    CHECK(line.size() <= kCompareTableWidth);
    blocks += line.rfind("curve ", 0) == 0;
  }
  CHECK(blocks >= 2);
  // Every column is in some block, "average" in the last; long names keyed.
  for (int k = 1; k <= 7; ++k) {
    CHECK_THAT(text,
               Catch::Contains(" s" + std::to_string(k) + "\n") || Catch::Contains(" s" + std::to_string(k) + " "));
    CHECK_THAT(
        text, Catch::Contains("  s" + std::to_string(k) + ": cow100-frames-0-to-100-copy-" + std::to_string(k) + "\n"));
  }
  CHECK_THAT(lines.back(), Catch::StartsWith("none"));
  CHECK_THAT(text, Catch::Contains("\n[1]   ") || Catch::Contains("\n[1]  "));
  CHECK_THAT(text, Catch::Contains("  [1] = " + long_label + ": dct:qAT=12 (qCoord swept)\n"));
  CHECK_THAT(text, !Catch::Contains("curve  " + long_label));

  const std::string md = CompareMarkdown(r);
  const std::vector<std::string> rows = TableLines(md, true);
  const std::regex separator(R"(^\|:-+\|(-+:\|)+$)");
  size_t header_cells = 0, tables = 0;
  std::vector<std::string> headers;
  for (size_t i = 0; i < rows.size(); ++i) {
    INFO(rows[i]);
    CHECK(rows[i].size() <= kCompareTableWidth);
    REQUIRE(rows[i].front() == '|');
    REQUIRE(rows[i].back() == '|');
    if (i + 1 < rows.size() && std::regex_match(rows[i + 1], separator)) {
      header_cells = MdCells(rows[i]).size();
      for (const std::string& h : MdCells(rows[i])) headers.push_back(h);
      ++tables;
      ++i;
      continue;
    }
    CHECK(MdCells(rows[i]).size() == header_cells);
  }
  CHECK(tables >= blocks);  // wider gaps: as many blocks or more
  CHECK(std::count(headers.begin(), headers.end(), "average") == 1);
  CHECK(std::count(headers.begin(), headers.end(), "s7") == 1);
  CHECK_THAT(md, Catch::Contains("- [1] = " + long_label + ": `dct:qAT=12 (qCoord swept)`\n"));
}

TEST_CASE("compare: the Markdown and JSON forms parse and carry the table", "[runner]") {
  const CompareReport r = RunWords({"before=" + kFixture, "after=" + kFixture});
  const std::string md = CompareMarkdown(r);
  const std::vector<std::string> rows = TableLines(md, true);
  REQUIRE(rows.size() == 2 + 4);  // header, separator, one row per curve
  CHECK(MdCells(rows[0]) == std::vector<std::string>{"curve", "cow100", "chicken40", "average"});
  CHECK(MdCells(rows[2]) == std::vector<std::string>{"after/lift", "+0.0 % (100 %)", "+0.0 % (100 %)", "+0.0 %"});
  CHECK(MdCells(rows[5]) ==
        std::vector<std::string>{"after/none", "n/a (too few points)", "n/a (too few points)", "n/a"});
  CHECK_THAT(md, Catch::StartsWith("**BD-rate of every curve against its namesake in \"before\"**"));
  CHECK_THAT(md, Catch::Contains("\n- after/dct: `dct:qAT=12 (qCoord swept)`\n"));
  CHECK_THAT(md, Catch::Contains("\nNotes:\n\n- cow100 / after/none: n/a: "));

  const nlohmann::json j = nlohmann::json::parse(ToJson(r).dump());
  CHECK(j["mode"] == "against");
  CHECK(j["against"] == "before");
  CHECK(j["anchor"].is_null());
  CHECK(j["curves"][1] == nlohmann::json({{"label", "after/dct"},
                                          {"descriptor", "dct:qAT=12 (qCoord swept)"},
                                          {"anchor", "before/dct"},
                                          {"anchor_descriptor", "dct:qAT=12 (qCoord swept)"}}));
  for (const auto& seq : j["sequences"]) {
    for (const auto& cell : seq["results"]) {
      INFO(cell.dump());
      if (cell["label"] == "after/none") {
        CHECK(cell["unavailable"] == "too few points");
      } else {
        CHECK(cell["bd_rate_percent"].get<double>() == 0.0);
        CHECK(cell["anchor"] == "before/" + cell["label"].get<std::string>().substr(6));
      }
    }
  }
  CHECK(j["averages"][0]["bd_rate_percent"].get<double>() == 0.0);
}

// The fixture with "dct" an external coder "draco-cli" whose frame-0 bytes
// are unknown (its kbps, bpvf and kbps_1000 null).
nlohmann::json ExternalFixture(const std::string& label = "draco-cli") {
  nlohmann::json j = FixtureJson();
  test::MakeFrame0Unknown(j, "dct", label);
  return j;
}

TEST_CASE("compare: a curve without frame-0 bytes puts every curve on the rate with frame 0, and says so", "[runner]") {
  const ResultsTable external = Table(ExternalFixture(), "ext.json");
  const ResultsTable fixture = *ReadResults(kFixture);
  const std::pair<RateAxis, RateAxis> axes[] = {{RateAxis::kKbps, RateAxis::kKbpsWithFrame0},
                                                {RateAxis::kBpvf, RateAxis::kBpvfWithFrame0},
                                                {RateAxis::kKbps1000, RateAxis::kKbps1000WithFrame0}};
  for (const auto& [asked, used] : axes) {
    INFO(RateAxisName(asked));
    CompareOptions o;
    o.rate = asked;
    const CompareReport r = Run(external, o);
    CHECK(r.options.rate == used);
    CHECK(r.rate_basis.requested == asked);
    CHECK(r.rate_basis.switched());
    CHECK(r.rate_basis.reason == "the frame-0 share of external 'draco-cli' is unknown");
    // The same BD-rates as the fixture's (dct's curve with its frame 0
    // known) on the with-frame-0 axis asked for directly.
    o.rate = used;
    const CompareReport direct = Run(fixture, o);
    CHECK_FALSE(direct.rate_basis.switched());
    REQUIRE(r.labels.size() == direct.labels.size());
    for (size_t s = 0; s < r.sequences.size(); ++s) {
      for (size_t l = 0; l < r.labels.size(); ++l) {
        const BdCell& a = r.cell(s, l);
        const BdCell& b = direct.cell(s, l);
        CHECK(a.unavailable == b.unavailable);
        if (a.ok() && b.ok()) CHECK(a.result.bd_rate_percent == b.result.bd_rate_percent);
      }
    }
    const BdCell& c = r.cell(0, Col(r, "draco-cli"));
    REQUIRE(c.ok());
    // Frame 0 is most of the bytes: dct's 10 % fewer bytes without it are
    // a few percent of the whole stream.
    CHECK(c.result.bd_rate_percent > -5.0);
    CHECK(c.result.bd_rate_percent < -0.5);
  }

  const CompareReport r = Run(external);
  const std::string note =
      "rate: kbps_with_frame0 (every curve, instead of kbps: the frame-0 share of external 'draco-cli' is unknown)";
  CHECK_THAT(CompareText(r), Catch::Contains("\nerror: da_vertex (Q = -10 log10(error)), " + note + ", fit: pchip\n"));
  CHECK_THAT(CompareMarkdown(r), Catch::Contains(note));
  const nlohmann::json j = nlohmann::json::parse(ToJson(r).dump());
  CHECK(j["rate"] == "kbps_with_frame0");
  CHECK(j["rate_requested"] == "kbps");
  CHECK_THAT(j["rate_note"].get<std::string>(), Catch::Contains("external 'draco-cli' is unknown"));

  // An axis with frame 0 asked for, or bytes, is kept and nothing is said.
  for (RateAxis kept : {RateAxis::kKbpsWithFrame0, RateAxis::kBytes}) {
    CompareOptions o;
    o.rate = kept;
    const CompareReport k = Run(external, o);
    CHECK(k.options.rate == kept);
    CHECK_FALSE(k.rate_basis.switched());
    CHECK(k.rate_basis.reason.empty());
    CHECK_THAT(CompareText(k), Catch::Contains(std::string("rate: ") + RateAxisName(kept) + ", fit"));
    CHECK_FALSE(ToJson(k).contains("rate_note"));
  }
}

TEST_CASE("compare: runs side by side share one rate basis, and several unknown curves are named", "[runner]") {
  test::ScratchDir dir("famc_compare");
  nlohmann::json j = ExternalFixture("dct");
  const std::string after = dir.Write("after.json", j.dump());
  // The reference's curves are known, the run's dct is not: every curve of
  // both goes on kbps_with_frame0, where dct's rates did not change (0 %).
  const CompareReport r = RunWords({"before=" + kFixture, "after=" + after});
  CHECK(r.options.rate == RateAxis::kKbpsWithFrame0);
  CHECK(r.rate_basis.reason == "the frame-0 share of external 'after/dct' is unknown");
  const BdCell& dct = r.cell(0, Col(r, "after/dct"));
  REQUIRE(dct.ok());
  CHECK(dct.result.bd_rate_percent == 0.0);
  CHECK(r.cell(1, Col(r, "after/lift")).result.bd_rate_percent == 0.0);

  test::MakeFrame0Unknown(j, "pca", "pca");
  test::MakeFrame0Unknown(j, "lift", "lift");
  const CompareReport three = Run(Table(j, "three.json"));
  CHECK(three.rate_basis.reason ==
        "the frame-0 shares of external 'lift', external 'dct' and external 'pca' are unknown");
  test::MakeFrame0Unknown(j, "none", "none");
  CHECK(Run(Table(j, "four.json")).rate_basis.reason ==
        "the frame-0 shares of external 'lift', external 'dct', external 'pca' and 1 more are unknown");
}

TEST_CASE("compare: with every frame 0 known, frame0_known changes no output", "[runner]") {
  nlohmann::json known = FixtureJson();
  for (auto& p : known["points"]) p["rate"]["frame0_known"] = true;
  for (RateAxis rate : {RateAxis::kKbps, RateAxis::kBpvf}) {
    CompareOptions o;
    o.rate = rate;
    const CompareReport a = Run(Table(FixtureJson(), "f.json"), o);
    const CompareReport b = Run(Table(known, "f.json"), o);
    CHECK_FALSE(b.rate_basis.switched());
    CHECK(CompareText(a) == CompareText(b));
    CHECK(CompareMarkdown(a) == CompareMarkdown(b));
    CHECK(ToJson(a).dump() == ToJson(b).dump());
    CHECK_THAT(CompareText(b), Catch::Contains(std::string("rate: ") + RateAxisName(rate) + ", fit"));
    CHECK_FALSE(Catch::Contains("ailed points").match(CompareText(b)));
    CHECK_FALSE(ToJson(b).contains("failed_points"));
    CHECK_FALSE(ToJson(b).contains("rate_requested"));
  }
}

TEST_CASE("compare: failed points are in no curve and listed under the table", "[runner]") {
  nlohmann::json j = FixtureJson();
  j["failed_points"] = nlohmann::json::array(
      {test::FailedPointJson("cow100", "dct", 9, "dct: encoder crashed\nsecond line of the message")});
  const CompareReport plain = Run(Table(FixtureJson(), "f.json"));
  const CompareReport r = Run(Table(j, "f.json"));
  REQUIRE(r.failed.size() == 1);
  CHECK(r.cell(0, Col(r, "dct")).points == 5);  // not in the curve
  const std::string text = CompareText(r);
  // The table and notes as without it, then the list.
  CHECK_THAT(text, Catch::StartsWith(CompareText(plain)));
  CHECK(text.substr(CompareText(plain).size()) ==
        "\nfailed points (in no curve: their runs failed):\n"
        "  f.json: 1 failed point(s), not in any curve:\n"
        "    cow100 / dct (dct:qCoord=9,qAT=12): dct: encoder crashed\n");
  const std::string md = CompareMarkdown(r);
  CHECK_THAT(md, Catch::EndsWith("\nFailed points (in no curve: their runs failed):\n\n"
                                 "- f.json: 1 failed point(s), not in any curve:\n"
                                 "  - cow100 / dct (dct:qCoord=9,qAT=12): dct: encoder crashed\n"));
  const nlohmann::json js = nlohmann::json::parse(ToJson(r).dump());
  REQUIRE(js["failed_points"].size() == 1);
  CHECK(js["failed_points"][0]["file"] == "f.json");
  CHECK(js["failed_points"][0]["count"] == 1);
  CHECK(js["failed_points"][0]["points"][0]["message"] == "dct: encoder crashed\nsecond line of the message");
  CHECK(js["failed_points"][0]["points"][0]["descriptor"] == "dct:qCoord=9,qAT=12");

  // Many: the first five, then a count and where to find them.
  for (int q = 10; q < 16; ++q) j["failed_points"].push_back(test::FailedPointJson("chicken40", "pca", q, "timeout"));
  const std::string many = CompareText(Run(Table(j, "f.json")));
  CHECK_THAT(many, Catch::Contains("  f.json: 7 failed point(s), not in any curve:\n"));
  CHECK_THAT(many, Catch::Contains("    chicken40 / pca (pca:qCoord=13,qAT=12): timeout\n"));
  CHECK_FALSE(Catch::Contains("qCoord=14").match(many));
  CHECK_THAT(many, Catch::EndsWith("    ... and 2 more: see \"failed_points\" in f.json\n"));

  // Runs: each file's own, named like its curves.
  test::ScratchDir dir("famc_compare");
  const std::string after = dir.Write("after.json", j.dump());
  const CompareReport runs = RunWords({"before=" + kFixture, "after=" + after});
  REQUIRE(runs.failed.size() == 7);
  CHECK(runs.failed[0].label == "after/dct");
  CHECK(runs.failed[0].file == "after=" + after);
  CHECK_THAT(CompareText(runs), Catch::Contains("  after=" + after + ": 7 failed point(s), not in any curve:\n"));
}

TEST_CASE("rd_table: rates without frame 0 may be null, failed_points are read and checked", "[runner]") {
  const ResultsTable t = Table(ExternalFixture(), "ext.json");
  const ResultPoint* p = t.Find("cow100", "dct:qCoord=4,qAT=12");
  REQUIRE(p != nullptr);
  CHECK_FALSE(p->frame0_known);
  CHECK(t.Find("cow100", "lift:qCoord=4,qAT=12")->frame0_known);
  auto kbps = RateOf(*p, RateAxis::kKbps);
  REQUIRE_FALSE(kbps.ok());
  CHECK_THAT(kbps.status().message(),
             Catch::Contains("ext.json: points[5].rate.kbps: null") && Catch::Contains("kbps_with_frame0"));
  CHECK(*RateOf(*p, RateAxis::kKbpsWithFrame0) == p->json["rate"]["kbps_with_frame0"].get<double>());
  CHECK(*RateOf(*p, RateAxis::kKbps1000WithFrame0) == p->json["rate"]["kbps_1000_with_frame0"].get<double>());
  for (RateAxis a : {RateAxis::kKbps, RateAxis::kBpvf, RateAxis::kKbps1000}) {
    CHECK_FALSE(CountsFrame0(a));
    CHECK(CountsFrame0(WithFrame0(a)));
  }
  CHECK(WithFrame0(RateAxis::kBytes) == RateAxis::kBytes);

  auto bad = [](const nlohmann::json& doc) { return ParseResults(doc.dump(), "bad.json").status(); };
  nlohmann::json j = FixtureJson();
  j["points"][3]["rate"]["bytes"] = nullptr;
  CHECK_THAT(bad(j).message(), Catch::Contains("bad.json: points[3].rate.bytes: expected a number, got null"));
  j = FixtureJson();
  j["points"][3]["rate"]["frame0_known"] = "no";
  CHECK_THAT(bad(j).message(), Catch::Contains("points[3].rate.frame0_known: expected true or false, got string"));
  j = FixtureJson();
  j["points"][3]["rate"]["kbps_with_frame0"] = "x";
  CHECK_THAT(bad(j).message(), Catch::Contains("points[3].rate.kbps_with_frame0: expected a number or null"));
  j = FixtureJson();
  j["failed_points"] = {{"sequence", "cow100"}};
  CHECK_THAT(bad(j).message(), Catch::Contains("bad.json: failed_points: expected an array, got object"));
  j["failed_points"] = nlohmann::json::array({test::FailedPointJson("cow100", "dct", 9, "x")});
  j["failed_points"][0].erase("message");
  CHECK_THAT(bad(j).message(), Catch::Contains("bad.json: failed_points[0].message: missing"));
}

}  // namespace
}  // namespace famc
