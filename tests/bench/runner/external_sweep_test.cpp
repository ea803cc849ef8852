// Sweeps with external coders (bench/runner/point_runner.cc RunExternalPoint,
// sweep.cc failed points) on a short slice of the Faerie MD2 model: a script
// codec beside the built-in coders with figures checked against what its
// quantization implies, every way an external codec can fail recorded as a
// failed point while the sweep goes on, and --resume running those again.
// The codecs are sh one-liners, small python3 scripts written here, and
// scripts/codecs/delta_zlib.py and draco_cli.py (the latter only where
// Debian's draco tools are installed); the committed configs must plan.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/config.h"
#include "bench/runner/sequence_input.h"
#include "bench/runner/sweep.h"
#include "codec/metrics/distortion.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/sweep_test_util.h"

using namespace famc;
using famc::test::ScratchDir;
using famc::testing::MustReadResults;
using famc::testing::MustRunSweep;
using famc::testing::SweepOptionsFor;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";
const std::string kDeltaZlib = FAMC_SOURCE_DIR "/scripts/codecs/delta_zlib.py";
constexpr int kFrames = 6;

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

// A config over Faerie frames [0, kFrames) with `coders`.
Json Config(const Json& coders, int repetitions = 1) {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  return {{"name", "ext"},
          {"threads", 1},
          {"repetitions", repetitions},
          {"metrics", {{"surface", false}}},
          {"sequences", Json::array({{{"name", "f"}, {"path", kFaerie}, {"frames", {0, kFrames}}}})},
          {"coders", coders}};
}

// An external coder named `name` (its label by default) with `extra` params.
Json External(const std::string& name, const std::string& encode, const std::string& decode,
              const Json& extra = Json::object()) {
  Json params = {{"name", name}, {"encode", encode}, {"decode", decode}};
  params.update(extra);
  return {{"coder", "external"}, {"params", params}};
}

// Copies the stream file to the decoded file: no loss but float32.
Json Identity(const std::string& name, const std::string& report = "") {
  const std::string encode =
      report.empty() ? "cp {input} {stream}"
                     : "sh -c 'cp \"$1\" \"$2\" && echo famcbench: frame0_bytes=" + report + "' sh {input} {stream}";
  return External(name, encode, "cp {stream} {output}");
}

std::string WriteConfig(const ScratchDir& dir, const Json& config, const std::string& name = "cfg.json") {
  return dir.Write(name, config.dump(2));
}

const PointResult& PointOf(const ResultsFile& r, const std::string& label, int swept = -1) {
  const auto it = std::find_if(r.points.begin(), r.points.end(), [&](const PointResult& p) {
    return p.label == label && (swept < 0 || (p.swept && p.swept->integer == swept));
  });
  INFO("no point " << label << " " << swept);
  REQUIRE(it != r.points.end());
  return *it;
}

const FailedPoint& FailedOf(const ResultsFile& r, const std::string& label) {
  const auto it =
      std::find_if(r.failed.begin(), r.failed.end(), [&](const FailedPoint& f) { return f.label == label; });
  INFO("no failed point " << label);
  REQUIRE(it != r.failed.end());
  return *it;
}

// The sequence as the sweep's points see it.
Animation LoadInput(const std::string& config_path) {
  auto config = ReadConfig(config_path, CoderRegistry::Builtin());
  REQUIRE(config.ok());
  auto loaded = LoadSequence(*config, 0, config_path, "");
  INFO(loaded.status().ToString());
  REQUIRE(loaded.ok());
  return loaded->animation;
}

