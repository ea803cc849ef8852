// Writes the golden streams (golden.h) into a folder: for every built-in
// coder, <name>.famc encoded from ConformanceClip() with its TestSettings(),
// and manifest.json with the descriptors and hashes. Run through
// scripts/make-goldens.sh, which says when to (CONTRIBUTING.md).
//
//   famc_make_goldens OUT_DIR
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/runner/json_text.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "codec/pipeline/stream_ids.h"
#include "tests/conformance/golden.h"
#include "tests/conformance/test_clip.h"
#include "tests/conformance/variants.h"

namespace {

famc::Status Run(const std::string& out_dir) {
  using namespace famc;
  const CoderRegistry& registry = CoderRegistry::Builtin();
  const Animation clip = testing::ConformanceClip();
  nlohmann::ordered_json manifest;
  manifest["format_version"] = kFormatVersion;
  manifest["clip"] = "tests/conformance/test_clip.h ConformanceClip(): " + std::to_string(clip.num_vertices()) +
                     " vertices, " + std::to_string(clip.num_frames()) + " frames";
  manifest["decoded_sha256"] = "sha256 of the decoded positions (float64 LE, frame by frame) then triangles (int32 LE)";
  // Every stream coder with its TestSettings(), and once more per variant
  // (variants.h: motion=rdo as "<name>-rdo", prediction=levels as "pca-levels").
  struct Stream {
    std::string label, coder;
    std::vector<CoderParamValue> settings;
  };
  std::vector<Stream> streams;
  for (const std::string& name : registry.StreamCoderNames()) {
    ASSIGN_OR_RETURN(const std::unique_ptr<Coder> probe, registry.Create(name));
    streams.push_back({name, name, probe->TestSettings()});
    for (const testing::CoderVariant& v : testing::CoderVariants(*probe)) {
      streams.push_back({name + v.suffix, name, probe->TestSettings()});
      streams.back().settings.push_back({v.key, v.value});
    }
  }
  for (const auto& [name, coder_name, settings] : streams) {
    ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.Create(coder_name, settings));
    ASSIGN_OR_RETURN(const EncodedStream enc, Encode(clip, *coder));
    ASSIGN_OR_RETURN(const Animation dec, Decode(enc.bytes, name + ".famc"));
    RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/" + name + ".famc", enc.bytes));
    manifest["coders"][name] = {{"descriptor", enc.descriptor},
                                {"bytes", enc.bytes.size()},
                                {"stream_sha256", Sha256Hex(enc.bytes)},
                                {"decoded_sha256", testing::DecodedSha256(dec)}};
    std::cout << name << ": " << enc.bytes.size() << " bytes\n";
  }
  return WriteFileAtomic(out_dir + "/manifest.json", JsonText(manifest, 2) + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: famc_make_goldens OUT_DIR\n";
    return 2;
  }
  const famc::Status s = Run(argv[1]);
  if (!s.ok()) {
    std::cerr << "famc_make_goldens: " << s.message() << "\n";
    return 1;
  }
  return 0;
}
