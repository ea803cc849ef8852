// The runner (bench/runner/sweep.h) on two short slices of the Faerie MD2
// model with the none and lift coders: interrupted + resumed, --jobs 2,
// shards + merge, each equal to one uninterrupted run (figures compared,
// timings and memory not); existing outputs are never overwritten.
#include "bench/runner/sweep.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "bench/runner/merge.h"
#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/sweep_test_util.h"
#include "tests/codec/pipeline/fake_coder.h"

using namespace famc;
namespace fs = std::filesystem;

namespace {

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";

using famc::test::ScratchDir;
using famc::testing::MustReadResults;
using famc::testing::MustRunSweep;
using famc::testing::SweepOptionsFor;

std::string Slurp(const std::string& path) { return ScratchDir::Slurp(path); }

// 2 sequences x (none + lift at 2 ladder values) = 6 points.
std::string WriteConfig(const ScratchDir& dir, const std::string& name = "cfg.json", const std::string& extra = "") {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  const std::string path = dir.Path(name);
  std::ofstream(path) << R"({"name": "t", "threads": 1)" << extra << R"(,
    "sequences": [{"name": "f0", "path": ")"
                      << kFaerie << R"(", "frames": [0, 16]},
                  {"name": "f1", "path": ")"
                      << kFaerie << R"(", "frames": [16, 32]}],
    "coders": [{"coder": "none"}, {"coder": "lift", "params": {"clusters": 4}, "ladder": {"qCoord": [4, 6]}}]})";
  return path;
}

// Merges `inputs` into `output` (which must succeed) and reads it back.
ResultsFile MustMerge(const std::vector<std::string>& inputs, const std::string& output,
                      const CoderRegistry& registry = CoderRegistry::Builtin()) {
  MergeOptions m;
  m.inputs = inputs;
  m.output_path = output;
  auto merged = MergeResultsFiles(m, registry);
  INFO(merged.status().ToString());
  REQUIRE(merged.ok());
  return MustReadResults(output);
}

// Same points (identity, order, figures) and sequences; timings may differ.
void RequireSameFigures(const ResultsFile& a, const ResultsFile& b) {
  REQUIRE(a.points.size() == b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    INFO("point " << i << ": " << a.points[i].sequence << " " << a.points[i].descriptor);
    CHECK(SameFigures(a.points[i], b.points[i]));
  }
  REQUIRE(a.sequences.size() == b.sequences.size());
  for (size_t i = 0; i < a.sequences.size(); ++i) CHECK(ToJson(a.sequences[i]).dump() == ToJson(b.sequences[i]).dump());
  CHECK(a.config == b.config);
  CHECK(a.provenance.config_sha256 == b.provenance.config_sha256);
}

// The built-in "none" coder, renamed "throws", whose Encode throws: what a
// coder that breaks the no-exception rule (or runs out of memory) does.
class ThrowingCoder final : public Coder {
 public:
  ThrowingCoder() : inner_(CoderRegistry::Builtin().Create("none").value()) {}
  const std::string& name() const override { return name_; }
  CoderId id() const override { return CoderId::kUnregistered; }
  const std::string& summary() const override { return name_; }
  std::vector<ParamInfo> Params() const override { return inner_->Params(); }
  Status Set(std::string_view key, std::string_view value) override { return inner_->Set(key, value); }
  std::vector<CoderParamValue> Values() const override { return inner_->Values(); }
  Status Validate() const override { return inner_->Validate(); }
  StatusOr<EncoderOutput> Encode(const Animation&, const EncodeInputs&) const override {
    throw std::runtime_error("boom in Encode");
  }
  StatusOr<Animation> Decode(const ParsedStream& stream, const PartialDecode& partial) const override {
    return inner_->Decode(stream, partial);
  }
  std::unique_ptr<Coder> Clone() const override { return std::make_unique<ThrowingCoder>(); }
  bool UsesPartition() const override { return false; }
  std::vector<CoderParamValue> TestSettings() const override { return {}; }

 private:
  std::string name_ = "throws";
  std::unique_ptr<Coder> inner_;
};