// What scripts/codecs/delta_zlib.py decodes at `q` bits, computed here the
// same way: the input at float32, each axis on a (2^q - 1)-step grid over
// its range, rounded half to even (Python's round), the result at float32.
Animation DeltaZlibOracle(const Animation& input, int q) {
  PositionMatrix p = input.positions().cast<float>().cast<double>();
  const double levels = double((1 << q) - 1);
  for (int a = 0; a < 3; ++a) {
    double lo = INFINITY, hi = -INFINITY;
    for (Eigen::Index f = 0; f < p.rows(); ++f)
      for (Eigen::Index i = a; i < p.cols(); i += 3) lo = std::min(lo, p(f, i)), hi = std::max(hi, p(f, i));
    const double step = hi > lo ? (hi - lo) / levels : 1.0;
    for (Eigen::Index f = 0; f < p.rows(); ++f)
      for (Eigen::Index i = a; i < p.cols(); i += 3)
        p(f, i) = double(float(lo + std::nearbyint((p(f, i) - lo) / step) * step));
  }
  return Animation(std::move(p), input.triangles());
}

}  // namespace

TEST_CASE("external sweep: a script codec beside built-in coders, with real figures", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  // delta_zlib, with a copy of each stream kept to compare its size.
  const std::string encode = "sh -c 'python3 \"$0\" encode \"$1\" \"$2\" \"$3\" && cp \"$2\" \"$4\"' " +
                             Quoted(kDeltaZlib) + " {input} {stream} {q} " + Quoted(dir.Path("dz_")) + "{q}.bin";
  Json dz = External("delta-zlib", encode, "python3 " + Quoted(kDeltaZlib) + " decode {stream} {output}");
  dz["ladder"] = {{"q", {4, 8}}};
  const std::string cfg = WriteConfig(dir, Config(Json::array({{{"coder", "none"}},
                                                               {{"coder", "quant-zstd"}, {"params", {{"q", 10}}}},
                                                               dz,
                                                               Identity("copy-reported", "32")})));
  const std::string out = dir.Path("out.json");
  const SweepSummary s = MustRunSweep(SweepOptionsFor(cfg, out));
  INFO(s.failed.size() << (s.failed.empty() ? "" : ": " + s.failed[0]));
  CHECK(s.failed.empty());
  CHECK(s.finished == 5);
  const ResultsFile r = MustReadResults(out);
  REQUIRE(r.points.size() == 5);
  CHECK(r.failed.empty());

  const Animation input = LoadInput(cfg);
  const int64_t vf = int64_t{input.num_vertices()} * input.num_frames();
  DistortionOptions no_surface;
  no_surface.surface = false;
  double previous_kg = INFINITY;
  uint64_t previous_bytes = 0;
  for (const int q : {4, 8}) {
    INFO("q = " << q);
    const PointResult& p = PointOf(r, "delta-zlib", q);  // the label defaults to the external `name`
    CHECK(p.coder == "external");
    // The rate is the stream file's size, all of it in the external category.
    const uint64_t file_bytes = fs::file_size(dir.Path("dz_" + std::to_string(q) + ".bin"));
    CHECK(p.rate.bytes == file_bytes);
    CHECK(p.rate.bytes_by_chunk[static_cast<int>(RateCategory::kExternal)] == file_bytes);
    CHECK(p.rate.bytes_frame0 == 0);
    CHECK_FALSE(p.rate.frame0_known);
    CHECK(std::isnan(p.rate.kbps));
    CHECK(std::isnan(p.rate.bpvf));
    CHECK(p.rate.bpvf_with_frame0 == Approx(8.0 * double(file_bytes) / double(vf)));
    CHECK(p.rate.kbps_with_frame0 > 0);
    // The distortion of the decoder's own output, as the quantization implies.
    auto expected = ComputeDistortion(input, DeltaZlibOracle(input, q), no_surface);
    REQUIRE(expected.ok());
    CHECK(std::isfinite(p.distortion.kg));
    CHECK(p.distortion.kg == Approx(expected->kg).epsilon(1e-12));
    CHECK(p.distortion.rmse == Approx(expected->rmse).epsilon(1e-12));
    CHECK(p.distortion.max_err == Approx(expected->max_err).epsilon(1e-12));
    CHECK(p.distortion.kg < previous_kg);
    CHECK(p.rate.bytes > previous_bytes);
    previous_kg = p.distortion.kg;
    previous_bytes = p.rate.bytes;
    // The swept user parameter is an integer, the fixed ones typed by their table.
    REQUIRE(p.swept.has_value());
    CHECK(p.swept->key == "q");
    CHECK(p.swept->type == PointParam::Type::kInteger);
    CHECK(p.swept->integer == q);
    for (const PointParam& param : p.params) {
      INFO(param.key);
      if (param.key == "name" || param.key == "encode" || param.key == "decode")
        CHECK(param.type == PointParam::Type::kString);
      else if (param.key == "timeout_s")
        CHECK(param.type == PointParam::Type::kReal);
      else
        CHECK((param.key == "q" && param.type == PointParam::Type::kInteger));
    }
    // The descriptor reproduces the coder.
    auto coder = CoderRegistry::Builtin().FromDescriptor(p.descriptor);
    REQUIRE(coder.ok());
    CHECK((*coder)->Descriptor() == p.descriptor);
  }

  // A codec that reports its frame-0 bytes: the figures without frame 0 exist.
  const PointResult& copy = PointOf(r, "copy-reported");
  const uint64_t pc2_bytes = 32 + 12 * uint64_t(vf);
  CHECK(copy.rate.frame0_known);
  CHECK(copy.rate.bytes == pc2_bytes);
  CHECK(copy.rate.bytes_frame0 == 32);
  CHECK(copy.rate.bytes_by_chunk[static_cast<int>(RateCategory::kFrame0)] == 32);
  CHECK(copy.rate.bytes_by_chunk[static_cast<int>(RateCategory::kExternal)] == pc2_bytes - 32);
  CHECK(copy.rate.bpvf == Approx(8.0 * double(pc2_bytes - 32) / double(vf)));
  CHECK(std::isfinite(copy.rate.kbps));
  // A float32 copy loses what the none coder's raw floats lose.
  const PointResult& none = PointOf(r, "none");
  CHECK(copy.distortion.kg == none.distortion.kg);
  CHECK(copy.distortion.max_err == none.distortion.max_err);
  CHECK(none.rate.frame0_known);
  CHECK(PointOf(r, "quant-zstd").rate.frame0_known);

  // In the file: the unknown figures are null, frame0_known false.
  const Json j = Json::parse(ScratchDir::Slurp(out));
  bool seen = false;
  for (const Json& p : j["points"]) {
    if (p["label"] != "delta-zlib") continue;
    seen = true;
    CHECK(p["rate"]["frame0_known"] == false);
    CHECK(p["rate"]["kbps"].is_null());
    CHECK(p["rate"]["bpvf"].is_null());
    CHECK(p["rate"]["kbps_with_frame0"].is_number());
    CHECK(p["rate"]["bytes_by_chunk"]["external"] == p["rate"]["bytes"]);
    CHECK(p["swept"]["value"].is_number_integer());
  }
  CHECK(seen);
  CHECK(j["failed_points"] == Json::array());  // written, empty
}

