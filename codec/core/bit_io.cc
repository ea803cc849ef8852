#include "codec/core/bit_io.h"

#include <cassert>

namespace famc {

void BitWriter::PutBits(uint64_t value, int n) {
  assert(n >= 0 && n <= 64);
  // Feed at most 8 bits at a time so `pending_` (< 8 bits) never overflows.
  while (n > 0) {
    const int take = n < 8 ? n : 8;
    n -= take;
    const uint32_t chunk = static_cast<uint32_t>(value >> n) & ((1u << take) - 1);
    pending_ = (pending_ << take) | chunk;
    pending_bits_ += take;
    if (pending_bits_ >= 8) {
      pending_bits_ -= 8;
      bytes_.push_back(static_cast<uint8_t>(pending_ >> pending_bits_));
      pending_ &= (1u << pending_bits_) - 1;
    }
  }
}

void BitWriter::Flush() {
  if (pending_bits_ == 0) return;
  bytes_.push_back(static_cast<uint8_t>(pending_ << (8 - pending_bits_)));
  pending_ = 0;
  pending_bits_ = 0;
}

// Take() flushes so a caller cannot lose the last partial byte.
std::vector<uint8_t> BitWriter::Take() {
  Flush();
  std::vector<uint8_t> out = std::move(bytes_);
  bytes_.clear();
  return out;
}

Status BitReader::Error(const std::string& what) const {
  return CorruptStreamError(name_ + ": at bit " + std::to_string(bit_pos_) + " (byte " + std::to_string(bit_pos_ / 8) +
                            "): " + what);
}

Status BitReader::GetBits(int n, uint64_t* value) {
  if (n < 0 || n > 64) {
    return InvalidArgumentError(name_ + ": GetBits: n = " + std::to_string(n) + " outside 0..64");
  }
  if (static_cast<size_t>(n) > bits_left()) {
    return Error("truncated: need " + std::to_string(n) + " bits, " + std::to_string(bits_left()) + " left");
  }
  // Byte-wise gather: the bound was checked once above, so the loop only
  // touches bytes inside the span, and the position moves only on success.
  uint64_t v = 0;
  size_t pos = bit_pos_;
  int todo = n;
  while (todo > 0) {
    const int offset = static_cast<int>(pos & 7);
    const int avail = 8 - offset;
    const int take = todo < avail ? todo : avail;
    const uint32_t byte = data_[pos >> 3];
    const uint32_t bits = (byte >> (avail - take)) & ((1u << take) - 1);
    // Shift in two steps: `v << 8` is fine for 64-bit v, a shift by 64 is not.
    v = (v << (take - 1) << 1) | bits;
    pos += static_cast<size_t>(take);
    todo -= take;
  }
  bit_pos_ = pos;
  *value = v;
  return Status::Ok();
}

Status BitReader::GetBits(int n, uint32_t* value) {
  if (n > 32) {
    return InvalidArgumentError(name_ + ": GetBits: n = " + std::to_string(n) + " outside 0..32 for a 32-bit value");
  }
  uint64_t v = 0;
  RETURN_IF_ERROR(GetBits(n, &v));
  *value = static_cast<uint32_t>(v);
  return Status::Ok();
}

Status BitReader::GetBit(bool* bit) {
  uint64_t v = 0;
  RETURN_IF_ERROR(GetBits(1, &v));
  *bit = v != 0;
  return Status::Ok();
}

}  // namespace famc
