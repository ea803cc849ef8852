// The CSV table of a results file (bench/runner/results_csv.h): every scalar
// of every point is a column, and the text, read back by an RFC 4180 reader
// written here, gives the same cells.
#include "bench/runner/results_csv.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/core/file_io.h"
#include "tests/bench/runner/results_test_util.h"

using namespace famc;
using famc::testing::MakePoint;

namespace {

// An RFC 4180 reader (the oracle): records end at CRLF outside quotes, a
// quoted field may hold commas, CR, LF and doubled quotes. Fails the test on
// text a conforming writer would not produce.
std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '"') {
      REQUIRE(field.empty());  // a quote only opens a field
      ++i;
      while (true) {
        REQUIRE(i < text.size());  // an unterminated quote
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += text[i++];
      }
      REQUIRE((i == text.size() || text[i] == ',' || text[i] == '\r'));
    } else if (text[i] == ',') {
      record.push_back(std::move(field));
      field.clear();
      ++i;
    } else if (text[i] == '\r') {
      REQUIRE(i + 1 < text.size());
      REQUIRE(text[i + 1] == '\n');  // CRLF only
      record.push_back(std::move(field));
      field.clear();
      records.push_back(std::move(record));
      record.clear();
      i += 2;
    } else {
      REQUIRE(text[i] != '\n');  // a bare LF outside quotes
      field += text[i++];
    }
  }
  REQUIRE(record.empty());  // the last record ends with CRLF too
  REQUIRE(field.empty());
  return records;
}

ResultsFile MakeResults() {
  ResultsFile r;
  r.points.push_back(MakePoint("cow100", "lift", 6));
  PointResult none;
  none.sequence = "chicken";
  none.label = "raw \"floats\"";  // a quote in a cell
  none.coder = "none";
  none.descriptor = "none";
  none.timings.stages = {{"write", {0.01, 0.01, 0.02}}};
  r.points.push_back(none);
  PointResult tagged = MakePoint("cow100", "tagged", 8);
  tagged.params.back().text = "two words";
  tagged.params.push_back(PointParam::Integer("extra", 1));
  tagged.descriptor = "tagged:qCoord=8,tag=two words,extra=1";
  r.points.push_back(tagged);
  return r;
}

// Every scalar leaf of `j` by its '.'-joined path (the test's own walk).
void Leaves(const FiguresJson& j, const std::string& path, std::map<std::string, FiguresJson>* out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) Leaves(*it, path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (!j.is_array()) {
    (*out)[path] = j;
  }
}

}  // namespace

