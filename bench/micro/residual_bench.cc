// Speed of the residual transforms (codec/residual) on blocks of F frames x
// 3V signals, the shape of a residual matrix. Targets (task "residual
// transforms"): on a Chicken-sized block (F = 400, V = 3030) under 50 ms for
// the lifting and 100 ms for the DCT, each direction, Release, 2 threads.
// Complexity fits: over F at V = 3030 (lifting O(F), DCT O(F log F)) and over
// V at F = 400 (both O(V)). Wall-clock time (OpenMP threads).
//   bench_micro --benchmark_filter='Lift|Dct'
#include <cstdint>
#include <random>

#include <benchmark/benchmark.h>

#include "codec/signal/dct_transform.h"
#include "codec/signal/lifting_transform.h"

namespace famc {
namespace {

constexpr int kChickenV = 3030;
constexpr int kChickenF = 400;

// Smooth trajectories plus noise, like prediction residuals.
SignalBlock MakeReal(int frames, int vertices) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  SignalBlock b(frames, 3 * vertices);
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < 3 * vertices; ++c) b(f, c) = std::sin(0.01 * f * (1 + c % 7)) + 0.1 * g(rng);
  return b;
}

// Quantized residuals at 12 bits.
IntSignalBlock MakeInt(int frames, int vertices) {
  const SignalBlock r = MakeReal(frames, vertices);
  return (r * 1000.0).array().round().cast<int32_t>().matrix();
}

// range(0) = F, range(1) = V; `n` is the complexity N to report.
template <typename Block, typename Make, typename Run>
void RunTransform(benchmark::State& state, Make make, Run run, int64_t n) {
  const int frames = static_cast<int>(state.range(0));
  const int vertices = static_cast<int>(state.range(1));
  const Block input = make(frames, vertices);
  Block work = input;
  for (auto _ : state) {
    state.PauseTiming();
    work = input;
    state.ResumeTiming();
    if (!run(work).ok()) state.SkipWithError("transform failed");
    benchmark::DoNotOptimize(work.data());
  }
  state.SetComplexityN(n);
  state.SetItemsProcessed(state.iterations() * frames * 3 * vertices);
}

void LiftIntForward(benchmark::State& state, int64_t n) {
  RunTransform<IntSignalBlock>(
      state, MakeInt, [](IntSignalBlock& b) { return ForwardLiftingInt(b); }, n);
}
void LiftIntInverse(benchmark::State& state, int64_t n) {
  RunTransform<IntSignalBlock>(
      state,
      [](int f, int v) {
        IntSignalBlock b = MakeInt(f, v);
        (void)ForwardLiftingInt(b);
        return b;
      },
      [](IntSignalBlock& b) { return InverseLiftingInt(b); }, n);
}
void LiftRealForward(benchmark::State& state, int64_t n) {
  RunTransform<SignalBlock>(
      state, MakeReal, [](SignalBlock& b) { return ForwardLiftingReal(b); }, n);
}
void DctForward(benchmark::State& state, int64_t n) {
  auto plan = DctPlan::Create(static_cast<int>(state.range(0)));
  RunTransform<SignalBlock>(
      state, MakeReal, [&](SignalBlock& b) { return plan->Forward(b); }, n);
}
void DctInverse(benchmark::State& state, int64_t n) {
  auto plan = DctPlan::Create(static_cast<int>(state.range(0)));
  RunTransform<SignalBlock>(
      state, MakeReal, [&](SignalBlock& b) { return plan->Inverse(b); }, n);
}

// Families over F (V = 3030) and over V (F = 400) for the complexity fits,
// on 5-smooth lengths; the sequences' own lengths (Horse 48, Crane 175,
// Dance 201, Cow 204, Chicken 400; 201 = 3·67 goes through Bluestein) in a
// family of their own, without a fit.
void OverF(benchmark::internal::Benchmark* b) {
  for (int f : {50, 100, 200, 400, 800, 1600}) b->Args({f, kChickenV});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void OverV(benchmark::internal::Benchmark* b) {
  for (int v : {500, 1000, 2000, kChickenV, 7061}) b->Args({kChickenF, v});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void SequenceLengths(benchmark::internal::Benchmark* b) {
  for (int f : {48, 175, 201, 204, 400}) b->Args({f, kChickenV});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// Complexity N: F for the families over F, V for those over V.
void BM_LiftIntForward_OverF(benchmark::State& s) { LiftIntForward(s, s.range(0)); }
void BM_LiftIntForward_OverV(benchmark::State& s) { LiftIntForward(s, s.range(1)); }
void BM_LiftIntInverse_OverF(benchmark::State& s) { LiftIntInverse(s, s.range(0)); }
void BM_LiftIntInverse_OverV(benchmark::State& s) { LiftIntInverse(s, s.range(1)); }
void BM_LiftRealForward_OverF(benchmark::State& s) { LiftRealForward(s, s.range(0)); }
void BM_LiftRealForward_OverV(benchmark::State& s) { LiftRealForward(s, s.range(1)); }
void BM_DctForward_OverF(benchmark::State& s) { DctForward(s, s.range(0)); }
void BM_DctForward_OverV(benchmark::State& s) { DctForward(s, s.range(1)); }
void BM_DctInverse_OverF(benchmark::State& s) { DctInverse(s, s.range(0)); }
void BM_DctInverse_OverV(benchmark::State& s) { DctInverse(s, s.range(1)); }

BENCHMARK(BM_LiftIntForward_OverF)->Apply(OverF)->Complexity(benchmark::oN);
BENCHMARK(BM_LiftIntForward_OverV)->Apply(OverV)->Complexity(benchmark::oN);
BENCHMARK(BM_LiftIntInverse_OverF)->Apply(OverF)->Complexity(benchmark::oN);
BENCHMARK(BM_LiftIntInverse_OverV)->Apply(OverV)->Complexity(benchmark::oN);
BENCHMARK(BM_LiftRealForward_OverF)->Apply(OverF)->Complexity(benchmark::oN);
BENCHMARK(BM_LiftRealForward_OverV)->Apply(OverV)->Complexity(benchmark::oN);
BENCHMARK(BM_DctForward_OverF)->Apply(OverF)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_DctForward_OverV)->Apply(OverV)->Complexity(benchmark::oN);
BENCHMARK(BM_DctInverse_OverF)->Apply(OverF)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_DctInverse_OverV)->Apply(OverV)->Complexity(benchmark::oN);

void BM_LiftIntForward_Sequences(benchmark::State& s) { LiftIntForward(s, s.range(0)); }
void BM_DctForward_Sequences(benchmark::State& s) { DctForward(s, s.range(0)); }
void BM_DctInverse_Sequences(benchmark::State& s) { DctInverse(s, s.range(0)); }
BENCHMARK(BM_LiftIntForward_Sequences)->Apply(SequenceLengths);
BENCHMARK(BM_DctForward_Sequences)->Apply(SequenceLengths);
BENCHMARK(BM_DctInverse_Sequences)->Apply(SequenceLengths);

}  // namespace
}  // namespace famc
