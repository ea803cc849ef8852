// The one JSON reader and writer (bench/runner/json_text.h) on hostile text:
// nesting far beyond the limit, repeated keys, numbers that do not fit,
// bytes that are not UTF-8; every error names the source, the line and the
// key path. The committed configs and results still read as nlohmann reads
// them.
#include "bench/runner/json_text.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "famc_test_paths.h"

using namespace famc;

namespace {

std::string ErrorOf(const std::string& text, const std::string& source = "cfg.json") {
  auto j = ParseJsonText(text, source);
  REQUIRE_FALSE(j.ok());
  CHECK(j.status().code() == StatusCode::kInvalidArgument);
  CHECK(j.status().message().rfind(source + ": line ", 0) == 0);
  return j.status().message();
}

// `depth` nested arrays around nothing: "[[[]]]" for 3.
std::string Nested(size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

}  // namespace

TEST_CASE("json text: 150,000 nested arrays are refused at the limit, naming line and path", "[runner]") {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ErrorOf("{\"schema\": 1,\n \"name\": " + Nested(150000) + "}");
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
  // The 65th '[' (line 2, after ` "name": ` and 63 more) is where it stops.
  CHECK_THAT(message, Catch::StartsWith("cfg.json: line 2, column 73 (byte 86): name[0][0]"));
  CHECK_THAT(message, Catch::Contains("nested deeper than 64 levels"));
  // Long paths are cut in the middle.
  CHECK(message.size() < 400);
  std::string objects;
  for (int i = 0; i < 150000; ++i) objects += "{\"a\": ";
  CHECK_THAT(ErrorOf(objects), Catch::Contains("nested deeper than 64 levels"));
}

TEST_CASE("json text: nesting up to the limit is read", "[runner]") {
  auto ok = ParseJsonText(Nested(kMaxJsonDepth), "t.json");
  INFO(ok.status().ToString());
  REQUIRE(ok.ok());
  const FiguresJson* j = &*ok;
  for (int d = 1; d < kMaxJsonDepth; ++d) j = &(*j)[0];
  CHECK(j->is_array());
  CHECK(j->empty());
  CHECK_THAT(ErrorOf(Nested(kMaxJsonDepth + 1)), Catch::Contains("nested deeper than 64 levels"));
}

TEST_CASE("json text: a repeated key is refused naming both lines and the key path", "[runner]") {
  const std::string message = ErrorOf(
      "{\"coders\": [{\"coder\": \"lift\",\n  \"params\": {\"qCoord\": 4,\n"
      "  \"qCoord\": 6}}]}");
  CHECK(message ==
        "cfg.json: line 3, column 3 (byte 58): coders[0].params.qCoord: duplicate key \"qCoord\" (first on line 2): "
        "an object must not repeat a key");
  // Top level, and keys equal to one in another object are fine.
  CHECK_THAT(ErrorOf(R"({"a": 1, "a": 1})"), Catch::Contains("line 1, column 10 (byte 9): a: duplicate key"));
  CHECK(ParseJsonText(R"({"a": {"a": 1}, "b": {"a": 2}})", "t").ok());
}

TEST_CASE("json text: a number out of range names its key path and line", "[runner]") {
  CHECK(ErrorOf("{\"name\": \"t\",\n \"fps\": 1e400}") ==
        "cfg.json: line 2, column 9 (byte 22): fps: number 1e400 is out of range (beyond +-1.8e308, a 64-bit float)");
  CHECK_THAT(ErrorOf(R"({"a": [1, 2, -1e400]})"), Catch::Contains("a[2]: number -1e400 is out of range"));
  // An integer literal beyond 64 bits is refused as written, not rounded.
  CHECK_THAT(
      ErrorOf(R"({"threads": 123456789012345678901234567890})"),
      Catch::Contains("line 1, column 13 (byte 12): threads: integer 123456789012345678901234567890 is out of range"));
  CHECK_THAT(ErrorOf("[-99999999999999999999]"),
             Catch::Contains("column 2 (byte 1): [0]: integer -99999999999999999999"));
  CHECK_THAT(ErrorOf("99999999999999999999"), Catch::Contains("column 1 (byte 0): integer 99999999999999999999"));
  // The 64-bit extremes are exact.
  auto j = ParseJsonText(R"({"u": 18446744073709551615, "i": -9223372036854775808, "x": 1.5e308})", "t");
  REQUIRE(j.ok());
  CHECK((*j)["u"].get<uint64_t>() == 18446744073709551615ull);
  CHECK((*j)["i"].get<int64_t>() == INT64_MIN);
  CHECK((*j)["x"].get<double>() == 1.5e308);
}

TEST_CASE("json text: syntax errors name line, column and path", "[runner]") {
  CHECK_THAT(ErrorOf("{\"name\": }"),
             Catch::StartsWith("cfg.json: line 1, column 10 (byte 9): name: invalid JSON: syntax error"));
  CHECK_THAT(ErrorOf("{\"a\": [1,\n 2,\n"), Catch::Contains("line 3, column 1 (byte 14): a[2]: invalid JSON"));
  CHECK_THAT(ErrorOf(""), Catch::StartsWith("cfg.json: line 1, column 1 (byte 0): invalid JSON"));
  CHECK_THAT(ErrorOf("{} {}"), Catch::Contains("invalid JSON"));
  CHECK_THAT(ErrorOf("{\"name\": \"cfg\xff\"}"),
             Catch::Contains("name: invalid JSON") && Catch::Contains("ill-formed UTF-8"));
  // Not JSON5: no comments, no trailing commas.
  CHECK_THAT(ErrorOf("{\"a\": 1, // x\n}"), Catch::Contains("invalid JSON"));
  CHECK_THAT(ErrorOf("[1, 2,]"), Catch::Contains("invalid JSON"));
}

TEST_CASE("json text: a large object is read in linear time, in file order", "[runner]") {
  std::string text = "{";
  const int n = 200000;
  for (int i = n - 1; i >= 0; --i) text += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + (i ? "," : "");
  text += "}";
  const auto start = std::chrono::steady_clock::now();
  auto j = ParseJsonText(text, "big.json");
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(3));
  REQUIRE(j.ok());
  REQUIRE(j->size() == n);
  CHECK(j->begin().key() == "k199999");
  CHECK((*j)["k0"] == 0);
}

