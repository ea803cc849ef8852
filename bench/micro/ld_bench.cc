// Speed and rate-distortion figures of the FAMC `ld` residual coder
// (codec/ld) on the raw positions of Chicken (V = 3030, F = 400) and Cow
// (V = 2904, F = 204), all frames as one N x 3V block (no motion model).
// Targets (issue 7, whole FAMC pipeline on Chicken): encode <= 5 s, decode
// <= 2 s; the motion model takes ~0.7 s of that, so the coder alone must stay
// well below. Counters: bytes (payload size), rmse (over all frames, in the
// sequence's units), bpvf (bits per vertex and frame). Wall-clock time.
//   bench_micro --benchmark_filter='Ld'
// Args: sequence (0 Chicken, 1 Cow), predictor (0 delta, 1 linear,
// 2 rotation-invariant), qLD.
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "codec/io/animation_io.h"
#include "codec/ld/ld_decoder.h"
#include "codec/ld/ld_encoder.h"

namespace famc {
namespace {

const Animation* Sequence(int id) {
  static const Animation* seq[2] = {nullptr, nullptr};
  if (seq[id] == nullptr) {
    const std::string path = std::string(FAMC_DATA_DIR) + (id == 0 ? "/chicken" : "/cow");
    auto a = ReadAnimation(path);
    if (!a.ok()) return nullptr;
    seq[id] = new Animation(std::move(*a));  // lives for the whole run
  }
  return seq[id];
}

LdParams ParamsOf(const benchmark::State& state) {
  LdParams p;
  p.predictor = static_cast<LdPredictor>(state.range(1));
  p.qLD = static_cast<int>(state.range(2));
  return p;
}

void BM_LdEncode(benchmark::State& state) {
  const Animation* a = Sequence(static_cast<int>(state.range(0)));
  if (a == nullptr) return state.SkipWithError("sequence missing: run scripts/fetch-data.sh");
  const SignalBlock signal = a->positions();
  const LdParams params = ParamsOf(state);
  size_t bytes = 0;
  double rmse = 0;
  for (auto _ : state) {
    auto enc = EncodeLdResidual(signal, a->triangles(), params);
    if (!enc.ok()) return state.SkipWithError(enc.status().ToString().c_str());
    bytes = enc->bytes.size();
    rmse = std::sqrt((enc->reconstruction - signal).squaredNorm() / (a->num_frames() * a->num_vertices()));
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["rmse"] = rmse;
  state.counters["bpvf"] = 8.0 * static_cast<double>(bytes) / (a->num_frames() * a->num_vertices());
}

void BM_LdDecode(benchmark::State& state) {
  const Animation* a = Sequence(static_cast<int>(state.range(0)));
  if (a == nullptr) return state.SkipWithError("sequence missing: run scripts/fetch-data.sh");
  const SignalBlock signal = a->positions();
  auto enc = EncodeLdResidual(signal, a->triangles(), ParamsOf(state));
  if (!enc.ok()) return state.SkipWithError(enc.status().ToString().c_str());
  for (auto _ : state) {
    auto dec = DecodeLdResidual(enc->bytes, a->num_frames(), 3 * a->num_vertices(), a->triangles(), "ld");
    if (!dec.ok()) return state.SkipWithError(dec.status().ToString().c_str());
    benchmark::DoNotOptimize(dec->data());
  }
}

void BM_LdLayers(benchmark::State& state) {
  const Animation* a = Sequence(static_cast<int>(state.range(0)));
  if (a == nullptr) return state.SkipWithError("sequence missing: run scripts/fetch-data.sh");
  for (auto _ : state) {
    auto l = BuildLdLayers(a->triangles(), a->num_vertices(), 6);
    if (!l.ok()) return state.SkipWithError(l.status().ToString().c_str());
    benchmark::DoNotOptimize(l->num_layers);
  }
}

void RdLadder(benchmark::internal::Benchmark* b) {
  for (int seq : {0, 1})
    for (int pred : {0, 1, 2})
      for (int q : {6, 8, 10}) b->Args({seq, pred, q});
}

BENCHMARK(BM_LdEncode)->Apply(RdLadder)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
BENCHMARK(BM_LdDecode)
    ->Args({0, 0, 10})
    ->Args({0, 1, 10})
    ->Args({0, 2, 10})
    ->Args({1, 1, 10})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK(BM_LdLayers)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace famc
