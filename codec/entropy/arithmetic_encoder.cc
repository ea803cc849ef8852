#include "codec/entropy/arithmetic_encoder.h"

#include <utility>

namespace famc {

void ArithmeticEncoder::PropagateCarry() {
  // The code value never reaches 2^(32 + 8 * bytes) (the initial range is
  // 2^32 - 1), so a carry always stops inside out_; the bound check only
  // keeps a broken invariant from writing out of bounds.
  for (size_t i = out_.size(); i-- > 0;) {
    if (++out_[i] != 0) break;
  }
  low_ &= 0xFFFFFFFFu;
}

std::vector<uint8_t> ArithmeticEncoder::Finish() {
  // A stream of no bins is empty (the untouched state is exact: every bin
  // shrinks the range).
  if (!(out_.empty() && low_ == 0 && range_ == 0xFFFFFFFFu)) {
    // Pick the value in [low, low + range) whose 32-bit window is a multiple
    // of 2^24 (one exists since range >= 2^24) and write its top byte. Always
    // one byte, even when a multiple of 2^32 would need none: the decoder
    // then knows it must end with exactly 3 bytes read past the end, which
    // catches a stream truncated by even one byte (costs ~0.2 byte/stream).
    low_ = (low_ + 0x00FFFFFFu) & ~uint64_t{0x00FFFFFFu};
    ShiftByte();
  }
  std::vector<uint8_t> bytes = std::move(out_);
  out_ = {};
  low_ = 0;
  range_ = 0xFFFFFFFFu;
  return bytes;
}

}  // namespace famc