// `v2` as version 1 wrote it: every parameter a real, the per-frame series in
// the points, no units, machine or versions.
FiguresJson AsVersion1(FiguresJson v2) {
  v2["schema"]["version"] = 1;
  for (size_t i = 0; i < v2["points"].size(); ++i) {
    FiguresJson& p = v2["points"][i];
    for (auto& [key, value] : p["params"].items())
      if (value.is_number()) value = value.get<double>();
    if (!p["swept"].is_null()) p["swept"]["value"] = p["swept"]["value"].get<double>();
    for (const char* series : {"per_frame_rmse", "per_frame_surface_rms"})
      p["distortion"][series] = v2["per_frame"][i][series];
  }
  v2.erase("units");
  v2.erase("per_frame");
  v2["provenance"].erase("machine");
  v2["provenance"].erase("versions");
  return v2;
}

}  // namespace

TEST_CASE("sweep: a coder with a string parameter runs, every parameter typed in the file", "[runner]") {
  CoderRegistry registry;
  REQUIRE(registry.Register(&testing::MakeFakeCoder).ok());
  ScratchDir dir("famc_sweep");
  REQUIRE(fs::exists(kFaerie));
  const std::string config = dir.Write("cfg.json", R"({"name": "t", "threads": 1,
    "sequences": [{"name": "f0", "path": ")" + kFaerie +
                                                       R"(", "frames": [0, 8]}],
    "coders": [{"coder": "fake", "params": {"label": "abc", "scale": 1.5, "mode": "fancy"},
                "ladder": {"bits": [3, 5]}}]})");
  SweepOptions o = SweepOptionsFor(config, dir.Path("out.json"));
  auto s = RunSweep(o, registry);
  INFO(s.status().ToString());
  REQUIRE(s.ok());
  const std::string text = Slurp(dir.Path("out.json"));
  CHECK_THAT(text, Catch::Contains("\"bits\": 3,"));
  CHECK_THAT(text, Catch::Contains("\"scale\": 1.5,"));
  CHECK_THAT(text, Catch::Contains("\"flag\": 1,"));
  CHECK_THAT(text, Catch::Contains("\"mode\": 3,"));
  CHECK_THAT(text, Catch::Contains("\"label\": \"abc\""));
  CHECK_THAT(text, Catch::Contains("\"value\": 5\n"));
  auto r = ReadResultsFile(dir.Path("out.json"), registry);
  REQUIRE(r.ok());
  REQUIRE(r->points.size() == 2);
  const std::vector<PointParam>& params = r->points[1].params;
  REQUIRE(params.size() == 5);
  CHECK(params[0] == PointParam::Integer("bits", 5));
  CHECK(params[0].type == PointParam::Type::kInteger);
  CHECK(params[1].type == PointParam::Type::kReal);
  CHECK(params[2].type == PointParam::Type::kInteger);  // a boolean: its code
  CHECK(params[3].type == PointParam::Type::kInteger);  // an enumeration: its code
  CHECK(params[4] == PointParam::String("label", "abc"));
  CHECK(r->points[1].swept == PointParam::Integer("bits", 5));

  // Resumed, the points are there already; merged with itself, the figures agree.
  o.resume = true;
  auto again = RunSweep(o, registry);
  REQUIRE(again.ok());
  CHECK(again->already_present == 2);
  CHECK(MustMerge({dir.Path("out.json"), dir.Path("out.json")}, dir.Path("merged.json"), registry).points.size() == 2);
}

TEST_CASE("sweep: a version 1 output resumes, merges and is rewritten as version 2", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  SweepOptions o = SweepOptionsFor(config, dir.Path("full.json"));
  MustRunSweep(o);
  const ResultsFile full = MustReadResults(dir.Path("full.json"));
  // Its first 3 points as version 1 wrote them (same commit and config).
  FiguresJson part = ToJson(full);
  part["points"].erase(part["points"].begin() + 3, part["points"].end());
  part["per_frame"].erase(part["per_frame"].begin() + 3, part["per_frame"].end());
  const FiguresJson v1 = AsVersion1(part);
  CHECK(v1["points"][1]["params"]["qCoord"].is_number_float());
  REQUIRE(WriteFileAtomic(dir.Path("v1.json"), v1.dump(1)).ok());
  CHECK_THAT(Slurp(dir.Path("v1.json")), Catch::Contains("\"qCoord\": 4.0"));

  // merge: a v1 copy and the v2 file agree point by point (5.0 == 5).
  RequireSameFigures(full, MustMerge({dir.Path("v1.json"), dir.Path("full.json")}, dir.Path("merged.json")));

  // resume: the v1 points are kept, the others run, the file is version 2.
  SweepOptions resume = SweepOptionsFor(config, dir.Path("v1.json"));
  resume.resume = true;
  const SweepSummary s = MustRunSweep(resume);
  CHECK(s.already_present == 3);
  CHECK(s.finished == 3);
  const std::string text = Slurp(dir.Path("v1.json"));
  CHECK_THAT(text, Catch::Contains("\"version\": 2"));
  CHECK_THAT(text, Catch::Contains("\"qCoord\": 4,"));
  CHECK_FALSE(Catch::Contains("\"qCoord\": 4.0").match(text));
  RequireSameFigures(full, MustReadResults(dir.Path("v1.json")));
}

TEST_CASE("sweep: a coder that throws in a worker thread fails its point, the others are kept", "[runner]") {
  CoderRegistry registry;
  REQUIRE(registry.Register([] { return CoderRegistry::Builtin().Create("none").value(); }).ok());
  REQUIRE(registry.Register([] { return std::make_unique<ThrowingCoder>(); }).ok());
  ScratchDir dir("famc_sweep");
  REQUIRE(fs::exists(kFaerie));
  const std::string config = dir.Write("cfg.json", R"({"name": "t", "threads": 1,
    "sequences": [{"name": "f0", "path": ")" + kFaerie +
                                                       R"(", "frames": [0, 8]}],
    "coders": [{"coder": "none"}, {"coder": "throws"}]})");
  for (int jobs : {1, 2}) {
    INFO("jobs " << jobs);
    SweepOptions o = SweepOptionsFor(config, dir.Path("out" + std::to_string(jobs) + ".json"));
    o.jobs = jobs;
    // A failed point does not end the sweep: the none point is measured,
    // the throwing one is recorded as failed with its message.
    auto s = RunSweep(o, registry);
    REQUIRE(s.ok());
    CHECK(s->finished == 1);
    REQUIRE(s->failed.size() == 1);
    CHECK_THAT(s->failed[0], Catch::StartsWith("f0/throws: internal error: unexpected exception: boom in Encode"));
    auto r = ReadResultsFile(o.output_path, registry);
    REQUIRE(r.ok());
    REQUIRE(r->points.size() == 1);
    CHECK(r->points[0].coder == "none");
    REQUIRE(r->failed.size() == 1);
    CHECK(r->failed[0].label == "throws");
    CHECK_THAT(r->failed[0].message, Catch::Contains("boom in Encode"));
  }
}

TEST_CASE("sweep: a config path that is not UTF-8 is written as U+FFFD in the results", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir, "cfg\xff.json");
  SweepOptions o = SweepOptionsFor(config, dir.Path("out.json"));
  o.filter = "f0/none";
  MustRunSweep(o);
  const ResultsFile r = MustReadResults(o.output_path);
  CHECK(r.provenance.config_path == dir.Path("cfg\xEF\xBF\xBD.json"));
  REQUIRE(r.points.size() == 1);
}

TEST_CASE("sweep: a run measures every point against the input in config order", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  const SweepSummary s = MustRunSweep(SweepOptionsFor(config, dir.Path("out.json")));
  CHECK(s.planned == 6);
  CHECK(s.finished == 6);
  CHECK_FALSE(s.interrupted);
  const ResultsFile r = MustReadResults(dir.Path("out.json"));
  REQUIRE(r.points.size() == 6);
  CHECK(r.points[0].descriptor == "none");
  CHECK(r.points[0].sequence == "f0");
  CHECK(r.points[1].swept->integer == 4);
  CHECK(r.points[2].swept->integer == 6);
  CHECK(r.points[2].swept->type == PointParam::Type::kInteger);
  CHECK(r.points[3].sequence == "f1");
  // lift at 6 bits is closer to the input than at 4 bits, and costs more.
  CHECK(r.points[2].distortion.kg < r.points[1].distortion.kg);
  CHECK(r.points[2].rate.bytes > r.points[1].rate.bytes);
  CHECK(r.points[1].rate.bytes == r.points[1].rate.bytes_by_chunk[0] + r.points[1].rate.bytes_by_chunk[1] +
                                      r.points[1].rate.bytes_by_chunk[2] + r.points[1].rate.bytes_by_chunk[3] +
                                      r.points[1].rate.bytes_by_chunk[4] + r.points[1].rate.bytes_by_chunk[5] +
                                      r.points[1].rate.bytes_by_chunk[6]);
  CHECK_FALSE(r.points[1].timings.stages.empty());
  CHECK(r.points[1].peak_rss_bytes > 0);
  CHECK(r.points[1].distortion.per_frame_rmse.size() == 16);
  REQUIRE(r.sequences.size() == 2);
  CHECK(r.sequences[1].facts.num_frames == 16);
  CHECK(r.sequences[0].input_sha256 != r.sequences[1].input_sha256);
  CHECK(r.sequences[0].input_sha256.size() == 64);
  CHECK(r.provenance.shard == "1/1");
  CHECK(r.provenance.threads == 1);
  const std::string bytes = Slurp(config);
  CHECK(r.provenance.config_sha256 ==
        Sha256Hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())));
}

