// Micro-benchmarks of the container and the none coder: the harness's own
// cost per encode/decode, at the size of Chicken (3030 V x 400 F).
#include <cmath>

#include <benchmark/benchmark.h>

#include "codec/pipeline/pipeline.h"

namespace {

famc::Animation MakeAnimation(int frames, int vertices) {
  famc::Animation a(frames, vertices);
  for (int f = 0; f < frames; ++f)
    for (int v = 0; v < vertices; ++v)
      a.vertex(f, v) = Eigen::Vector3d(0.001 * v + 0.01 * f, std::sin(0.01 * v + 0.05 * f), 0.3 * f);
  famc::TriangleMatrix t(vertices - 2, 3);
  for (int i = 0; i + 2 < vertices; ++i) t.row(i) << i, i + 1, i + 2;
  a.set_triangles(t);
  return a;
}

const famc::Coder& NoneCoder() {
  static const std::unique_ptr<famc::Coder> coder = std::move(famc::CoderRegistry::Builtin().Create("none")).value();
  return *coder;
}

void BM_NoneEncode(benchmark::State& state) {
  const famc::Animation a = MakeAnimation(static_cast<int>(state.range(0)), 3030);
  for (auto _ : state) {
    auto s = famc::Encode(a, NoneCoder());
    benchmark::DoNotOptimize(s);
  }
  state.SetBytesProcessed(state.iterations() * a.positions().size() * 4);
}
BENCHMARK(BM_NoneEncode)->Arg(400)->Unit(benchmark::kMillisecond);

void BM_NoneDecode(benchmark::State& state) {
  const famc::Animation a = MakeAnimation(static_cast<int>(state.range(0)), 3030);
  const auto stream = famc::Encode(a, NoneCoder());
  for (auto _ : state) {
    auto d = famc::Decode(stream->bytes, "bench.famc");
    benchmark::DoNotOptimize(d);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(stream->bytes.size()));
}
BENCHMARK(BM_NoneDecode)->Arg(400)->Unit(benchmark::kMillisecond);

// Container parse alone: dominated by the CRC32 of every chunk.
void BM_ParseStream(benchmark::State& state) {
  const famc::Animation a = MakeAnimation(static_cast<int>(state.range(0)), 3030);
  const auto stream = famc::Encode(a, NoneCoder());
  for (auto _ : state) {
    auto p = famc::ParseStream(stream->bytes, "bench.famc");
    benchmark::DoNotOptimize(p);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(stream->bytes.size()));
}
BENCHMARK(BM_ParseStream)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace
