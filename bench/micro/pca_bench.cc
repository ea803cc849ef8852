// Speed of the `pca` residual coder (codec/residual/pca_*; paper §3.1).
// Targets (issue 4 §5): the whole pca FAMC encode of Chicken (V = 3030,
// F = 400, 30 clusters) <= 10 s and its decode <= 0.5 s, of which the
// residual coder has most; Release, 2 threads.
//   BM_PcaDecomposition: one cluster's PCA at N = 399 frames and D = 3·V_k
//     from 30 to 3000: the cost grows as D·min(D, N)² + min(D, N)³, i.e.
//     cubically while D < N and then linearly in D (the Gram matrix of the
//     smaller side); the complexity fit is against min(D, N)^3 up to D = N
//     (BM_PcaDecomposition_BelowN) and O(D) beyond (BM_PcaDecomposition_AboveN).
//   BM_PcaEncode / BM_PcaDecode: a Chicken-sized block (399 x 9090, 30
//     clusters of 101 vertices) at a few budgets.
//   bench_micro --benchmark_filter=Pca
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "codec/io/animation_io.h"
#include "codec/linalg/pca_decomposition.h"
#include "codec/residual/pca_decoder.h"
#include "codec/residual/pca_encoder.h"

namespace famc {
namespace {

constexpr int kFrames = 399;
constexpr int kVertices = 3030;
constexpr int kClusters = 30;

// Smooth modes plus noise, like skinning residuals.
SignalBlock MakeResidual(int frames, int cols) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  SignalBlock r(frames, cols);
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < cols; ++c)
      r(f, c) = 0.5 * std::sin(0.11 * f + 0.05 * (c / 3) + c % 3) +
                0.2 * std::sin(0.37 * f * (1 + c % 3) + 0.3 * (c / 3)) + 0.01 * g(rng);
  return r;
}

void Decomposition(benchmark::State& state, int64_t complexity_n) {
  const int d = static_cast<int>(state.range(0));
  const Eigen::MatrixXd x = MakeResidual(kFrames, d);
  for (auto _ : state) {
    auto pca = DecomposePca(x);
    if (!pca.ok()) state.SkipWithError("decomposition failed");
    benchmark::DoNotOptimize(pca->singular_values.data());
  }
  state.SetComplexityN(complexity_n);
}
void BM_PcaDecomposition_BelowN(benchmark::State& s) { Decomposition(s, s.range(0)); }
void BM_PcaDecomposition_AboveN(benchmark::State& s) { Decomposition(s, s.range(0)); }
BENCHMARK(BM_PcaDecomposition_BelowN)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Arg(399)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNCubed);
BENCHMARK(BM_PcaDecomposition_AboveN)
    ->Arg(399)
    ->Arg(750)
    ->Arg(1500)
    ->Arg(3000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

std::vector<int32_t> Partition() {
  std::vector<int32_t> p(kVertices);
  for (int v = 0; v < kVertices; ++v) p[static_cast<size_t>(v)] = v * kClusters / kVertices;
  return p;
}

// range(0) = budget [bytes].
void BM_PcaEncode(benchmark::State& state) {
  const SignalBlock r = MakeResidual(kFrames, 3 * kVertices);
  const std::vector<int32_t> part = Partition();
  PcaParams p;
  p.budget_bytes = state.range(0);
  PcaEncodeInfo info;
  for (auto _ : state) {
    auto enc = EncodePcaResidual(r, part, kClusters, p, &info);
    if (!enc.ok()) state.SkipWithError("encode failed");
    benchmark::DoNotOptimize(enc->bytes.data());
    state.counters["bytes"] = static_cast<double>(enc->bytes.size());
  }
  state.counters["passes"] = info.coding_passes;
}
BENCHMARK(BM_PcaEncode)->Arg(20000)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PcaDecode(benchmark::State& state) {
  const SignalBlock r = MakeResidual(kFrames, 3 * kVertices);
  const std::vector<int32_t> part = Partition();
  PcaParams p;
  p.budget_bytes = state.range(0);
  auto enc = EncodePcaResidual(r, part, kClusters, p);
  if (!enc.ok()) {
    state.SkipWithError("encode failed");
    return;
  }
  for (auto _ : state) {
    auto dec = DecodePcaResidual(enc->bytes, kFrames, 3 * kVertices, part, kClusters, "bench");
    if (!dec.ok()) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(dec->data());
  }
}
BENCHMARK(BM_PcaDecode)->Arg(20000)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The real Chicken (400 frames: rows 1..399, positions minus each vertex's
// temporal mean, a proxy of the skinning residual), 30 vertex-index blocks.
void BM_PcaEncodeChickenProxy(benchmark::State& state) {
  static const StatusOr<Animation> anim = ReadAnimation(FAMC_DATA_DIR "/chicken");
  if (!anim.ok()) {
    state.SkipWithError(anim.status().ToString().c_str());
    return;
  }
  SignalBlock r = anim->positions().bottomRows(anim->num_frames() - 1);
  r.rowwise() -= r.colwise().mean();
  const std::vector<int32_t> part = Partition();
  PcaParams p;
  p.budget_bytes = state.range(0);
  for (auto _ : state) {
    auto enc = EncodePcaResidual(r, part, kClusters, p);
    if (!enc.ok()) state.SkipWithError("encode failed");
    benchmark::DoNotOptimize(enc->bytes.data());
    state.counters["bytes"] = static_cast<double>(enc->bytes.size());
  }
}
BENCHMARK(BM_PcaEncodeChickenProxy)->Arg(20000)->Arg(80000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace famc
