// Target `pc2`: a PC2 point cache (codec/io/pc2.h).
#include <cstddef>
#include <cstdint>

#include "codec/io/pc2.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)famc::ParsePc2(famc::fuzz::Bytes(data, size), "fuzz.pc2");
  return 0;
}
