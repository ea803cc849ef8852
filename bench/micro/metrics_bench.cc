// Micro-benchmarks of the metrics (codec/metrics). The speed target of
// da_surface (issue 22): the whole Chicken (3030 V, 5664 T, 400 F), decoded =
// original + small noise, at most 1 s with 2 threads on the 2-core team
// machine (Release, OpenMP):
//   bench_micro --benchmark_filter=Surface
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "codec/io/animation_io.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/surface_distance.h"

namespace {

// Chicken and a noisy copy (uniform noise of 1e-3·diag0 per coordinate,
// independent per vertex like quantised transform residuals: KG 0.38 %,
// KG with the temporal vertex mean 0.06 %, rmse 1e-3·diag0; a mid-rate coder;
// the lift coder at qCoord=8 leaves KG 0.04 %), loaded once.
struct ChickenPair {
  famc::Animation original, decoded;
};

const ChickenPair& Chicken() {
  static const ChickenPair pair = [] {
    const std::string path = std::string(FAMC_DATA_DIR) + "/chicken";
    auto anim = famc::ReadAnimation(path);
    if (!anim.ok()) {
      std::fprintf(stderr, "metrics_bench: cannot read %s: %s\n", path.c_str(), anim.status().ToString().c_str());
      std::exit(2);
    }
    ChickenPair p{*anim, *anim};
    std::mt19937 rng(1);
    const double a = 1e-3 * p.original.Diagonal0();
    std::uniform_real_distribution<double> u(-a, a);
    famc::PositionMatrix& x = p.decoded.mutable_positions();
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += u(rng);
    return p;
  }();
  return pair;
}

void BM_SurfaceDistanceChicken(benchmark::State& state) {
  const ChickenPair& c = Chicken();
  famc::DistortionOptions o;  // default step 0.005·diag0
  double da = 0;
  for (auto _ : state) {
    auto d = famc::ComputeDistortion(c.original, c.decoded, o);
    if (!d.ok()) {
      state.SkipWithError(d.status().ToString().c_str());
      return;
    }
    da = d->da_surface;
    benchmark::DoNotOptimize(da);
  }
  state.counters["frames"] = c.original.num_frames();
}
BENCHMARK(BM_SurfaceDistanceChicken)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// One frame, single thread: the cost per frame behind the figure above.
void BM_SurfaceDistanceChickenOneFrame(benchmark::State& state) {
  const ChickenPair& c = Chicken();
  const double step = 0.005 * c.original.Diagonal0();
  int64_t samples = 0;
  for (auto _ : state) {
    auto d = famc::ComputeSurfaceDistance(c.original.frame(0), c.original.triangles(), c.decoded.frame(0),
                                          c.original.triangles(), step);
    if (!d.ok()) {
      state.SkipWithError(d.status().ToString().c_str());
      return;
    }
    samples = d->a_to_b.num_samples + d->b_to_a.num_samples;
    benchmark::DoNotOptimize(d->rms);
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["queries_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SurfaceDistanceChickenOneFrame)->Unit(benchmark::kMillisecond);

// One frame, single thread, with each build of the shared-topology kernels
// (1 = SSE2 baseline, 2 = AVX2, 3 = AVX-512F; what the CPU lacks is skipped):
// all give the same bits, this shows what the wider packs buy.
void BM_SurfaceDistanceChickenOneFrameKernel(benchmark::State& state) {
  const auto kernel = static_cast<famc::internal::SurfaceKernel>(state.range(0));
  if (!famc::internal::SurfaceKernelAvailable(kernel)) {
    state.SkipWithError("kernel not available on this CPU or build");
    return;
  }
  const ChickenPair& c = Chicken();
  const double step = 0.005 * c.original.Diagonal0();
  for (auto _ : state) {
    auto d = famc::internal::ComputeSurfaceDistanceWith(kernel, c.original.frame(0), c.original.triangles(),
                                                        c.decoded.frame(0), c.original.triangles(), step);
    if (!d.ok()) {
      state.SkipWithError(d.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(d->rms);
  }
}
BENCHMARK(BM_SurfaceDistanceChickenOneFrameKernel)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

// The vertex figures only (kg, rmse, da_vertex, max_err) on the whole Chicken.
void BM_DistortionVertexChicken(benchmark::State& state) {
  const ChickenPair& c = Chicken();
  famc::DistortionOptions o;
  o.surface = false;
  for (auto _ : state) {
    auto d = famc::ComputeDistortion(c.original, c.decoded, o);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_DistortionVertexChicken)->Unit(benchmark::kMillisecond);

}  // namespace
