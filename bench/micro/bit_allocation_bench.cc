// Speed of the lift-opt bit allocation and encoder (codec/rate/
// bit_allocation.h, codec/residual/lift_opt_encoder.h).
//   - BM_AllocateBits: one Lagrangian allocation (bisection on λ) against
//     the number of subbands S = 3·(J+1) of a length-N lifting transform,
//     N = 16 .. 4096 (Complexity fit over S; O(S) expected: each λ solves
//     every subband on its own).
//   - BM_EncodeLiftOpt / BM_EncodeLift: the residual encoders on a
//     Chicken-sized block (399 x 9090, smooth trajectories plus noise), for
//     the "lift-opt within 1.5x lift" target of issue 4 §5 (lift at 6-10
//     bits gives 1.6-3.4 MB here; lift-opt from 40 kB to 1.6 MB).
//     Wall-clock time (OpenMP threads in the lifting); the encoder's tables
//     are built before the timed loop.
//   bench_micro --benchmark_filter='AllocateBits|EncodeLift'
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "codec/rate/bit_allocation.h"
#include "codec/residual/lift_encoder.h"
#include "codec/residual/lift_opt_encoder.h"
#include "codec/signal/lifting_transform.h"

namespace famc {
namespace {

const GgQuantizerTables& Tables() {
  static const GgQuantizerTables t = GgQuantizerTables::Build({kLiftOptDeadZone, kLiftOptReconstruction}).value();
  return t;
}

// The GG quantizer tables, built once per process on the first lift-opt
// encode (OpenMP over the shapes).
void BM_BuildGgTables(benchmark::State& state) {
  for (auto _ : state) {
    auto t = GgQuantizerTables::Build({kLiftOptDeadZone, kLiftOptReconstruction});
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_BuildGgTables)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AllocateBits(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<LiftingSubband> bands = LiftingSubbands(n);
  const LiftingEnergies e = ComputeLiftingEnergies(n).value();
  std::vector<SubbandModel> models;
  int64_t total = 0;
  for (size_t b = 0; b < bands.size(); ++b)
    for (int j = 0; j < 3; ++j) {
      // Coarse bands: larger, smoother; fine bands: small and peaky.
      const double sigma = std::pow(0.6, static_cast<double>(bands.size() - b)) * (1 + j);
      models.push_back(
          {int64_t{bands[b].length} * 3030, e.per_subband[b], {0.5 + 0.1 * static_cast<double>(b), sigma}});
      total += models.back().count;
    }
  (void)Tables();
  for (auto _ : state) {
    auto a = AllocateBits(models, 0.5 * static_cast<double>(total), Tables());
    if (!a.ok()) state.SkipWithError("allocation failed");
    benchmark::DoNotOptimize(a->steps.data());
  }
  state.SetComplexityN(static_cast<int64_t>(models.size()));
  state.counters["subbands"] = static_cast<double>(models.size());
}
BENCHMARK(BM_AllocateBits)
    ->RangeMultiplier(2)
    ->Range(16, 4096)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity(benchmark::oN);

// Chicken-sized residual block: 399 frames x 3030 vertices.
const SignalBlock& ChickenBlock() {
  static const SignalBlock b = [] {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g(0.0, 1.0);
    SignalBlock r(399, 9090);
    for (int f = 0; f < 399; ++f)
      for (int c = 0; c < 9090; ++c) r(f, c) = 0.02 * std::sin(0.01 * f * (1 + c % 7) + 0.1 * c) + 0.002 * g(rng);
    return r;
  }();
  return b;
}

void BM_EncodeLiftOpt(benchmark::State& state) {
  LiftOptParams p;
  p.budget_bytes = state.range(0);
  // Warm-up: the encoder's own tables are built on its first call.
  if (!EncodeLiftOptResidual(ChickenBlock(), p).ok()) state.SkipWithError("encode failed");
  size_t bytes = 0;
  for (auto _ : state) {
    auto e = EncodeLiftOptResidual(ChickenBlock(), p);
    if (!e.ok()) state.SkipWithError("encode failed");
    bytes = e->bytes.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
// Budgets from low rates to the payload of lift at 6 bits on this block.
BENCHMARK(BM_EncodeLiftOpt)->Arg(40000)->Arg(400000)->Arg(1600000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeLift(benchmark::State& state) {
  size_t bytes = 0;
  for (auto _ : state) {
    auto e = EncodeLiftResidual(ChickenBlock(), static_cast<int>(state.range(0)));
    if (!e.ok()) state.SkipWithError("encode failed");
    bytes = e->bytes.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeLift)->Arg(6)->Arg(8)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace famc
