// Target `ply`: one PLY file, ASCII or binary (codec/io/ply.h).
#include <cstddef>
#include <cstdint>

#include "codec/io/ply.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  famc::PlyMesh mesh;
  (void)famc::ParsePly(famc::fuzz::Bytes(data, size), "fuzz.ply", &mesh);
  return 0;
}
