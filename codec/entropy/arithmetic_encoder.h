// Adaptive binary arithmetic encoder (DESIGN.md §6): a 32-bit binary range
// coder with context-coded bins, bypass bins and termination. The engine and
// the probability model are described in arithmetic_shared.h; the matching
// decoder is arithmetic_decoder.h.
//
// Usage:
//   ArithmeticEncoder enc;
//   ContextSet ctx(8);
//   enc.EncodeBin(ctx[i], bin);        // adapts ctx[i]
//   enc.EncodeBypass(bit);             // exactly 1 bit of rate
//   std::vector<uint8_t> bytes = enc.Finish();
// An encoder that coded nothing yields an empty vector. The hot path is
// inline; a bin costs a multiply, a compare and (every ~8 bits of output) a
// byte store.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/entropy/arithmetic_shared.h"

namespace famc {

class ArithmeticEncoder {
 public:
  ArithmeticEncoder() = default;
  // `expected_bytes` pre-reserves the output buffer (a hint, not a limit).
  explicit ArithmeticEncoder(size_t expected_bytes) { out_.reserve(expected_bytes); }

  // Codes `bin` with the probability of `ctx`, then adapts `ctx`.
  void EncodeBin(ContextModel& ctx, bool bin) {
    const uint32_t bound = static_cast<uint32_t>((uint64_t{range_} * ctx.p1()) >> kProbBits);
    if (bin) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    ctx.Update(bin);
    Renormalize();
  }

  // Codes an equiprobable bin (no context).
  void EncodeBypass(bool bin) {
    range_ >>= 1;
    low_ += range_ & (0u - static_cast<uint32_t>(bin));  // branch-free: bins are random
    Renormalize();
  }

  // Codes the n low bits of `value` as bypass bins, most significant first.
  // Precondition: 0 <= n <= 32. Same stream as n calls of EncodeBypass.
  void EncodeBypassBits(uint32_t value, int n) {
    for (int i = n - 1; i >= 0; --i) EncodeBypass((value >> i) & 1u);
  }

  // Terminates the stream: writes one byte (plus any carry into the bytes
  // before it) such that the decoder, which reads zeros past the end,
  // decodes every bin coded so far; nothing when no bin was coded. Returns
  // the bytes and resets the encoder to its initial state (ready for a new,
  // independent stream).
  [[nodiscard]] std::vector<uint8_t> Finish();

  // Bytes written so far. Finish() adds 1 (0 when no bin was coded); the
  // exact coded rate is Finish().size().
  size_t bytes_written() const { return out_.size(); }

 private:
  void Renormalize() {
    while (range_ < kRangeTop) {
      ShiftByte();
      range_ <<= 8;
    }
  }
  // Moves the top byte of the 32-bit window of `low_` to the output.
  void ShiftByte() {
    if (low_ >> 32) PropagateCarry();
    out_.push_back(static_cast<uint8_t>(low_ >> 24));
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  // Adds the carry bit (bit 32 of low_) into the bytes already written.
  void PropagateCarry();

  std::vector<uint8_t> out_;
  // Bits 0..31: the window of the interval's lower end; bit 32: a carry not
  // yet added to out_. low_ + range_ <= 2^33 at all times.
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
};

}  // namespace famc
