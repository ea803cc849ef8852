// The results schema (bench/runner/results.h): write -> read -> equal, and
// reading errors that name the file and the key.
#include "bench/runner/results.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"

using namespace famc;
namespace fs = std::filesystem;

namespace {

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("famc_results_" + std::to_string(::getpid()) + "_" + name)).string();
}

PointResult MakePoint(const std::string& sequence, const std::string& label, double q) {
  PointResult p;
  p.sequence = sequence;
  p.label = label;
  p.coder = label;
  p.descriptor = label + ":qCoord=" + std::to_string(static_cast<int>(q)) + ",qAT=12";
  p.params = {{"qCoord", q}, {"qAT", 12}};
  p.swept = std::make_pair(std::string("qCoord"), q);
  p.rate.bytes = 12345;
  p.rate.bytes_frame0 = 2000;
  p.rate.bytes_by_chunk = {40, 2000, 300, 200, 900, 800, 8105};
  p.rate.bpvf = 1.0 / 3.0;
  p.rate.kbps = 123.456789012345;
  p.rate.kbps_1000 = 126.4;
  p.rate.bpvf_with_frame0 = 0.4;
  p.rate.kbps_with_frame0 = 150.25;
  p.rate.kbps_1000_with_frame0 = 153.9;
  p.distortion.kg = 0.1 * q;
  p.distortion.kg_vertex_mean = 0.07;
  p.distortion.kg_denominator = 730.1;
  p.distortion.kg_vertex_mean_denominator = 4556.8;
  p.distortion.rmse = 1e-3;
  p.distortion.rmse_rel = 2e-5;
  p.distortion.da_vertex = 1.5e-5;
  p.distortion.da_surface = std::numeric_limits<double>::quiet_NaN();  // not computed
  p.distortion.max_err = 0.01;
  p.distortion.diag0 = 50.5;
  p.distortion.per_frame_rmse = {0, 1e-3, 2e-3};
  p.timings.repetitions = 3;
  p.timings.encode_seconds = {1.5, 1.25, 2.0};
  p.timings.decode_seconds = {0.5, 0.25, 0.75};
  p.timings.metrics_seconds = {0.1, 0.1, 0.2};
  p.timings.stages = {{"segmentation", {0.8, 0.7, 0.9}}, {"affine", {0.1, 0.1, 0.1}}};
  p.peak_rss_bytes = 123456789;
  return p;
}

ResultsFile MakeResults() {
  ResultsFile r;
  r.provenance.git_commit = std::string(40, 'a');
  r.provenance.git_dirty = true;
  r.provenance.compiler = "GNU 12.2.0";
  r.provenance.flags = "-O3 -DNDEBUG";
  r.provenance.build_type = "Release";
  r.provenance.threads = 2;
  r.provenance.date = "2026-12-13T18:00:00Z";
  r.provenance.config_path = "configs/ci.json";
  r.provenance.config_sha256 = std::string(64, 'b');
  r.provenance.shard = "merged";
  r.provenance.merged_from = {{"a.json", std::string(40, 'a'), true, std::string(64, 'b'), "1/2"}};
  r.config = FiguresJson::parse(R"({"name": "t", "sequences": [], "coders": []})");
  SequenceResult s;
  s.name = "cow100";
  s.data = "cow";
  s.frames = std::make_pair(0, 100);
  s.input_sha256 = std::string(64, 'c');
  s.facts.source = "data/cow";
  s.facts.format = "obj";
  s.facts.num_vertices = 2904;
  s.facts.num_frames = 100;
  s.facts.num_triangles = 5804;
  s.facts.bbox_frame0.min = {-1, -2, -3};
  s.facts.bbox_frame0.max = {1, 2, 3.5};
  s.facts.bbox_all_frames.max = {4, 5, 6};
  s.facts.diag0 = 7.5;
  r.sequences.push_back(s);
  r.points.push_back(MakePoint("cow100", "lift", 6));
  PointResult none = MakePoint("cow100", "none", 0);
  none.descriptor = "none";
  none.params.clear();
  none.swept.reset();
  none.timings.stages.clear();
  r.points.push_back(none);
  return r;
}

}  // namespace

