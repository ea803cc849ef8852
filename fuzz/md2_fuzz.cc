// Target `md2`: a Quake II MD2 model (codec/io/md2.h).
#include <cstddef>
#include <cstdint>

#include "codec/io/md2.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)famc::ParseMd2(famc::fuzz::Bytes(data, size), "fuzz.md2");
  return 0;
}
