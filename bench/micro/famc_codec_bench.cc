// The whole FAMC codec on real sequences (issue 3 speed targets, this
// machine: Chicken lift encode <= 3 s with segmentation, decode <= 0.3 s;
// Dance encode <= 6 s). Encode = Encode() from the Animation in memory to the
// stream bytes (segmentation, motion, weights, residual, entropy coding);
// decode = Decode() from the bytes alone to the Animation. File reading and
// writing are not included (io_bench.cc measures OBJ reading). Wall time
// (UseRealTime), since the encoder uses every OpenMP thread. The encoder's
// own stage timings of one run are reported as counters, in seconds.
// Every FAMC residual coder has a Chicken encode and decode here (issue 16's
// "within 5 % of the build before the interface", measured side by side).
// The kg-pca baseline (issue 6) runs here too: Chicken and Dance encode in a
// few seconds at most, decode well under one. Issue 4's "lift-opt encode of
// Chicken within 1.5x of lift": chicken_lift9 against chicken_liftopt334,
// lift-opt at the 334.21 kbps lift reaches at qCoord 9 (results/paper);
// run them with OMP_NUM_THREADS=1 for the one-thread comparison.
// Issue 18's "Chicken encode with motion=rdo within 3x of motion=famc for
// each coder, decode within 10 %": Motion/<coder>/<famc|rdo>/<encode|decode>,
// every FAMC coder at a low-to-middle rate, where the motion matters most
// (and pca with prediction=levels as "pca-levels").
//
//   bench_micro --benchmark_filter=Famc
//   bench_micro --benchmark_filter=Motion/
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <benchmark/benchmark.h>

#include "codec/io/animation_io.h"
#include "codec/pipeline/pipeline.h"

namespace {

const famc::Animation& Sequence(const std::string& name) {
  static std::map<std::string, famc::Animation> loaded;
  auto it = loaded.find(name);
  if (it != loaded.end()) return it->second;
  const std::string path = std::string(FAMC_DATA_DIR) + "/" + name;
  auto anim = famc::ReadAnimation(path);
  if (!anim.ok()) {
    std::fprintf(stderr, "famc_codec_bench: cannot read %s: %s\n", path.c_str(), anim.status().ToString().c_str());
    std::exit(2);
  }
  return loaded.emplace(name, std::move(anim).value()).first->second;
}

std::unique_ptr<famc::Coder> MakeCoder(const std::string& descriptor) {
  auto coder = famc::CoderRegistry::Builtin().FromDescriptor(descriptor);
  if (!coder.ok()) {
    std::fprintf(stderr, "famc_codec_bench: %s\n", coder.status().ToString().c_str());
    std::exit(2);
  }
  return std::move(coder).value();
}

void BM_FamcEncode(benchmark::State& state, const std::string& sequence, const std::string& descriptor) {
  const famc::Animation& a = Sequence(sequence);
  const auto coder = MakeCoder(descriptor);
  size_t bytes = 0;
  std::vector<famc::StageTime> stages;
  for (auto _ : state) {
    auto s = famc::Encode(a, *coder);
    if (!s.ok()) {
      state.SkipWithError(s.status().ToString().c_str());
      return;
    }
    bytes = s->bytes.size();
    stages = s->stages;
  }
  state.counters["stream_bytes"] = static_cast<double>(bytes);
  for (const famc::StageTime& st : stages) state.counters[st.name + "_s"] = st.seconds;
}

void BM_FamcDecode(benchmark::State& state, const std::string& sequence, const std::string& descriptor) {
  const famc::Animation& a = Sequence(sequence);
  const auto coder = MakeCoder(descriptor);
  auto s = famc::Encode(a, *coder);
  if (!s.ok()) {
    state.SkipWithError(s.status().ToString().c_str());
    return;
  }
  for (auto _ : state) {
    auto d = famc::Decode(s->bytes, "bench.famc");
    if (!d.ok()) {
      state.SkipWithError(d.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(d->positions().data());
  }
  state.counters["stream_bytes"] = static_cast<double>(s->bytes.size());
}

// Motion/<coder>/<mode>/<encode|decode> on Chicken (issue 18).
const int kMotionRegistered = [] {
  const std::pair<const char*, const char*> settings[] = {{"dct", "dct:qDCT=4"},
                                                          {"lift", "lift:qCoord=5"},
                                                          {"ld", "ld:qLD=7"},
                                                          {"pca", "pca:target_kbps=80"},
                                                          {"pca-levels", "pca:target_kbps=80,prediction=levels"},
                                                          {"lift-opt", "lift-opt:target_kbps=80"}};
  for (const auto& [name, descriptor] : settings)
    for (const char* mode : {"famc", "rdo"}) {
      const std::string d = std::string(descriptor) + ",motion=" + mode;
      const std::string base = std::string("Motion/") + name + "/" + mode;
      benchmark::RegisterBenchmark((base + "/encode").c_str(),
                                   [d](benchmark::State& s) { BM_FamcEncode(s, "chicken", d); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Iterations(3);
      benchmark::RegisterBenchmark((base + "/decode").c_str(),
                                   [d](benchmark::State& s) { BM_FamcDecode(s, "chicken", d); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  return 0;
}();

BENCHMARK_CAPTURE(BM_FamcEncode, chicken_lift8, "chicken", "lift:qCoord=8")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_lift9, "chicken", "lift:qCoord=9")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_liftopt334, "chicken", "lift-opt:target_kbps=334.21")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_dct6, "chicken", "dct:qDCT=6")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_pca150, "chicken", "pca:target_kbps=150")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_ld8, "chicken", "ld:qLD=8")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, dance_lift8, "dance", "lift:qCoord=8")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_lift8, "chicken", "lift:qCoord=8")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_liftopt334, "chicken", "lift-opt:target_kbps=334.21")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_dct6, "chicken", "dct:qDCT=6")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_pca150, "chicken", "pca:target_kbps=150")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_ld8, "chicken", "ld:qLD=8")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, dance_lift8, "dance", "lift:qCoord=8")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcEncode, chicken_kgpca10, "chicken", "kg-pca:q=10")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcEncode, dance_kgpca10, "dance", "kg-pca:q=10")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_FamcDecode, chicken_kgpca10, "chicken", "kg-pca:q=10")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FamcDecode, dance_kgpca10, "dance", "kg-pca:q=10")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