TEST_CASE("sweep: an interrupted sweep resumed equals an uninterrupted one", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  MustRunSweep(SweepOptionsFor(config, dir.Path("full.json")));

  std::atomic<bool> cancel{false};
  SweepOptions o = SweepOptionsFor(config, dir.Path("part.json"));
  o.cancel = &cancel;
  o.on_point_saved = [&](size_t done) {
    if (done == 2) cancel = true;
  };
  const SweepSummary first = MustRunSweep(o);
  CHECK(first.interrupted);
  CHECK(first.finished == 2);
  CHECK(MustReadResults(dir.Path("part.json")).points.size() == 2);  // finished points are on disk

  SweepOptions again = SweepOptionsFor(config, dir.Path("part.json"));
  again.resume = true;
  const SweepSummary second = MustRunSweep(again);
  CHECK(second.already_present == 2);
  CHECK(second.finished == 4);
  CHECK_FALSE(second.interrupted);
  RequireSameFigures(MustReadResults(dir.Path("full.json")), MustReadResults(dir.Path("part.json")));
}

TEST_CASE("sweep: --jobs 2 gives the same results as --jobs 1", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  MustRunSweep(SweepOptionsFor(config, dir.Path("one.json")));
  SweepOptions o = SweepOptionsFor(config, dir.Path("two.json"));
  o.jobs = 2;
  MustRunSweep(o);
  const ResultsFile one = MustReadResults(dir.Path("one.json")), two = MustReadResults(dir.Path("two.json"));
  RequireSameFigures(one, two);
  for (size_t i = 0; i < one.points.size(); ++i) CHECK(one.points[i].descriptor == two.points[i].descriptor);
}

TEST_CASE("sweep: two shards merged equal one run", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  MustRunSweep(SweepOptionsFor(config, dir.Path("all.json")));
  for (int i = 1; i <= 2; ++i) {
    SweepOptions o = SweepOptionsFor(config, dir.Path("s" + std::to_string(i) + ".json"));
    o.shard_index = i;
    o.shard_count = 2;
    CHECK(MustRunSweep(o).selected == 3);
  }
  CHECK(MustReadResults(dir.Path("s2.json")).provenance.shard == "2/2");
  const ResultsFile back = MustMerge({dir.Path("s2.json"), dir.Path("s1.json")}, dir.Path("merged.json"));
  RequireSameFigures(MustReadResults(dir.Path("all.json")), back);
  CHECK(back.provenance.shard == "merged");
  REQUIRE(back.provenance.merged_from.size() == 2);
  CHECK(back.provenance.merged_from[0].shard == "2/2");

  // A point present twice with identical figures merges; doctored figures do not.
  MergeOptions m;
  m.inputs = {dir.Path("all.json"), dir.Path("s1.json")};
  m.output_path = dir.Path("again.json");
  CHECK(MergeResultsFiles(m).ok());
  FiguresJson doctored = ToJson(MustReadResults(dir.Path("s1.json")));
  doctored["points"][0]["rate"]["bytes"] = 1;
  REQUIRE(WriteFileAtomic(dir.Path("bad.json"), doctored.dump()).ok());
  m.inputs = {dir.Path("all.json"), dir.Path("bad.json")};
  auto clash = MergeResultsFiles(m);
  REQUIRE_FALSE(clash.ok());
  CHECK_THAT(clash.status().message(), Catch::Contains("with different figures"));
}

