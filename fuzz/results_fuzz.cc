// Target `results`: a results file (bench/runner/results.h), as `check`,
// `merge`, `compare` and `sweep --resume` read it.
#include <cstddef>
#include <cstdint>

#include "bench/runner/json_text.h"
#include "bench/runner/results.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto json = famc::ParseJsonText(famc::fuzz::Text(data, size), "fuzz.json");
  if (json.ok()) (void)famc::ResultsFileFromJson(*json, "fuzz.json");
  return 0;
}
