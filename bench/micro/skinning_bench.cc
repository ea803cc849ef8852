// Speed of the skinning stage (DESIGN.md §4.3-4.5; issue 3 §6): the
// per-vertex weight solve with complexity fits over F and V, and the whole
// motion model (segmentation to 30 clusters + affine fit + control points +
// weights + quantization + prediction) on full Chicken and Dance. Release:
//   bench_micro --benchmark_filter='Weights|MotionModel'
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/micro/synthetic_motion.h"
#include "codec/io/animation_io.h"
#include "codec/mesh/adjacency.h"
#include "codec/segmentation/motion_segmentation.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"

namespace {

struct Setup {
  famc::Animation anim;
  famc::Partition partition;
  famc::CsrAdjacency cluster_adjacency;
  famc::AffineMotion motion;
};

Setup MakeSetup(int rings, int frames) {
  famc::testing::Tube tube;
  tube.around = 24;
  tube.along = rings;
  tube.length = 0.1 * rings;
  std::vector<int32_t> labels;
  Setup s;
  s.anim = famc::testing::BlendedTube(tube, frames, 0.5, &labels);
  // 8 clusters along the tube: each has 1-2 neighbours, as on a real mesh.
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = static_cast<int32_t>(v / 24) * 8 / rings;
  s.partition = *famc::MakePartition(labels);
  const auto adj = famc::BuildVertexAdjacency(s.anim.triangles(), s.anim.num_vertices());
  s.cluster_adjacency = *famc::BuildClusterAdjacency(s.partition, *adj);
  s.motion = *famc::FitAffineMotion(s.anim, s.partition);
  return s;
}

void RunWeights(const Setup& s, benchmark::State& state) {
  for (auto _ : state) {
    auto w = famc::ComputeSkinningWeights(s.anim.frame(0), s.anim, s.partition, s.cluster_adjacency, s.motion);
    if (!w.ok()) {
      state.SkipWithError(w.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(w->weights.data());
  }
}

void BM_WeightsFrames(benchmark::State& state) {
  RunWeights(MakeSetup(50, static_cast<int>(state.range(0))), state);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_WeightsFrames)
    ->RangeMultiplier(2)
    ->Range(25, 400)
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMillisecond);

void BM_WeightsVertices(benchmark::State& state) {
  RunWeights(MakeSetup(static_cast<int>(state.range(0)) / 24, 50), state);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_WeightsVertices)
    ->RangeMultiplier(2)
    ->Range(600, 9600)
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMillisecond);

// The whole motion model on a real sequence; counters give the stage split.
void BM_MotionModel(benchmark::State& state, const std::string& name) {
  static famc::Animation cached;
  static std::string cached_name;
  if (cached_name != name) {
    auto anim = famc::ReadAnimation(FAMC_DATA_DIR "/" + name);
    if (!anim.ok()) {
      state.SkipWithError(anim.status().ToString().c_str());
      return;
    }
    cached = std::move(anim).value();
    cached_name = name;
  }
  const famc::Animation& anim = cached;
  famc::SegmentationOptions options;
  options.target_clusters = 30;
  for (auto _ : state) {
    auto partition = famc::SegmentMotion(anim, options);
    auto adj = famc::BuildVertexAdjacency(anim.triangles(), anim.num_vertices());
    if (!partition.ok() || !adj.ok()) {
      state.SkipWithError("segmentation failed");
      return;
    }
    auto cadj = famc::BuildClusterAdjacency(*partition, *adj);
    auto motion = famc::FitAffineMotion(anim, *partition);
    auto frames = famc::ComputeControlFrames(anim.frame(0), *partition);
    auto points = famc::AffineToControlPoints(*motion, *frames);
    auto decoded = famc::ControlPointsToAffine(*points, *frames);
    auto weights = famc::ComputeSkinningWeights(anim.frame(0), anim, *partition, *cadj, *decoded);
    auto q = famc::QuantizeWeights(*weights);
    auto deq = famc::DequantizeWeights(*weights, *q);
    auto predicted = famc::PredictPositions(anim.frame(0), *decoded, *deq);
    if (!predicted.ok()) {
      state.SkipWithError(predicted.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(predicted->data());
  }
  state.counters["V"] = anim.num_vertices();
  state.counters["F"] = anim.num_frames();
}
BENCHMARK_CAPTURE(BM_MotionModel, chicken, std::string("chicken"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_MotionModel, dance, std::string("dance"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