TEST_CASE("json text: invalid UTF-8 is written as U+FFFD, never thrown", "[runner]") {
  FiguresJson j = {{"config_path", "cfg\xff.json"}, {"n", 1}};
  std::string text;
  REQUIRE_NOTHROW(text = JsonText(j));
  CHECK(text == "{\"config_path\":\"cfg\xEF\xBF\xBD.json\",\"n\":1}");
  CHECK(JsonText(j, 1) == "{\n \"config_path\": \"cfg\xEF\xBF\xBD.json\",\n \"n\": 1\n}");
  CHECK(JsonText(nlohmann::json{{"a", "\xc3"}}) == "{\"a\":\"\xEF\xBF\xBD\"}");
  // What is written reads back.
  auto back = ParseJsonText(text, "t");
  REQUIRE(back.ok());
  CHECK((*back)["config_path"] == "cfg\xEF\xBF\xBD.json");
}

TEST_CASE("json text: every committed config and results file reads as nlohmann reads it", "[runner]") {
  namespace fs = std::filesystem;
  int files = 0;
  for (const char* folder : {"configs", "results", "tests/bench/runner/testdata"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(FAMC_SOURCE_DIR) / folder)) {
      if (e.path().extension() != ".json") continue;
      INFO(e.path());
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      auto j = ReadJsonFile(e.path().string());
      INFO(j.status().ToString());
      REQUIRE(j.ok());
      CHECK(*j == FiguresJson::parse(s.str()));
      ++files;
    }
  }
  CHECK(files >= 8);
}
