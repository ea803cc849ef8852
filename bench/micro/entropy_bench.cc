// Throughput of the arithmetic coder (codec/entropy). Target (task "Entropy
// coder"): >= 50 M context-coded bins/s for encode and for decode.
// Items = bins (or values for the signed-value benchmarks).
//   bench_micro --benchmark_filter=Entropy
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"

namespace famc {
namespace {

constexpr size_t kBins = 1 << 20;
constexpr size_t kContexts = 8;

// kBins bins over kContexts contexts, P(1) = percent / 100 for every context
// (50: incompressible, the branch-unfriendly worst case).
struct BinStream {
  std::vector<uint8_t> ctx;
  std::vector<uint8_t> bin;
};
BinStream MakeBins(int percent) {
  std::mt19937_64 rng(static_cast<uint64_t>(percent));
  BinStream s;
  s.ctx.resize(kBins);
  s.bin.resize(kBins);
  for (size_t i = 0; i < kBins; ++i) {
    s.ctx[i] = static_cast<uint8_t>(rng() % kContexts);
    s.bin[i] = rng() % 100 < static_cast<uint64_t>(percent);
  }
  return s;
}

std::vector<uint8_t> EncodeBins(const BinStream& s) {
  ArithmeticEncoder enc(kBins / 8);
  ContextSet ctx(kContexts);
  for (size_t i = 0; i < kBins; ++i) enc.EncodeBin(ctx[s.ctx[i]], s.bin[i] != 0);
  return enc.Finish();
}

void BM_EntropyEncodeContextBins(benchmark::State& state) {
  const BinStream s = MakeBins(static_cast<int>(state.range(0)));
  size_t bytes = 0;
  for (auto _ : state) {
    std::vector<uint8_t> out = EncodeBins(s);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBins));
  state.counters["bits_per_bin"] = 8.0 * static_cast<double>(bytes) / kBins;
}
BENCHMARK(BM_EntropyEncodeContextBins)->Arg(2)->Arg(10)->Arg(30)->Arg(50);

void BM_EntropyDecodeContextBins(benchmark::State& state) {
  const BinStream s = MakeBins(static_cast<int>(state.range(0)));
  const std::vector<uint8_t> bytes = EncodeBins(s);
  for (auto _ : state) {
    ArithmeticDecoder dec(bytes, "bench");
    ContextSet ctx(kContexts);
    uint32_t ones = 0;
    for (size_t i = 0; i < kBins; ++i) ones += dec.DecodeBin(ctx[s.ctx[i]]);
    benchmark::DoNotOptimize(ones);
    if (!dec.Finish().ok()) state.SkipWithError("decode failed");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBins));
}
BENCHMARK(BM_EntropyDecodeContextBins)->Arg(2)->Arg(10)->Arg(30)->Arg(50);

void BM_EntropyEncodeBypass(benchmark::State& state) {
  const BinStream s = MakeBins(50);
  for (auto _ : state) {
    ArithmeticEncoder enc(kBins / 8 + 8);
    for (size_t i = 0; i < kBins; ++i) enc.EncodeBypass(s.bin[i] != 0);
    std::vector<uint8_t> out = enc.Finish();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBins));
}
BENCHMARK(BM_EntropyEncodeBypass);

void BM_EntropyDecodeBypass(benchmark::State& state) {
  const BinStream s = MakeBins(50);
  ArithmeticEncoder enc;
  for (size_t i = 0; i < kBins; ++i) enc.EncodeBypass(s.bin[i] != 0);
  const std::vector<uint8_t> bytes = enc.Finish();
  for (auto _ : state) {
    ArithmeticDecoder dec(bytes, "bench");
    uint32_t ones = 0;
    for (size_t i = 0; i < kBins; ++i) ones += dec.DecodeBypass();
    benchmark::DoNotOptimize(ones);
    if (!dec.Finish().ok()) state.SkipWithError("decode failed");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBins));
}
BENCHMARK(BM_EntropyDecodeBypass);

// Laplacian-like quantized residuals (P(0) ~ 0.6), 3 context sets.
std::vector<int32_t> MakeResiduals() {
  std::mt19937_64 rng(42);
  std::geometric_distribution<int32_t> mag(0.4);
  std::vector<int32_t> v(kBins / 4);
  for (int32_t& x : v) x = (rng() & 1) ? mag(rng) : -mag(rng);
  return v;
}

void BM_EntropyEncodeSignedValues(benchmark::State& state) {
  const std::vector<int32_t> values = MakeResiduals();
  const UegConfig cfg;
  size_t bytes = 0;
  for (auto _ : state) {
    ArithmeticEncoder enc(values.size());
    ValueContexts ctx[3];
    for (size_t i = 0; i < values.size(); ++i) EncodeSigned(enc, ctx[i % 3], cfg, values[i]);
    std::vector<uint8_t> out = enc.Finish();
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * values.size()));
  state.counters["bits_per_value"] = 8.0 * static_cast<double>(bytes) / values.size();
}
BENCHMARK(BM_EntropyEncodeSignedValues);

void BM_EntropyDecodeSignedValues(benchmark::State& state) {
  const std::vector<int32_t> values = MakeResiduals();
  const UegConfig cfg;
  ArithmeticEncoder enc;
  {
    ValueContexts ctx[3];
    for (size_t i = 0; i < values.size(); ++i) EncodeSigned(enc, ctx[i % 3], cfg, values[i]);
  }
  const std::vector<uint8_t> bytes = enc.Finish();
  for (auto _ : state) {
    ArithmeticDecoder dec(bytes, "bench");
    ValueContexts ctx[3];
    int64_t sum = 0;
    for (size_t i = 0; i < values.size(); ++i) sum += DecodeSigned(dec, ctx[i % 3], cfg);
    benchmark::DoNotOptimize(sum);
    if (!dec.Finish().ok()) state.SkipWithError("decode failed");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * values.size()));
}
BENCHMARK(BM_EntropyDecodeSignedValues);

}  // namespace
}  // namespace famc
