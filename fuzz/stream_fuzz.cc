// Target `stream`: a whole .famc stream, as `famcbench decode` and `info` read
// it. The CRCs are checked, so this target mostly explores the container and
// the coder dispatch; `payload` reaches the coders' parsers.
#include <cstddef>
#include <cstdint>

#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto bytes = famc::fuzz::Bytes(data, size);
  (void)famc::InspectStream(bytes, "fuzz.famc");
  (void)famc::Decode(bytes, "fuzz.famc", famc::CoderRegistry::Builtin(), famc::fuzz::FuzzDecodeInputs());
  return 0;
}