TEST_CASE("external sweep: every failure is a failed point with its message, the sweep goes on", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  const std::string shrink = dir.Write("shrink.py",
                                       "import struct, sys\n"
                                       "d = open(sys.argv[1], 'rb').read()\n"
                                       "magic, version, p, start, rate, s = struct.unpack_from('<12siiffi', d)\n"
                                       "body = b''.join(d[32 + 12 * p * f:32 + 12 * p * f + 12 * (p - 1)] "
                                       "for f in range(s))\n"
                                       "open(sys.argv[2], 'wb').write("
                                       "struct.pack('<12siiffi', magic, version, p - 1, start, rate, s) + body)\n");
  Json hang = External("hang", "sh -c 'sleep 30' sh {stream}", "cp {stream} {output}", {{"timeout_s", 1}});
  const Json coders = Json::array({
      {{"coder", "none"}},
      External("missing", "famcbench-no-such-codec-7f3a {input} {stream}", "cp {stream} {output}"),
      External("exit3", "sh -c 'echo first words >&2; echo last words >&2; exit 3' sh {stream}",
               "cp {stream} {output}"),
      External("nostream", "true {input} {stream}", "cp {stream} {output}"),
      External("empty", "touch {stream}", "cp {stream} {output}"),
      External("badcount", "cp {input} {stream}", "python3 " + Quoted(shrink) + " {stream} {output}"),
      hang,
      Identity("badframe0", "lots"),
      Identity("bigframe0", "999999999"),
      // The decoder reads the input path the encoder saw: it is gone by then.
      External("peek", "sh -c 'echo \"$1\" > \"$2\"' sh {input} {stream}",
               "sh -c 'cp \"$(cat \"$1\")\" \"$2\"' sh {stream} {output}"),
      Identity("good-after"),
  });
  const std::string cfg = WriteConfig(dir, Config(coders));
  const std::string out = dir.Path("out.json");
  const auto t0 = std::chrono::steady_clock::now();
  const SweepSummary s = MustRunSweep(SweepOptionsFor(cfg, out));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 15);  // the hanging encoder was killed at its 1 s
  CHECK(s.finished == 2);
  CHECK_FALSE(s.interrupted);
  REQUIRE(s.failed.size() == 9);
  CHECK_THAT(s.failed[0], Catch::StartsWith("f/missing: "));

  const ResultsFile r = MustReadResults(out);
  // Only whole points are in `points`: the failed ones have no figures.
  REQUIRE(r.points.size() == 2);
  CHECK(r.points[0].label == "none");
  CHECK(r.points[1].label == "good-after");
  REQUIRE(r.failed.size() == 9);
  const std::vector<std::string> order = {"missing", "exit3",     "nostream",  "empty", "badcount",
                                          "hang",    "badframe0", "bigframe0", "peek"};
  for (size_t i = 0; i < order.size(); ++i) {
    CHECK(r.failed[i].label == order[i]);  // config order
    CHECK(r.failed[i].coder == "external");
    CHECK(r.failed[i].sequence == "f");
    CHECK_FALSE(r.failed[i].swept.has_value());
    CHECK(CoderRegistry::Builtin().FromDescriptor(r.failed[i].descriptor).ok());
    CHECK(s.failed[i] == "f/" + order[i] + ": " + r.failed[i].message);
  }
  auto message = [&](const std::string& label) { return FailedOf(r, label).message; };
  CHECK_THAT(message("missing"),
             Catch::EndsWith("external 'missing': encoder: command 'famcbench-no-such-codec-7f3a' not found on PATH"));
  CHECK_THAT(message("exit3"), Catch::Contains("external 'exit3': encoder: `sh -c "));
  CHECK_THAT(message("exit3"),
             Catch::EndsWith("` exited with status 3; the last lines of its stderr:\n  first words\n  last words\n"));
  CHECK_THAT(message("nostream"),
             Catch::EndsWith("external 'nostream': encoder exited 0 but wrote no stream at {stream}"));
  CHECK_THAT(message("empty"), Catch::EndsWith("external 'empty': encoder wrote an empty stream (0 bytes)"));
  const Animation input = LoadInput(cfg);
  const std::string v = std::to_string(input.num_vertices());
  const std::string f = std::to_string(kFrames);
  CHECK_THAT(message("badcount"),
             Catch::EndsWith("external 'badcount': decoder output has " + f + " frames x " +
                             std::to_string(input.num_vertices() - 1) + " vertices, the input " + f + " x " + v));
  CHECK_THAT(message("hang"), Catch::Contains("external 'hang': encoder: `sh -c 'sleep 30' sh "));
  CHECK_THAT(message("hang"), Catch::Contains("` timed out after 1 s (killed)"));
  CHECK_THAT(message("badframe0"),
             Catch::EndsWith("encoder printed 'famcbench: frame0_bytes=lots': frame0_bytes must be a whole number of "
                             "bytes"));
  CHECK_THAT(message("bigframe0"),
             Catch::EndsWith("encoder reports frame0_bytes=999999999 but its stream has " +
                             std::to_string(32 + 12 * input.num_vertices() * kFrames) + " bytes"));
  CHECK_THAT(message("peek"), Catch::Contains("external 'peek': decoder: `sh -c "));
  CHECK_THAT(message("peek"), Catch::Contains("exited with status 1"));
  CHECK_THAT(message("peek"), Catch::Contains("input.pc2"));  // cp names the file it could not read

  // The file's failed_points carry the same.
  const Json j = Json::parse(ScratchDir::Slurp(out));
  REQUIRE(j["failed_points"].size() == 9);
  CHECK(j["failed_points"][1]["label"] == "exit3");
  CHECK(j["failed_points"][1]["message"] == r.failed[1].message);

  // With two points at a time (commands started from two threads): the same
  // points pass and fail, the file in the same order.
  SweepOptions two = SweepOptionsFor(cfg, dir.Path("out2.json"));
  two.jobs = 2;
  const SweepSummary s2 = MustRunSweep(two);
  CHECK(s2.finished == 2);
  CHECK(s2.failed.size() == 9);
  const ResultsFile r2 = MustReadResults(two.output_path);
  REQUIRE(r2.points.size() == 2);
  CHECK(r2.points[1].label == "good-after");
  CHECK(r2.points[1].rate.bytes == r.points[1].rate.bytes);
  CHECK(r2.points[1].distortion.kg == r.points[1].distortion.kg);
  REQUIRE(r2.failed.size() == 9);
  for (size_t i = 0; i < order.size(); ++i) {
    CHECK(r2.failed[i].label == order[i]);
    // The same message but for the scratch folder's random name.
    CHECK(r2.failed[i].message.size() == r.failed[i].message.size());
  }
}

