#include "bench/runner/curve.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

std::string MessageOf(const std::string& text, ValueKind kind = ValueKind::kQuality) {
  auto r = ParseRdCsv(text, "c.csv", kind);
  REQUIRE_FALSE(r.ok());
  return r.status().message();
}

}  // namespace

TEST_CASE("curve: parses header, points, blank lines, spaces and CRLF", "[runner]") {
  auto r = ParseRdCsv("rate_kbps,psnr_db\r\n\r\n 100 , 30.5\r\n200,+31\n\n1e3,3.2e1", "c.csv");
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  REQUIRE(r->size() == 3);
  CHECK((*r)[0].rate == 100.0);
  CHECK((*r)[0].value == 30.5);
  CHECK((*r)[0].line == 3);
  CHECK((*r)[1].value == 31.0);
  CHECK((*r)[2].rate == 1000.0);
  CHECK((*r)[2].value == 32.0);
  CHECK((*r)[2].line == 6);
}

TEST_CASE("curve: refuses bad lines naming file and line", "[runner]") {
  CHECK_THAT(MessageOf("rate,value\n100,30\n200;31\n"),
             Catch::Contains("c.csv line 3") && Catch::Contains("two comma-separated"));
  CHECK_THAT(MessageOf("rate,value\n100,30\n\n200,31,5\n"), Catch::Contains("c.csv line 4"));
  CHECK_THAT(MessageOf("rate,value\n100,3O\n"),
             Catch::Contains("c.csv line 2") && Catch::Contains("not a pair of numbers"));
  CHECK_THAT(MessageOf("rate,value\n100,nan\n"), Catch::Contains("c.csv line 2") && Catch::Contains("finite"));
  CHECK_THAT(MessageOf("rate,value\ninf,30\n"), Catch::Contains("finite"));
  CHECK_THAT(MessageOf("rate,value\n100,30\n0,31\n"),
             Catch::Contains("c.csv line 3") && Catch::Contains("rate must be > 0"));
  CHECK_THAT(MessageOf("rate,value\n100,30\n-5,31\n"), Catch::Contains("rate must be > 0"));
  CHECK_THAT(MessageOf("rate,value\n100,0.1\n200,0\n", ValueKind::kError),
             Catch::Contains("c.csv line 3") && Catch::Contains("error value must be > 0"));
  // A zero quality is fine (only errors go through a logarithm).
  CHECK(ParseRdCsv("rate,value\n100,0\n", "c.csv").ok());
  CHECK_THAT(MessageOf("100,30\n200,31\n"), Catch::Contains("c.csv line 1") && Catch::Contains("header"));
  CHECK_THAT(MessageOf("\n\n"), Catch::Contains("empty"));
  CHECK_THAT(MessageOf("rate,value\n\n"), Catch::Contains("no RD point"));
  CHECK_THAT(MessageOf("rate,value\n100,\n"), Catch::Contains("c.csv line 2"));
}

TEST_CASE("curve: reads a file and names a missing one", "[runner]") {
  const auto dir = std::filesystem::temp_directory_path() / "famc_curve_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "anchor.csv").string();
  { std::ofstream(path) << "rate,kg\n100,0.5\n200,0.25\n"; }
  auto r = ReadRdCsv(path, ValueKind::kError);
  REQUIRE(r.ok());
  CHECK(r->size() == 2);
  auto missing = ReadRdCsv((dir / "nope.csv").string());
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.status().message(), Catch::Contains("nope.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("curve: quality axis of an error metric and point description", "[runner]") {
  CHECK(QualityOf(0.01, ValueKind::kError) == Approx(20.0).epsilon(1e-15));
  CHECK(QualityOf(37.5, ValueKind::kQuality) == 37.5);
  const std::vector<RdPoint> pts = {{100, 30, 7}, {200, 31, 0}};
  CHECK(DescribePoint("a.csv", pts, 0) == "a.csv line 7: (rate 100, value 30)");
  CHECK(DescribePoint("a", pts, 1) == "a point #1: (rate 200, value 31)");
  CHECK(std::string(ValueKindName(ValueKind::kError)) == "error");
}

TEST_CASE("curve: ValueTrend is +1 / -1 only for a strict rise / fall with the rate, in any point order", "[runner]") {
  using P = std::vector<RdPoint>;
  CHECK(ValueTrend(P{{200, 31}, {100, 30}, {400, 33}}) == 1);  // sorted by rate first
  CHECK(ValueTrend(P{{400, 0.1}, {100, 0.5}, {200, 0.3}}) == -1);
  CHECK(ValueTrend(P{{100, 30}, {200, 31}, {300, 30.5}}) == 0);   // both directions
  CHECK(ValueTrend(P{{100, 30}, {200, 30}}) == 0);                // flat
  CHECK(ValueTrend(P{{100, 0.5}, {100, 0.4}, {200, 0.3}}) == 0);  // equal rates
  CHECK(ValueTrend(P{{100, 30}}) == 0);                           // one point
  CHECK(ValueTrend(P{}) == 0);
}
