// Target `config`: a sweep config (bench/runner/config.h), JSON text to a
// validated SweepConfig, as `famcbench sweep` reads it.
#include <cstddef>
#include <cstdint>

#include "bench/runner/config.h"
#include "bench/runner/json_text.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto json = famc::ParseJsonText(famc::fuzz::Text(data, size), "fuzz.json");
  if (json.ok()) (void)famc::ParseConfig(*json, "fuzz.json");
  return 0;
}