TEST_CASE("external sweep: --resume runs the failed points again and drops them when they pass", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  const std::string flag = dir.Path("ready");
  // Fails until the flag file exists (a user parameter gives its path).
  Json flaky = External("flaky",
                        "sh -c 'test -e \"$0\" || {{ echo not ready >&2; exit 7; }}; cp \"$1\" \"$2\"' {flag} "
                        "{input} {stream}",
                        "cp {stream} {output}", {{"flag", flag}});
  flaky["ladder"] = {{"level", {1, 2}}};
  const std::string cfg = WriteConfig(dir, Config(Json::array({{{"coder", "none"}}, flaky})));
  const std::string out = dir.Path("out.json");

  SweepSummary first = MustRunSweep(SweepOptionsFor(cfg, out));
  CHECK(first.finished == 1);
  REQUIRE(first.failed.size() == 2);
  CHECK_THAT(first.failed[0], Catch::StartsWith("f/flaky:level=1: "));
  CHECK_THAT(first.failed[0], Catch::Contains("exited with status 7"));
  CHECK_THAT(first.failed[0], Catch::EndsWith("  not ready\n"));
  ResultsFile r = MustReadResults(out);
  REQUIRE(r.failed.size() == 2);
  REQUIRE(r.failed[0].swept.has_value());
  CHECK(r.failed[0].swept->type == PointParam::Type::kInteger);
  CHECK(r.failed[0].swept->integer == 1);

  // Still failing: the same two failed points, not duplicated.
  SweepOptions resume = SweepOptionsFor(cfg, out);
  resume.resume = true;
  SweepSummary again = MustRunSweep(resume);
  CHECK(again.already_present == 1);
  CHECK(again.finished == 0);
  CHECK(again.failed.size() == 2);
  CHECK(MustReadResults(out).failed.size() == 2);

  // A resume that selects none of them keeps them as they were.
  SweepOptions other = resume;
  other.filter = "*/none";
  SweepSummary unselected = MustRunSweep(other);
  CHECK(unselected.already_present == 1);
  CHECK(unselected.finished == 0);
  CHECK(unselected.failed.empty());
  CHECK(MustReadResults(out).failed.size() == 2);

  std::ofstream(flag) << "";
  SweepSummary fixed = MustRunSweep(resume);
  CHECK(fixed.already_present == 1);
  CHECK(fixed.finished == 2);
  CHECK(fixed.failed.empty());
  r = MustReadResults(out);
  CHECK(r.failed.empty());
  REQUIRE(r.points.size() == 3);
  CHECK(PointOf(r, "flaky", 2).rate.bytes > 0);
  CHECK(Json::parse(ScratchDir::Slurp(out))["failed_points"] == Json::array());
}

