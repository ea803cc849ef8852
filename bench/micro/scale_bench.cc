// How the cost of every FAMC coder grows with the animation (issue 22 §3):
// encode, decode and each encoder stage against the number of vertex
// positions N = V x F, with V and F varied separately, and a complexity fit
// (Google Benchmark's least squares on N) for each.
//
//  - V axis ("/V/level"): the first 50 frames of Chicken (3030 V), each
//    triangle split into four `level` times (codec/mesh/refine.h): 3,030,
//    11,514, 45,312 and 180,654 vertices (about 4x per level).
//  - F axis ("/F/frames"): Chicken's 3030 vertices over its first 50, 100,
//    200 and 400 frames, then the 400 frames stretched 2x and 4x by
//    interpolation (799 and 1,597 frames).
//
// The stage benchmarks ("Stage/<coder>/<stage>/...") report the encoder's
// own stage clock (EncoderOutput::stages, the runner's stage timings) of
// the same encode as "Encode/<coder>/..." (run once per size and kept), as
// manual time. Counters: ns_per_vf = time per vertex position, the figure
// the issue bounds (at most 2x apart between the smallest and largest V).
// The fits: BigO = coefficient of N (oN, or oNLogN for the DCT coder), RMS
// = relative misfit; a stage that grows faster than N shows as a large RMS
// and a rising ns_per_vf.
//
//   bench_micro --benchmark_filter='^(Encode|Decode|Stage)/' (about 10 min)
//   bench_micro --benchmark_filter='^Encode/lift/V'
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "codec/io/animation_io.h"
#include "codec/mesh/refine.h"
#include "codec/pipeline/pipeline.h"