TEST_CASE("sweep: an existing output is refused without resume and left unchanged", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string config = WriteConfig(dir);
  std::ofstream(dir.Path("out.json")) << "precious";
  auto s = RunSweep(SweepOptionsFor(config, dir.Path("out.json")));
  REQUIRE_FALSE(s.ok());
  CHECK(s.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(s.status().message(), Catch::Contains("use --resume"));
  CHECK(Slurp(dir.Path("out.json")) == "precious");
}

TEST_CASE("sweep: resume refuses an output made from another config", "[runner]") {
  ScratchDir dir("famc_sweep");
  const std::string a = WriteConfig(dir, "a.json");
  const std::string b = WriteConfig(dir, "b.json", R"(, "fps": 30)");
  SweepOptions o = SweepOptionsFor(a, dir.Path("out.json"));
  o.filter = "f0/none";
  MustRunSweep(o);
  const std::string before = Slurp(dir.Path("out.json"));
  SweepOptions other = SweepOptionsFor(b, dir.Path("out.json"));
  other.resume = true;
  auto s = RunSweep(other);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.status().message(), Catch::Contains("provenance.config_sha256"));
  CHECK(Slurp(dir.Path("out.json")) == before);
}

TEST_CASE("merge: results of different configs are refused unless forced", "[runner]") {
  ScratchDir dir("famc_sweep");
  SweepOptions a = SweepOptionsFor(WriteConfig(dir, "a.json"), dir.Path("a_out.json"));
  a.filter = "f0/none";
  MustRunSweep(a);
  SweepOptions b = SweepOptionsFor(WriteConfig(dir, "b.json", R"(, "repetitions": 2)"), dir.Path("b_out.json"));
  b.filter = "f1/none";
  MustRunSweep(b);
  MergeOptions m;
  m.inputs = {dir.Path("a_out.json"), dir.Path("b_out.json")};
  m.output_path = dir.Path("m.json");
  auto refused = MergeResultsFiles(m);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.status().message(), Catch::Contains("provenance.config_sha256"));
  CHECK_THAT(refused.status().message(), Catch::Contains("b_out.json"));
  CHECK_FALSE(fs::exists(dir.Path("m.json")));
  m.force = true;
  auto forced = MergeResultsFiles(m);
  INFO(forced.status().ToString());
  REQUIRE(forced.ok());
  CHECK(forced->points.size() == 2);
  CHECK(forced->provenance.merged_from.size() == 2);
  CHECK(forced->points[1].timings.repetitions == 2);
}

TEST_CASE("sweep: --filter and --shard select points and a filter matching nothing is an error", "[runner]") {
  CHECK(GlobMatch("*", ""));
  CHECK(GlobMatch("cow*", "cow100"));
  CHECK(GlobMatch("*w1*", "cow100"));
  CHECK_FALSE(GlobMatch("cow", "cow100"));
  CHECK(MatchFilter("*/lift", "cow100", "lift"));
  CHECK_FALSE(MatchFilter("faerie/*", "cow100", "lift"));
  int i = 0, n = 0;
  CHECK(ParseShard("2/3", &i, &n).ok());
  CHECK((i == 2 && n == 3));
  CHECK_FALSE(ParseShard("0/3", &i, &n).ok());
  CHECK_FALSE(ParseShard("4/3", &i, &n).ok());
  CHECK_FALSE(ParseShard("2/3x", &i, &n).ok());
  CHECK_FALSE(ParseShard("4294967297/2", &i, &n).ok());  // 2^32 + 1: wrapped to 1 by sscanf
  CHECK_FALSE(ParseShard("1/9223372036854775808", &i, &n).ok());

  ScratchDir dir("famc_sweep");
  SweepOptions o = SweepOptionsFor(WriteConfig(dir), dir.Path("out.json"));
  o.filter = "*/none";
  CHECK(MustRunSweep(o).finished == 2);
  o.output_path = dir.Path("none.json");
  o.filter = "nope/*";
  auto s = RunSweep(o);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.status().message(), Catch::Contains("no point of 6 matches"));
  CHECK_FALSE(fs::exists(dir.Path("none.json")));
}