TEST_CASE("external sweep: a non-deterministic encoder fails its point when repetitions > 1", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  // The stream is the input plus a varying tail; the decoder cuts the tail off.
  const std::string trim = dir.Write("trim.py",
                                     "import struct, sys\n"
                                     "d = open(sys.argv[1], 'rb').read()\n"
                                     "p, s = struct.unpack_from('<i', d, 16)[0], struct.unpack_from('<i', d, 28)[0]\n"
                                     "open(sys.argv[2], 'wb').write(d[:32 + 12 * p * s])\n");
  const std::string counter = dir.Path("count");
  const Json coders =
      Json::array({External("varying",
                            "sh -c 'cp \"$0\" \"$1\"; echo x >> \"$2\"; wc -c < \"$2\" >> \"$1\"' {input} {stream} " +
                                Quoted(counter),
                            "python3 " + Quoted(trim) + " {stream} {output}"),
                   Identity("steady")});
  const std::string cfg = WriteConfig(dir, Config(coders, 2));
  const SweepSummary s = MustRunSweep(SweepOptionsFor(cfg, dir.Path("out.json")));
  CHECK(s.finished == 1);
  REQUIRE(s.failed.size() == 1);
  CHECK_THAT(s.failed[0], Catch::StartsWith("f/varying: "));
  CHECK_THAT(s.failed[0], Catch::Contains("the stream differs between repetitions (a non-deterministic encoder: set "
                                          "\"repetitions\": 1 in the config to measure it once)"));
  const ResultsFile r = MustReadResults(dir.Path("out.json"));
  REQUIRE(r.points.size() == 1);
  CHECK(r.points[0].timings.repetitions == 2);
}

TEST_CASE("external sweep: a placeholder with no parameter stops the config before anything runs", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  const std::string marker = dir.Path("ran");
  const Json coders =
      Json::array({Identity("fine"), External("typo", "sh -c 'touch \"$0\"' " + Quoted(marker) + " {stream} {qp}",
                                              "cp {stream} {output}", {{"q", 8}})});
  const std::string cfg = WriteConfig(dir, Config(coders));
  auto s = RunSweep(SweepOptionsFor(cfg, dir.Path("out.json")));
  REQUIRE_FALSE(s.ok());
  CHECK(s.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(s.status().message(), Catch::StartsWith(cfg + ": coders[1]: external 'typo': encode: placeholder {qp} "
                                                           "names no parameter (known: {input}, "));
  CHECK_THAT(s.status().message(), Catch::Contains("{fps}, {q})"));
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
  CHECK_FALSE(fs::exists(marker));
}

TEST_CASE("external config: user parameters in params and ladder, labels from the name", "[runner]") {
  const CoderRegistry& registry = CoderRegistry::Builtin();
  auto parse = [&](const Json& coder) {
    return ParseConfig(FiguresJson::parse(Config(Json::array({coder})).dump()), "c.json", registry);
  };
  auto error = [&](const Json& coder) {
    auto c = parse(coder);
    REQUIRE_FALSE(c.ok());
    CHECK(c.status().code() == StatusCode::kInvalidArgument);
    return c.status().message();
  };
  const std::string enc = "enc {input} {stream} {q}", dec = "dec {stream} {output}";

  Json typed = External("typed", enc, dec, {{"q", 8}, {"r", 0.5}, {"b", true}, {"s", "fast"}});
  auto c = parse(typed);
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  const CoderSpec& spec = c->coders[0];
  CHECK(spec.label == "typed");
  auto value = [&](const std::string& key) {
    for (const CoderParamValue& p : spec.params)
      if (p.key == key) return p.value;
    return std::string("(absent)");
  };
  CHECK(value("q") == "8");
  CHECK(value("r") == "0.5");
  CHECK(value("b") == "1");
  CHECK(value("s") == "fast");

  Json labelled = External("a/b", enc, dec, {{"q", 1}});
  CHECK(error(labelled) == "c.json: coders[0].label: is missing and the coder's name 'a/b' has a '/': give a label");
  labelled["label"] = "ab";
  CHECK(parse(labelled).ok());

  CHECK(error(External("x", enc, dec, {{"q", Json::array({1})}})) ==
        "c.json: coders[0].params.q: a user parameter must be a string, a number or a boolean");
  CHECK(error(External("x", enc, dec, {{"q", 1}, {"9z", 1}})) ==
        "c.json: coders[0].params.9z: coder 'external': '9z' is neither one of its parameters (name, encode, decode, "
        "timeout_s) nor a user parameter name (letters, digits, _; not starting with a digit)");

  Json ladder = External("x", enc, dec);
  ladder["ladder"] = {{"q", {4, "six"}}};
  CHECK(error(ladder) == "c.json: coders[0].ladder.q[1]: must be a number (a ladder sweeps numeric values)");
  ladder["ladder"] = {{"q", {4, 6.5}}};
  auto mixed = parse(ladder);
  REQUIRE(mixed.ok());
  CHECK(mixed->coders[0].ladder->value_texts == std::vector<std::string>{"4", "6.5"});
  ladder["params"]["q"] = 3;
  CHECK(error(ladder) == "c.json: coders[0].params.q: is also the swept ladder key");
  Json by_name = External("x", enc, dec, {{"q", 1}});
  by_name["params"].erase("name");
  by_name["ladder"] = {{"name", {1, 2}}};
  CHECK(error(by_name) == "c.json: coders[0].ladder.name: is a string parameter: a ladder sweeps a numeric one");

  // Two external coders with one name need labels.
  auto twice = ParseConfig(
      FiguresJson::parse(
          Config(Json::array({External("same", enc, dec, {{"q", 1}}), External("same", enc, dec, {{"q", 2}})})).dump()),
      "c.json", registry);
  REQUIRE_FALSE(twice.ok());
  CHECK_THAT(twice.status().message(), Catch::StartsWith("c.json: coders[1].label: duplicate label 'same'"));
}

TEST_CASE("external sweep: the error of an example script reaches its failed point", "[runner]") {
  ScratchDir dir("famc_external_sweep");
  Json dz = External("delta-zlib", "python3 " + Quoted(kDeltaZlib) + " encode {input} {stream} {q}",
                     "python3 " + Quoted(kDeltaZlib) + " decode {stream} {output}");
  dz["ladder"] = {{"q", {2, 30}}};
  const std::string cfg = WriteConfig(dir, Config(Json::array({dz})));
  const SweepSummary s = MustRunSweep(SweepOptionsFor(cfg, dir.Path("out.json")));
  CHECK(s.finished == 1);
  REQUIRE(s.failed.size() == 1);
  CHECK_THAT(s.failed[0], Catch::StartsWith("f/delta-zlib:q=30: "));
  CHECK_THAT(s.failed[0], Catch::Contains("exited with status 2; the last lines of its stderr:\n"));
  CHECK_THAT(s.failed[0], Catch::EndsWith("delta_zlib.py: error: q = 30 must be in [1, 24] bits\n"));
}

// Debian's draco tools (package `draco`) behind scripts/codecs/draco_cli.py:
// skipped where they are not installed.
TEST_CASE("external sweep: draco_cli.py keeps the point order and reports frame 0", "[runner]") {
  for (const char* tool : {"draco_encoder", "draco_decoder"}) {
    if (std::system((std::string("command -v ") + tool + " > /dev/null 2>&1").c_str()) != 0) {
      WARN(tool << " is not on PATH (Debian package draco): draco_cli.py not tested");
      return;
    }
  }
  ScratchDir dir("famc_external_sweep");
  const std::string script = FAMC_SOURCE_DIR "/scripts/codecs/draco_cli.py";
  // A copy of each stream, to take frame 0's record apart.
  Json dc = External("draco-cli",
                     "sh -c 'python3 \"$0\" encode \"$1\" \"$2\" \"$3\" && cp \"$2\" \"$4\"' " + Quoted(script) +
                         " {input} {stream} {qp} " + Quoted(dir.Path("dc_")) + "{qp}.bin",
                     "python3 " + Quoted(script) + " decode {stream} {output}");
  dc["ladder"] = {{"qp", {8, 12}}};
  const std::string cfg = WriteConfig(dir, Config(Json::array({dc})));
  const SweepSummary s = MustRunSweep(SweepOptionsFor(cfg, dir.Path("out.json")));
  INFO((s.failed.empty() ? "" : s.failed[0]));
  REQUIRE(s.failed.empty());
  const ResultsFile r = MustReadResults(dir.Path("out.json"));
  const Animation input = LoadInput(cfg);
  double previous_kg = INFINITY;
  for (const int qp : {8, 12}) {
    INFO("qp = " << qp);
    const PointResult& p = PointOf(r, "draco-cli", qp);
    const std::string stream = ScratchDir::Slurp(dir.Path("dc_" + std::to_string(qp) + ".bin"));
    REQUIRE(stream.size() > 16);
    CHECK(p.rate.bytes == stream.size());
    // frame 0 = the 12-byte header, frame 0's length field and its record.
    uint32_t first = 0;
    std::memcpy(&first, stream.data() + 12, 4);
    CHECK(p.rate.frame0_known);
    CHECK(p.rate.bytes_frame0 == 16 + uint64_t{first});
    CHECK(p.rate.bytes_by_chunk[static_cast<int>(RateCategory::kExternal)] == p.rate.bytes - p.rate.bytes_frame0);
    // Each frame quantized on a 2^qp - 1 step grid over its largest extent:
    // no vertex moves more than half a step's diagonal (a reordering would).
    double bound = 0;
    for (int f = 0; f < input.num_frames(); ++f) {
      const Eigen::MatrixXd frame = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
          input.positions().row(f).data(), input.num_vertices(), 3);
      const double extent = (frame.colwise().maxCoeff() - frame.colwise().minCoeff()).maxCoeff();
      bound = std::max(bound, std::sqrt(3.0) / 2 * extent / double((1 << qp) - 1));
    }
    CHECK(p.distortion.max_err <= bound * 1.01);
    CHECK(p.distortion.kg < previous_kg);
    previous_kg = p.distortion.kg;
  }
}

TEST_CASE("external config: every committed config reads and plans its points", "[runner]") {
  for (const auto& e : fs::directory_iterator(fs::path(FAMC_SOURCE_DIR) / "configs")) {
    if (e.path().extension() != ".json") continue;
    INFO(e.path());
    auto config = ReadConfig(e.path().string(), CoderRegistry::Builtin());
    INFO(config.status().ToString());
    REQUIRE(config.ok());
    auto plan = PlanPoints(*config, CoderRegistry::Builtin());
    REQUIRE(plan.ok());
    CHECK_FALSE(plan->empty());
    if (e.path().filename() != "external.json") continue;
    std::vector<std::string> labels;
    for (const CoderSpec& c : config->coders) labels.push_back(c.label);
    CHECK(labels == std::vector<std::string>{"lift", "draco", "draco-cli", "quant-zstd", "delta-zlib"});
    CHECK(plan->size() == 2 * 5 * 4);
    for (const PlannedPoint& p : *plan)
      if (p.coder == "external") CHECK((p.swept->first == "qp" || p.swept->first == "q"));
  }
}