TEST_CASE("results: the schema round-trips through a file", "[runner]") {
  const ResultsFile r = MakeResults();
  const std::string path = TempPath("roundtrip.json");
  REQUIRE(WriteResultsFile(path, r).ok());
  auto back = ReadResultsFile(path);
  fs::remove(path);
  INFO(back.status().ToString());
  REQUIRE(back.ok());
  CHECK(ToJson(*back).dump() == ToJson(r).dump());
  CHECK(back->provenance == r.provenance);
  REQUIRE(back->points.size() == 2);
  const PointResult& p = back->points[0];
  CHECK(p.rate.kbps == r.points[0].rate.kbps);  // exact: doubles are written in round-trip form
  CHECK(p.rate.bpvf == 1.0 / 3.0);
  CHECK(p.rate.bytes_by_chunk == r.points[0].rate.bytes_by_chunk);
  CHECK(std::isnan(p.distortion.da_surface));  // null in the file
  CHECK(p.distortion.per_frame_rmse == r.points[0].distortion.per_frame_rmse);
  CHECK(p.timings == r.points[0].timings);
  CHECK(p.swept == r.points[0].swept);
  CHECK(p.params == r.points[0].params);
  CHECK(SameFigures(p, r.points[0]));
  CHECK_FALSE(back->points[1].swept.has_value());
  CHECK(back->sequences[0].frames == std::make_pair(0, 100));
  CHECK(back->sequences[0].facts.bbox_frame0.max.z() == 3.5);
  const FiguresJson j = FiguresJson::parse(ToJson(r).dump());  // as in the file: NaN -> null
  CHECK(j["schema"]["name"] == "famcbench-results");
  CHECK(j["schema"]["version"] == 1);
  CHECK(j["points"][0]["distortion"]["da_surface"].is_null());
  CHECK(j["points"][1]["swept"].is_null());
}

TEST_CASE("results: reading names the file and the JSON path", "[runner]") {
  FiguresJson j = ToJson(MakeResults());
  SECTION("missing figure") {
    j["points"][1]["rate"].erase("kbps");
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(), Catch::StartsWith("r.json: points[1].rate.kbps: missing"));
  }
  SECTION("wrong type") {
    j["provenance"]["threads"] = "2";
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(), Catch::Contains("r.json: provenance.threads: must be an integer"));
  }
  SECTION("integer out of range, reported as written") {
    j["sequences"][0]["num_vertices"] = uint64_t{1} << 40;
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(),
               Catch::Contains("r.json: sequences[0].num_vertices: value 1099511627776 is outside the range"));
    j["sequences"][0]["num_vertices"] = 1;
    j["sequences"][0]["frames"] = FiguresJson::array({0, uint64_t{9223372036854775808ull}});
    r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(),
               Catch::Contains("r.json: sequences[0].frames[1]: value 9223372036854775808 is outside the range"));
  }
  SECTION("other schema version") {
    j["schema"]["version"] = 2;
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK(r.status().code() == StatusCode::kUnsupportedVersion);
  }
  SECTION("not a results file") {
    j["schema"]["name"] = "other";
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(), Catch::Contains("schema.name"));
  }
}

TEST_CASE("results: other figures make another point but timings do not count", "[runner]") {
  const PointResult a = MakePoint("s", "lift", 6);
  PointResult b = a;
  b.timings.encode_seconds.median = 99;
  b.peak_rss_bytes = 1;
  CHECK(SameFigures(a, b));
  b.rate.bytes += 1;
  CHECK_FALSE(SameFigures(a, b));
}

TEST_CASE("results: Pool gives median and min and max", "[runner]") {
  const PooledSeconds odd = Pool({3, 1, 2});
  CHECK(odd.median == 2);
  CHECK(odd.min == 1);
  CHECK(odd.max == 3);
  CHECK(Pool({4, 1, 2, 3}).median == 2.5);
  CHECK(Pool({7}).median == 7);
}

TEST_CASE("results: SortPoints follows the config order of sequences then coders then ladders", "[runner]") {
  auto config = ParseConfig(FiguresJson::parse(R"({"name": "t",
      "sequences": [{"name": "z", "path": "z.md2"}, {"name": "a", "path": "a.md2"}],
      "coders": [{"coder": "lift", "ladder": {"qCoord": [7, 5]}}, {"coder": "none"}]})"),
                            "cfg.json");
  REQUIRE(config.ok());
  std::vector<PointResult> points = {MakePoint("a", "lift", 5), MakePoint("z", "none", 0), MakePoint("z", "lift", 5),
                                     MakePoint("z", "lift", 7)};
  points[1].swept.reset();
  SortPoints(*config, &points);
  CHECK(points[0].sequence == "z");
  CHECK(points[0].swept->second == 7);
  CHECK(points[1].swept->second == 5);
  CHECK(points[2].label == "none");
  CHECK(points[3].sequence == "a");
}

TEST_CASE("sha256: FIPS 180-4 test vectors", "[runner]") {
  auto hex = [](const std::string& s) {
    Sha256 h;
    h.Update(s);
    return h.HexDigest();
  };
  CHECK(hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // Incremental updates across block boundaries give the one-shot digest.
  const std::string million(1000000, 'a');
  Sha256 h;
  for (size_t i = 0; i < million.size(); i += 777) h.Update(std::string_view(million).substr(i, 777));
  CHECK(h.HexDigest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}
