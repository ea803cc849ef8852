// Speed of animation input (issue "Speed: OBJ reading"): the target is >= 100
// MB/s of OBJ text for the whole Chicken sequence (400 files, ~104 MB) on the
// 2-core team machine, Release build. Bytes/s counts the OBJ text read.
//   bench_micro --benchmark_filter=Obj
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "codec/io/obj_sequence.h"

namespace {

int64_t TotalBytes(const std::vector<std::string>& files) {
  int64_t n = 0;
  for (const auto& f : files) n += static_cast<int64_t>(std::filesystem::file_size(f));
  return n;
}

void BM_ObjSequenceReadChicken(benchmark::State& state) {
  const std::string folder = FAMC_DATA_DIR "/chicken";
  const auto files = famc::ListObjSequence(folder);
  if (!files.ok()) {
    state.SkipWithError(files.status().ToString().c_str());
    return;
  }
  const int64_t bytes = TotalBytes(*files);
  for (auto _ : state) {
    auto animation = famc::ReadObjFrames(*files, folder);
    if (!animation.ok()) {
      state.SkipWithError(animation.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(animation->positions().data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["frames"] = static_cast<double>(files->size());
}
BENCHMARK(BM_ObjSequenceReadChicken)->Unit(benchmark::kMillisecond)->UseRealTime();

// Parsing alone (one Chicken frame already in memory), single thread.
void BM_ObjParseFrame(benchmark::State& state) {
  const std::string path = FAMC_DATA_DIR "/chicken/1.obj";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    state.SkipWithError((path + " is missing: run scripts/fetch-data.sh").c_str());
    return;
  }
  std::string text(std::filesystem::file_size(path), '\0');
  std::FILE* f = std::fopen(path.c_str(), "rb");
  const size_t got = f ? std::fread(text.data(), 1, text.size(), f) : 0;
  if (f) std::fclose(f);
  text.resize(got);
  famc::ObjMesh mesh;
  for (auto _ : state) {
    const famc::Status s = famc::ParseObj(text, path, &mesh);
    if (!s.ok()) {
      state.SkipWithError(s.ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ObjParseFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