namespace {

using Clock = std::chrono::steady_clock;

const famc::Animation& Chicken() {
  static const famc::Animation chicken = [] {
    const std::string path = std::string(FAMC_DATA_DIR) + "/chicken";
    auto anim = famc::ReadAnimation(path);
    if (!anim.ok()) {
      std::fprintf(stderr, "scale_bench: cannot read %s: %s\n", path.c_str(), anim.status().ToString().c_str());
      std::exit(2);
    }
    return std::move(anim).value();
  }();
  return chicken;
}

enum class Axis { kVertices, kFrames };

// The animation of one size; only the last one is kept (the largest is
// 180,654 x 50 positions, 217 MB).
const famc::Animation& Sized(Axis axis, int arg) {
  static std::pair<Axis, int> key{Axis::kVertices, -1};
  static famc::Animation cached;
  if (key == std::make_pair(axis, arg)) return cached;
  const famc::Animation& c = Chicken();
  auto first = [&](int frames) {
    return famc::Animation(c.positions().topRows(frames), c.triangles(), c.metadata());
  };
  famc::StatusOr<famc::Animation> made = famc::InvalidArgumentError("no size");
  if (axis == Axis::kVertices) {
    made = famc::RefineAnimation(first(50), arg, 1);
  } else if (arg <= c.num_frames()) {
    made = first(arg);
  } else {
    made = famc::RefineAnimation(c, 0, (arg - 1) / (c.num_frames() - 1));
  }
  if (!made.ok()) {
    std::fprintf(stderr, "scale_bench: %s\n", made.status().ToString().c_str());
    std::exit(2);
  }
  cached = std::move(made).value();
  key = {axis, arg};
  return cached;
}

// One encode and decode of a coder at a size, timed, kept for the stage
// benchmarks of the same size.
struct Measured {
  double encode_seconds = 0, decode_seconds = 0;
  std::vector<famc::StageTime> stages;
  size_t bytes = 0;
  int64_t vertex_frames = 0;
  std::string error;
};

const Measured& Measure(const std::string& descriptor, Axis axis, int arg) {
  static std::map<std::tuple<std::string, Axis, int>, Measured> done;
  const auto k = std::make_tuple(descriptor, axis, arg);
  if (auto it = done.find(k); it != done.end()) return it->second;
  Measured m;
  const famc::Animation& a = Sized(axis, arg);
  m.vertex_frames = static_cast<int64_t>(a.num_vertices()) * a.num_frames();
  auto coder = famc::CoderRegistry::Builtin().FromDescriptor(descriptor);
  if (!coder.ok()) {
    m.error = coder.status().ToString();
    return done.emplace(k, m).first->second;
  }
  const auto t0 = Clock::now();
  auto s = famc::Encode(a, **coder);
  const auto t1 = Clock::now();
  if (!s.ok()) {
    m.error = s.status().ToString();
    return done.emplace(k, m).first->second;
  }
  m.encode_seconds = std::chrono::duration<double>(t1 - t0).count();
  m.stages = s->stages;
  m.bytes = s->bytes.size();
  famc::DecodeInputs inputs;
  inputs.limits.max_vertex_frames = famc::kMaxStreamVertexFrames;
  const auto t2 = Clock::now();
  auto d = famc::Decode(s->bytes, "scale.famc", famc::CoderRegistry::Builtin(), inputs);
  const auto t3 = Clock::now();
  if (!d.ok()) {
    m.error = d.status().ToString();
    return done.emplace(k, m).first->second;
  }
  m.decode_seconds = std::chrono::duration<double>(t3 - t2).count();
  return done.emplace(k, m).first->second;
}

enum class What { kEncode, kDecode, kStage };

void Run(benchmark::State& state, const std::string& descriptor, Axis axis, What what, const std::string& stage) {
  const Measured& m = Measure(descriptor, axis, static_cast<int>(state.range(0)));
  if (!m.error.empty()) {
    state.SkipWithError(m.error.c_str());
    return;
  }
  double seconds = what == What::kEncode ? m.encode_seconds : m.decode_seconds;
  if (what == What::kStage) {
    seconds = 0;
    for (const famc::StageTime& st : m.stages)
      if (st.name == stage) seconds = st.seconds;
  }
  for (auto _ : state) state.SetIterationTime(seconds);
  state.SetComplexityN(m.vertex_frames);
  state.counters["vertex_frames"] = static_cast<double>(m.vertex_frames);
  state.counters["ns_per_vf"] = seconds * 1e9 / static_cast<double>(m.vertex_frames);
  if (what == What::kEncode) state.counters["stream_bytes"] = static_cast<double>(m.bytes);
}

// Registered at start-up: for each coder, encode / decode / stages over
// each axis.
const int kRegistered = [] {
  const std::pair<const char*, const char*> coders[] = {{"dct", "dct:qDCT=6"},
                                                        {"lift", "lift:qCoord=6"},
                                                        {"ld", "ld:qLD=7"},
                                                        {"pca", "pca:target_bpvf=2"},
                                                        {"lift-opt", "lift-opt:target_bpvf=2"}};
  const char* stages[] = {"frame0", "global_motion", "segmentation", "affine", "weights", "prediction", "residual"};
  for (const auto& [name, descriptor] : coders) {
    const benchmark::BigO fit = std::string(name) == "dct" ? benchmark::oNLogN : benchmark::oN;
    for (const Axis axis : {Axis::kVertices, Axis::kFrames}) {
      const std::string a = axis == Axis::kVertices ? "/V" : "/F";
      auto add = [&](const std::string& bench_name, What what, const std::string& stage) {
        auto* b = benchmark::RegisterBenchmark(
            bench_name.c_str(), [descriptor = std::string(descriptor), axis, what, stage](benchmark::State& s) {
              Run(s, descriptor, axis, what, stage);
            });
        if (axis == Axis::kVertices)
          b->DenseRange(0, 3);
        else
          b->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Arg(799)->Arg(1597);
        b->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond)->Complexity(fit);
      };
      add(std::string("Encode/") + name + a, What::kEncode, "");
      add(std::string("Decode/") + name + a, What::kDecode, "");
      for (const char* st : stages) add(std::string("Stage/") + name + "/" + st + a, What::kStage, st);
    }
  }
  return 0;
}();

}  // namespace
