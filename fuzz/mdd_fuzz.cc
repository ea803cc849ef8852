// Target `mdd`: an MDD point cache (codec/io/mdd.h), read both ways: as is,
// and with the extra rest-pose block of old exporters dropped.
#include <cstddef>
#include <cstdint>

#include "codec/io/mdd.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto bytes = famc::fuzz::Bytes(data, size);
  (void)famc::ParseMdd(bytes, "fuzz.mdd", /*skip_rest_block=*/false);
  (void)famc::ParseMdd(bytes, "fuzz.mdd", /*skip_rest_block=*/true);
  return 0;
}