TEST_CASE("results_csv: one row per point, every scalar a column, read back equal", "[runner]") {
  const ResultsFile r = MakeResults();
  const CsvTable table = PointsCsvTable(r);
  const std::string text = CsvText(table);
  const auto records = ReadCsv(text);
  REQUIRE(records.size() == 1 + r.points.size());
  CHECK(records[0] == table.header);
  for (size_t i = 0; i < table.rows.size(); ++i) CHECK(records[i + 1] == table.rows[i]);

  std::map<std::string, size_t> column;
  for (size_t c = 0; c < table.header.size(); ++c) {
    INFO(table.header[c]);
    CHECK(column.emplace(table.header[c], c).second);  // no column twice
  }
  const std::vector<std::string> first = {"sequence", "label", "coder", "descriptor", "param.qCoord"};
  CHECK(std::vector<std::string>(table.header.begin(), table.header.begin() + 5) == first);
  // Each scalar of each point's JSON has its column with the JSON's value.
  for (size_t i = 0; i < r.points.size(); ++i) {
    std::map<std::string, FiguresJson> leaves;
    Leaves(ToJson(r.points[i]), "", &leaves);
    for (const auto& [path, value] : leaves) {
      if (path == "swept") {  // null: no ladder, both swept columns empty
        CHECK(records[i + 1][column.at("swept.key")].empty());
        CHECK(records[i + 1][column.at("swept.value")].empty());
        continue;
      }
      std::string name = path;
      if (name.rfind("params.", 0) == 0) name = "param." + name.substr(7);
      INFO("point " << i << ": " << name);
      REQUIRE(column.count(name));
      const std::string& cell = records[i + 1][column.at(name)];
      if (value.is_string())
        CHECK(cell == value.get<std::string>());
      else if (value.is_boolean())
        CHECK(cell == (value.get<bool>() ? "true" : "false"));
      else if (value.is_null() || (value.is_number_float() && std::isnan(value.get<double>())))
        CHECK(cell.empty());  // NaN is null in the file
      else if (value.is_number_integer())
        CHECK(cell == value.dump());
      else
        CHECK(std::stod(cell) == value.get<double>());  // exact: round-trip text
      if (value.is_number_float() && std::isfinite(value.get<double>()))
        CHECK(cell.find_first_of(".e") != std::string::npos);  // a real reads as a real
    }
  }
  const auto& lift = records[1];
  CHECK(lift[column.at("descriptor")] == "lift:qCoord=6,qAT=12");
  CHECK(lift[column.at("param.qCoord")] == "6");  // an integer, not 6.0
  CHECK(lift[column.at("param.scale")] == "2.0");
  CHECK(lift[column.at("swept.key")] == "qCoord");
  CHECK(lift[column.at("swept.value")] == "6");
  CHECK(lift[column.at("rate.bytes_by_chunk.residual")] == "8105");
  CHECK(lift[column.at("rate.bpvf")] == "0.3333333333333333");
  CHECK(lift[column.at("distortion.da_surface")].empty());      // NaN: missing
  CHECK(lift[column.at("distortion.da_vertex")] == "1.5e-05");  // below 0.1: scientific
  CHECK(lift[column.at("param.globalRMSE")] == "2.5e-03");
  CHECK(lift[column.at("rate.kbps")] == "123.456789012345");
  CHECK(lift[column.at("timings.decode_seconds.min")] == "0.25");
  CHECK(lift[column.at("timings.stages.segmentation.median")] == "0.8");
  CHECK(lift[column.at("timings.stages.write.median")].empty());  // another coder's stage
  CHECK(lift[column.at("peak_rss_bytes")] == "123456789");
  CHECK(lift[column.at("param.tag")] == "a b");
  CHECK(lift[column.at("param.extra")].empty());  // another coder's parameter
  const auto& none = records[2];
  CHECK(none[column.at("label")] == "raw \"floats\"");
  CHECK(none[column.at("param.qCoord")].empty());
  CHECK(none[column.at("swept.key")].empty());
  CHECK(none[column.at("swept.value")].empty());
  CHECK(none[column.at("timings.stages.write.max")] == "2e-02");
  CHECK(records[3][column.at("param.tag")] == "two words");
  // No per-frame series.
  for (const std::string& h : table.header) CHECK(h.find("per_frame") == std::string::npos);
  // Quoting: only where needed, quotes doubled.
  CHECK_THAT(text, Catch::Contains(",\"lift:qCoord=6,qAT=12\","));
  CHECK_THAT(text, Catch::Contains(",\"raw \"\"floats\"\"\","));
  CHECK_THAT(text, Catch::StartsWith("sequence,label,coder,descriptor,param.qCoord,"));
}

TEST_CASE("results_csv: groups keep the point's order, columns their first appearance", "[runner]") {
  const CsvTable table = PointsCsvTable(MakeResults());
  auto at = [&](const std::string& name) {
    return std::find(table.header.begin(), table.header.end(), name) - table.header.begin();
  };
  CHECK(at("param.extra") < at("swept.key"));  // a later coder's parameter stays among the parameters
  CHECK(at("swept.value") < at("rate.bytes"));
  CHECK(at("rate.fps") < at("distortion.kg"));
  CHECK(at("distortion.diag0") < at("timings.repetitions"));
  CHECK(at("timings.stages.write.max") < at("peak_rss_bytes"));
  CHECK(table.header.back() == "peak_rss_bytes");
}

TEST_CASE("results_csv: a file without points is a header of the fixed columns", "[runner]") {
  const CsvTable table = PointsCsvTable(ResultsFile{});
  CHECK(table.rows.empty());
  CHECK(CsvText(table) == "sequence,label,coder,descriptor,swept.key,swept.value\r\n");
}

TEST_CASE("results_csv: cells with CR or LF are quoted", "[runner]") {
  CsvTable t;
  t.header = {"a", "b"};
  t.rows = {{"line\nbreak", "cr\rhere"}, {"", "plain"}};
  const std::string text = CsvText(t);
  CHECK(text == "a,b\r\n\"line\nbreak\",\"cr\rhere\"\r\n,plain\r\n");
  CHECK(ReadCsv(text)[1] == t.rows[0]);
}
