// Target `gltf`: a glTF 2.0 file, JSON or GLB, read and evaluated
// (codec/io/gltf.h): tinygltf's parse, every accessor, skin, morph target and
// animation check, and the rig evaluation with its weld. A GLB that names no
// file (no "uri" key, nor an escape that could spell one) is also read as a
// file (ReadGltf), the way whose BIN chunk goes to tinygltf apart from its
// JSON, each length checked against the file's size first.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "codec/io/gltf.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  famc::AssetOptions options;
  // The evaluation's output bound the fuzzer can afford (as the stream
  // targets' decoding limit, fuzz_util.h).
  options.max_vertex_frames = int64_t{1} << 16;
  (void)famc::ParseGltf(famc::fuzz::Bytes(data, size), "fuzz.gltf", options);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const bool names_no_file = text.find("uri") == std::string_view::npos && text.find("\\u") == std::string_view::npos;
  if (size >= 4 && std::memcmp(data, "glTF", 4) == 0 && names_no_file) {
    famc::fuzz::ClearScratchDir();
    famc::fuzz::WriteScratchFile("fuzz.glb", famc::fuzz::Text(data, size));
    (void)famc::ReadGltf(famc::fuzz::ScratchDir() + "/fuzz.glb", options);
  }
  return 0;
}
