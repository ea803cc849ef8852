// Target `csv`: the two-column RD curves `famcbench bdrate` reads
// (bench/runner/curve.h), then the BD figures of the two curves by every
// method. The input holds the anchor's CSV, a line "#famc-test", the test's.
// The first byte picks the value kind (bit 0: error, else quality).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/runner/bdrate.h"
#include "bench/runner/curve.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto kind = (data[0] & 1) ? famc::ValueKind::kError : famc::ValueKind::kQuality;
  const std::string text = famc::fuzz::Text(data + 1, size - 1);
  const size_t split = text.find("#famc-test\n");
  auto anchor = famc::ParseRdCsv(text.substr(0, split), "anchor.csv", kind);
  if (split == std::string::npos || !anchor.ok()) return 0;
  auto test = famc::ParseRdCsv(text.substr(split + 11), "test.csv", kind);
  if (!test.ok()) return 0;
  for (auto method : {famc::BdMethod::kPchip, famc::BdMethod::kCubic, famc::BdMethod::kAkima}) {
    (void)famc::ComputeBdRate(*anchor, *test, kind, method);
  }
  return 0;
}
