// Micro-benchmarks of the o3dgc baseline at the size of Chicken
// (3030 V x 400 F): the 5/3 lifting alone, and the whole encode / decode
// through the pipeline (quantization, lifting, arithmetic coding, container).
#include <cmath>

#include <benchmark/benchmark.h>

#include "codec/baselines/o3dgc_shared.h"
#include "codec/pipeline/pipeline.h"

namespace {

famc::Animation MakeWalk(int frames, int vertices) {
  famc::Animation a(frames, vertices);
  for (int f = 0; f < frames; ++f)
    for (int v = 0; v < vertices; ++v)
      a.vertex(f, v) =
          Eigen::Vector3d(0.001 * v + 0.01 * f, std::sin(0.01 * v + 0.05 * f), 0.2 * std::cos(0.003 * v * f));
  famc::TriangleMatrix t(vertices - 2, 3);
  for (int i = 0; i + 2 < vertices; ++i) t.row(i) << i, i + 1, i + 2;
  a.set_triangles(t);
  return a;
}

const famc::Coder& O3dgcCoder() {
  static const std::unique_ptr<famc::Coder> coder = std::move(famc::CoderRegistry::Builtin().Create("o3dgc")).value();
  return *coder;
}

// Forward + inverse over 3·3030 trajectories of 399 samples.
void BM_O3dgcLift53(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<int64_t> x(n), scratch;
  for (auto _ : state) {
    for (int traj = 0; traj < 3 * 3030; ++traj) {
      for (int i = 0; i < n; ++i) x[i] = (i * 37 + traj) % 1024 - 512;
      benchmark::DoNotOptimize(famc::Lift53Forward(x, 0, &scratch));
      benchmark::DoNotOptimize(famc::Lift53Inverse(x, 0, &scratch));
    }
  }
  state.SetItemsProcessed(state.iterations() * 3 * 3030 * n);
}
BENCHMARK(BM_O3dgcLift53)->Arg(399)->Unit(benchmark::kMillisecond);

void BM_O3dgcEncode(benchmark::State& state) {
  const famc::Animation a = MakeWalk(static_cast<int>(state.range(0)), 3030);
  for (auto _ : state) {
    auto s = famc::Encode(a, O3dgcCoder());
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * a.positions().size());
}
BENCHMARK(BM_O3dgcEncode)->Arg(400)->Unit(benchmark::kMillisecond);

void BM_O3dgcDecode(benchmark::State& state) {
  const famc::Animation a = MakeWalk(static_cast<int>(state.range(0)), 3030);
  const auto stream = famc::Encode(a, O3dgcCoder());
  for (auto _ : state) {
    auto d = famc::Decode(stream->bytes, "bench.famc");
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations() * a.positions().size());
}
BENCHMARK(BM_O3dgcDecode)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace
