// The fuzz targets' seed corpora (fuzz/, scripts/make-fuzz-corpus.sh) follow
// the registry: every registered coder has a payload corpus, and every seed
// stream still decodes with today's decoders (a format change that forgets
// to regenerate the corpus would leave the fuzzer mutating dead input).
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"

namespace famc {
namespace {

namespace fs = std::filesystem;

const std::string kCorpus = FAMC_SOURCE_DIR "/fuzz/corpus";

std::vector<fs::path> Files(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  return files;
}

TEST_CASE("fuzz corpus: every registered coder has payload seeds that decode", "[conformance][fuzz]") {
  for (const std::string& name : CoderRegistry::Builtin().StreamCoderNames()) {
    INFO("coder " << name);
    const auto seeds = Files(kCorpus + "/payload-" + name);
    REQUIRE_FALSE(seeds.empty());
    for (const fs::path& seed : seeds) {
      INFO(seed.string());
      auto bytes = ReadFileBytes(seed.string());
      REQUIRE(bytes.ok());
      REQUIRE(bytes->size() > 1);
      // The control byte (fuzz/payload_fuzz.cc), then a valid stream of this coder.
      const std::span<const uint8_t> stream = std::span<const uint8_t>(*bytes).subspan(1);
      auto info = InspectStream(stream, seed.string());
      REQUIRE(info.ok());
      CHECK(info->header.coder_name == name);
      auto decoded = Decode(stream, seed.string());
      CHECK(decoded.ok());
    }
  }
}

TEST_CASE("fuzz corpus: every target has seeds", "[conformance][fuzz]") {
  for (const char* target : {"stream", "pc2", "mdd", "md2", "obj", "partition", "config", "results", "csv"}) {
    INFO("target " << target);
    CHECK_FALSE(Files(kCorpus + "/" + target).empty());
  }
}

}  // namespace
}  // namespace famc
