// The results schema (bench/runner/results.h): write -> read -> equal,
// typed parameters, units, machine and versions, the per-frame section,
// version 1 files, and reading errors that name the file and the key.
#include "bench/runner/results.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <zstd.h>

#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/stream_ids.h"
#include "famc_test_paths.h"
#include "tests/bench/runner/results_test_util.h"

using namespace famc;
using famc::testing::MakePoint;
namespace fs = std::filesystem;

namespace {

std::string ScratchText(const std::string& path) {
  auto bytes = ReadFileBytes(path);
  REQUIRE(bytes.ok());
  return std::string(bytes->begin(), bytes->end());
}

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("famc_results_" + std::to_string(::getpid()) + "_" + name)).string();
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
  r.provenance.merged_from = {{"a.json", std::string(40, 'a'), true, std::string(64, 'b'), "1/2", Machine{}}};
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
  // Typed as written: integers stay integers, 2.0 stays a real.
  REQUIRE(p.params.size() == 5);
  CHECK(p.params[0].type == PointParam::Type::kInteger);
  CHECK(p.params[0].integer == 6);
  CHECK(p.params[2].type == PointParam::Type::kReal);
  CHECK(p.params[3].type == PointParam::Type::kReal);
  CHECK(p.params[4].type == PointParam::Type::kString);
  CHECK(p.params[4].text == "a b");
  CHECK(p.swept->type == PointParam::Type::kInteger);
  CHECK(SameFigures(p, r.points[0]));
  CHECK_FALSE(back->points[1].swept.has_value());
  CHECK(back->sequences[0].frames == std::make_pair(0, 100));
  CHECK(back->sequences[0].facts.bbox_frame0.max.z() == 3.5);
  const FiguresJson j = FiguresJson::parse(ToJson(r).dump());  // as in the file: NaN -> null
  CHECK(j["schema"]["name"] == "famcbench-results");
  CHECK(j["schema"]["version"] == 2);
  CHECK(j["points"][0]["distortion"]["da_surface"].is_null());
  CHECK(j["points"][1]["swept"].is_null());
  // Integers are JSON integers in the text, reals JSON reals.
  const std::string text = ToJson(r).dump(1);
  CHECK_THAT(text, Catch::Contains("\"qCoord\": 6,"));
  CHECK_THAT(text, Catch::Contains("\"value\": 6\n"));
  CHECK_THAT(text, Catch::Contains("\"scale\": 2.0,"));
  CHECK_THAT(text, Catch::Contains("\"tag\": \"a b\""));
  CHECK_FALSE(Catch::Contains("\"qCoord\": 6.0").match(text));
  CHECK(j["points"][0]["params"]["qAT"].is_number_integer());
  CHECK(j["points"][0]["params"]["globalRMSE"].is_number_float());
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
    for (int v : {0, 3}) {
      j["schema"]["version"] = v;
      auto r = ResultsFileFromJson(j, "r.json");
      REQUIRE_FALSE(r.ok());
      CHECK(r.status().code() == StatusCode::kUnsupportedVersion);
      CHECK_THAT(r.status().message(), Catch::Contains("this build reads 1 to 2"));
    }
  }
  SECTION("a parameter that is neither a number nor a string") {
    j["points"][0]["params"]["qAT"] = FiguresJson::array({1});
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(), Catch::StartsWith("r.json: points[0].params.qAT: must be a number or a string"));
  }
  SECTION("machine fields: an integer or \"unknown\"") {
    j["provenance"]["machine"]["logical_cores"] = "two";
    auto r = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.status().message(),
               Catch::StartsWith("r.json: provenance.machine.logical_cores: must be an integer or \"unknown\""));
  }
  SECTION("version 2 needs units, machine and versions") {
    for (const char* missing : {"units", "provenance.machine", "provenance.versions", "per_frame"}) {
      FiguresJson k = j;
      const std::string m = missing;
      if (m.rfind("provenance.", 0) == 0)
        k["provenance"].erase(m.substr(11));
      else
        k.erase(m);
      auto r = ResultsFileFromJson(k, "r.json");
      REQUIRE_FALSE(r.ok());
      CHECK_THAT(r.status().message(), Catch::StartsWith("r.json: " + m + ": missing"));
    }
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

TEST_CASE("results: a parameter's integer and real of one value are one setting", "[runner]") {
  CHECK(PointParam::Integer("q", 5) == PointParam::Real("q", 5.0));
  CHECK_FALSE(PointParam::Integer("q", 5) == PointParam::Real("q", 5.5));
  CHECK_FALSE(PointParam::Integer("q", 5) == PointParam::Integer("r", 5));
  CHECK_FALSE(PointParam::String("q", "5") == PointParam::Integer("q", 5));
  CHECK(PointParam::String("q", "a") == PointParam::String("q", "a"));
  CHECK(std::isnan(PointParam::String("q", "a").number()));
  // A version 1 point (5.0) and a version 2 point (5) have the same figures.
  const PointResult a = MakePoint("s", "lift", 5);
  PointResult b = a;
  b.params[0] = PointParam::Real("qCoord", 5.0);
  b.swept = b.params[0];
  CHECK(SameFigures(a, b));
  b.params[0] = PointParam::Real("qCoord", 5.25);
  CHECK_FALSE(SameFigures(a, b));
  b = a;
  b.params[4].text = "other";
  CHECK_FALSE(SameFigures(a, b));
  b = a;
  b.distortion.per_frame_rmse[1] *= 2;  // per-frame series are figures too
  CHECK_FALSE(SameFigures(a, b));
}

TEST_CASE("results: TypedParam types a value as the coder's table does", "[runner]") {
  auto coder = CoderRegistry::Builtin().Create("ld");
  REQUIRE(coder.ok());
  size_t integers = 0, reals = 0;
  for (const ParamInfo& info : (*coder)->Params()) {
    for (const CoderParamValue& v : (*coder)->Values()) {
      if (v.key != info.key) continue;
      auto q = TypedParam("ld", info, v.value);
      INFO(info.key << " = " << v.value);
      REQUIRE(q.ok());
      CHECK(q->key == info.key);
      CHECK(q->type == (info.integer() ? PointParam::Type::kInteger : PointParam::Type::kReal));
      integers += info.integer();
      reals += !info.integer();
    }
  }
  CHECK(integers > 0);  // ld has integers, booleans (skinning) and enumerations (ldPred)
  ParamInfo text;
  text.key = "tag";
  text.kind = ParamKind::kString;
  auto s = TypedParam("t", text, "hello");
  REQUIRE(s.ok());
  CHECK(s->type == PointParam::Type::kString);
  CHECK(s->text == "hello");
  ParamInfo integer;
  integer.key = "n";
  integer.min_value = 0;
  integer.max_value = 9;
  CHECK_FALSE(TypedParam("t", integer, "x").ok());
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
  CHECK(points[0].swept->integer == 7);
  CHECK(points[1].swept->integer == 5);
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

TEST_CASE("results: units, machine and versions are in the file, typed", "[runner]") {
  ResultsFile r = MakeResults();
  r.provenance.machine = CurrentMachine();
  r.provenance.versions = CurrentVersions();
  r.points[0].rate.fps = 30;
  r.points[1].rate.fps = 30;
  const FiguresJson j = FiguresJson::parse(ToJson(r).dump());

  // Every figure of a point, of its per-frame series and of a sequence has a unit.
  const FiguresJson& units = j["units"];
  for (const auto& [group, figures] :
       {std::pair{"rate", ToJson(RateFigures{})}, std::pair{"distortion", DistortionScalarsJson(Distortion{})},
        std::pair{"per_frame", DistortionPerFrameJson(Distortion{})}, std::pair{"timings", ToJson(PointTimings{})}}) {
    for (auto it = figures.begin(); it != figures.end(); ++it) {
      INFO(group << "." << it.key());
      REQUIRE(units[group].contains(it.key()));
      CHECK(units[group][it.key()]["unit"].is_string());
    }
    CHECK(units[group].size() == figures.size());
  }
  const FiguresJson facts = ToJson(AnimationFacts{});
  for (auto it = facts.begin(); it != facts.end(); ++it)
    if (!it->is_string()) CHECK(units["sequences"].contains(it.key()));
  CHECK(units["peak_rss_bytes"]["unit"] == "byte");
  CHECK(units["rate"]["kbps"]["bits_per_kilobit"] == 1024);
  CHECK(units["rate"]["kbps_1000"]["bits_per_kilobit"] == 1000);
  CHECK(units["rate"]["kbps"]["fps"] == 30.0);  // the points' rate.fps
  CHECK(units["rate"]["kbps"]["includes_frame0"] == false);
  CHECK(units["rate"]["kbps_with_frame0"]["includes_frame0"] == true);
  CHECK(units["distortion"]["kg"]["unit"] == "percent");
  CHECK(units["distortion"]["da_vertex"]["unit"] == "fraction of diag0");
  CHECK(units["timings"]["encode_seconds"]["unit"] == "second");
  // Points of different frame rates (a forced merge): no one fps to state.
  r.points[1].rate.fps = 25;
  CHECK(UnitsJson(r)["rate"]["kbps"]["fps"].is_null());

  // This machine: every field known here (Linux with /proc), integers typed.
  const FiguresJson& m = j["provenance"]["machine"];
  CHECK(m["cpu_model"].is_string());
  CHECK(m["logical_cores"].is_number_integer());
  CHECK(m["logical_cores"].get<int>() >= 1);
  CHECK(m["memory_total_bytes"].is_number_integer());
  CHECK(m["memory_total_bytes"].get<uint64_t>() > (uint64_t{1} << 20));
  CHECK(m["os"] == "Linux");
  CHECK_FALSE(m["kernel"].get<std::string>().empty());
  const FiguresJson& v = j["provenance"]["versions"];
  CHECK(v["stream_format"].is_number_integer());
  CHECK(v["stream_format"] == static_cast<int>(kFormatVersion));
  for (const char* lib : {"famcbench", "zstd", "draco", "eigen", "nlohmann_json", "openmp", "cli11"}) {
    INFO(lib);
    REQUIRE(v[lib].is_string());
    CHECK(v[lib] != "unknown");
    CHECK_THAT(v[lib].get<std::string>(), Catch::Matches("[0-9]+\\.[0-9]+.*"));
  }
  CHECK(v["zstd"] == ZSTD_versionString());
  // Read back as written.
  auto back = ResultsFileFromJson(j, "r.json");
  REQUIRE(back.ok());
  CHECK(back->provenance == r.provenance);
}

TEST_CASE("results: unknown machine fields are written as unknown and read back", "[runner]") {
  ResultsFile r = MakeResults();
  r.provenance.machine = Machine{};
  r.provenance.machine.logical_cores = 4;
  r.provenance.merged_from[0].machine.cpu_model = "Other CPU";
  const FiguresJson j = ToJson(r);
  CHECK(j["provenance"]["machine"]["physical_cores"] == "unknown");
  CHECK(j["provenance"]["machine"]["memory_total_bytes"] == "unknown");
  CHECK(j["provenance"]["machine"]["cpu_model"] == "unknown");
  CHECK(j["provenance"]["machine"]["logical_cores"] == 4);
  CHECK(j["provenance"]["merged_from"][0]["machine"]["cpu_model"] == "Other CPU");
  CHECK(j["provenance"]["versions"]["stream_format"] == "unknown");
  auto back = ResultsFileFromJson(j, "r.json");
  REQUIRE(back.ok());
  CHECK(back->provenance == r.provenance);
  CHECK_FALSE(back->provenance.machine.physical_cores.has_value());
}

TEST_CASE("results: the machine parsers take what the text gives and leave the rest unknown", "[runner]") {
  Machine m;
  ParseCpuInfo("", &m);
  ParseMemInfo("", &m);
  CHECK(m == Machine{});
  // Two sockets x 2 cores x 2 threads: 8 logical, 4 physical.
  std::string x86;
  for (int socket = 0; socket < 2; ++socket)
    for (int core = 0; core < 2; ++core)
      for (int thread = 0; thread < 2; ++thread)
        x86 += "processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Gold 6230 CPU @ 2.10GHz\nphysical id\t: " +
               std::to_string(socket) + "\ncore id\t\t: " + std::to_string(core) + "\n\n";
  ParseCpuInfo(x86, &m);
  CHECK(m.cpu_model == "Intel(R) Xeon(R) Gold 6230 CPU @ 2.10GHz");
  CHECK(m.physical_cores == 4);
  // ARM: a model line but no core ids: the physical count stays unknown.
  Machine arm;
  ParseCpuInfo(
      "processor\t: 0\nBogoMIPS\t: 48.00\n\nprocessor\t: 1\nBogoMIPS\t: 48.00\n\nHardware\t: BCM2835\n"
      "Processor\t: ARMv7 Processor rev 4 (v7l)\n",
      &arm);
  CHECK(arm.cpu_model == "ARMv7 Processor rev 4 (v7l)");
  CHECK_FALSE(arm.physical_cores.has_value());
  ParseMemInfo("MemFree:  100 kB\nMemTotal:       24683672 kB\n", &m);
  CHECK(m.memory_total_bytes == uint64_t{24683672} * 1024);
  Machine bad;
  ParseMemInfo("MemTotal: lots\n", &bad);
  ParseMemInfo("MemTotal: 12 MB\n", &bad);
  CHECK_FALSE(bad.memory_total_bytes.has_value());
}

TEST_CASE("results: the per-frame series are a section of their own, keyed by point", "[runner]") {
  ResultsFile r = MakeResults();
  r.points[1].distortion.per_frame_surface_rms = {0.5, 0.25};
  FiguresJson j = FiguresJson::parse(ToJson(r).dump());
  for (const auto& p : j["points"]) {
    CHECK_FALSE(p["distortion"].contains("per_frame_rmse"));
    CHECK_FALSE(p["distortion"].contains("per_frame_surface_rms"));
  }
  REQUIRE(j["per_frame"].size() == 2);
  CHECK(j["per_frame"][0]["sequence"] == "cow100");
  CHECK(j["per_frame"][0]["descriptor"] == r.points[0].descriptor);
  CHECK(j["per_frame"][0]["per_frame_rmse"] == FiguresJson::array({0, 1e-3, 2e-3}));
  CHECK(j["per_frame"][1]["per_frame_surface_rms"] == FiguresJson::array({0.5, 0.25}));

  // Matched by identity, not position: a reordered section reads the same.
  std::swap(j["per_frame"][0], j["per_frame"][1]);
  auto back = ResultsFileFromJson(j, "r.json");
  INFO(back.status().ToString());
  REQUIRE(back.ok());
  CHECK(back->points[0].distortion.per_frame_rmse == r.points[0].distortion.per_frame_rmse);
  CHECK(back->points[1].distortion.per_frame_surface_rms == r.points[1].distortion.per_frame_surface_rms);
  CHECK(SameFigures(back->points[0], r.points[0]));
  CHECK(SameFigures(back->points[1], r.points[1]));

  SECTION("an entry of no point") {
    j["per_frame"][0]["descriptor"] = "nosuch";
    auto bad = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.status().message(), Catch::StartsWith("r.json: per_frame[0]: (cow100, nosuch) is not a point"));
  }
  SECTION("a point without an entry") {
    j["per_frame"].erase(0);
    auto bad = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.status().message(), Catch::StartsWith("r.json: per_frame: no entry for points[1] (cow100, none)"));
  }
  SECTION("two entries of one point") {
    j["per_frame"][1] = j["per_frame"][0];
    auto bad = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.status().message(), Catch::StartsWith("r.json: per_frame[1]: a second entry for points[1]"));
  }
  SECTION("a series that is not numbers") {
    j["per_frame"][0]["per_frame_rmse"][1] = "x";
    auto bad = ResultsFileFromJson(j, "r.json");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.status().message(), Catch::StartsWith("r.json: per_frame[0].per_frame_rmse[1]: must be a number"));
  }
}

// Committed version 1 files (the RD gate's reference, a real sweep, and the
// analysis tests' fixture): they read, their integers become integers
// through the coder tables, and written as version 2 and read again they
// have the same figures, per-frame series included.
TEST_CASE("results: version 1 files still load, with the same figures in version 2", "[runner]") {
  for (const char* file : {"results/reference/ci.json", "tests/bench/runner/testdata/results_small.json"}) {
    const std::string path = std::string(FAMC_SOURCE_DIR) + "/" + file;
    INFO(path);
    const FiguresJson v1 = FiguresJson::parse(ScratchText(path));
    REQUIRE(v1["schema"]["version"] == 1);
    auto old = ReadResultsFile(path);
    INFO(old.status().ToString());
    REQUIRE(old.ok());
    REQUIRE(old->points.size() == v1["points"].size());
    CHECK(old->provenance.machine == Machine{});  // not recorded then
    CHECK(old->provenance.versions == Versions{});

    const std::string out = TempPath("v2.json");
    REQUIRE(WriteResultsFile(out, *old).ok());
    const std::string text = ScratchText(out);
    auto again = ReadResultsFile(out);
    fs::remove(out);
    REQUIRE(again.ok());
    REQUIRE(again->points.size() == old->points.size());
    size_t integers = 0;
    for (size_t i = 0; i < old->points.size(); ++i) {
      const PointResult& a = old->points[i];
      const PointResult& b = again->points[i];
      INFO(a.sequence << " " << a.descriptor);
      CHECK(SameFigures(a, b));
      CHECK_FALSE(b.distortion.per_frame_rmse.empty());
      CHECK(b.distortion.per_frame_rmse.size() == v1["points"][i]["distortion"]["per_frame_rmse"].size());
      CHECK(b.distortion.per_frame_rmse.back() == v1["points"][i]["distortion"]["per_frame_rmse"].back().get<double>());
      CHECK(b.rate.bytes == v1["points"][i]["rate"]["bytes"].get<uint64_t>());
      CHECK(b.distortion.kg == v1["points"][i]["distortion"]["kg"].get<double>());
      // The v1 reals of integer parameters are integers again.
      for (const PointParam& q : b.params) {
        CHECK(q.number() == v1["points"][i]["params"][q.key].get<double>());
        integers += q.type == PointParam::Type::kInteger;
      }
      // The swept value is typed like its parameter (target_kbps is a real).
      if (b.swept)
        for (const PointParam& q : b.params)
          if (q.key == b.swept->key) CHECK(b.swept->type == q.type);
    }
    CHECK(integers > old->points.size());
    CHECK(ToJson(again->sequences[0]).dump() == ToJson(old->sequences[0]).dump());
    CHECK(FiguresJson::parse(text)["schema"]["version"] == 2);
  }
}

TEST_CASE("results: a version 1 point of a coder the registry does not know keeps its reals", "[runner]") {
  FiguresJson j = ToJson(MakeResults());
  j["schema"]["version"] = 1;
  j.erase("units");
  j.erase("per_frame");
  j["provenance"].erase("machine");
  j["provenance"].erase("versions");
  j["provenance"]["merged_from"][0].erase("machine");
  j["points"][0]["params"]["qCoord"] = 6.0;  // as version 1 wrote it
  j["points"][0]["distortion"]["per_frame_rmse"] = {1, 2};
  j["points"][0]["distortion"]["per_frame_surface_rms"] = FiguresJson::array();
  j["points"][1]["distortion"]["per_frame_rmse"] = FiguresJson::array();
  j["points"][1]["distortion"]["per_frame_surface_rms"] = FiguresJson::array();
  CoderRegistry empty;
  auto r = ResultsFileFromJson(j, "v1.json", empty);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  CHECK(r->points[0].params[0].type == PointParam::Type::kReal);
  CHECK(r->points[0].params[0] == PointParam::Integer("qCoord", 6));
  CHECK(r->points[0].distortion.per_frame_rmse == std::vector<double>{1, 2});
  // The built-in "lift" types qCoord as an integer.
  j["points"][0]["coder"] = "lift";
  r = ResultsFileFromJson(j, "v1.json");
  REQUIRE(r.ok());
  CHECK(r->points[0].params[0].type == PointParam::Type::kInteger);
  CHECK(r->points[0].params[2].type == PointParam::Type::kReal);  // globalRMSE is a real
}
