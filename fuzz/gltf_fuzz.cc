// Target `gltf`: a glTF 2.0 file, JSON or GLB, read and evaluated
// (codec/io/gltf.h): tinygltf's parse, every accessor, skin, morph target and
// animation check, and the rig evaluation with its weld.
#include <cstddef>
#include <cstdint>

#include "codec/io/gltf.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  famc::AssetOptions options;
  // The evaluation's output bound the fuzzer can afford (as the stream
  // targets' decoding limit, fuzz_util.h).
  options.max_vertex_frames = int64_t{1} << 16;
  (void)famc::ParseGltf(famc::fuzz::Bytes(data, size), "fuzz.gltf", options);
  return 0;
}
