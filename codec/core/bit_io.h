// Bit-level writer and reader, MSB-first.
//
// Bit order: the first bit written is the most significant bit of the first
// byte; PutBits(value, n) writes the n low bits of `value`, most significant
// first. So PutBits(0b101, 3) followed by Flush() gives the byte 0b1010'0000.
// Flush() pads the last partial byte with zero bits.
//
// BitReader reads from a borrowed span and checks every bound: a read that
// would pass the end returns a kCorruptStream Status naming the stream and the
// bit offset, and leaves the reader where it was. It never touches a byte
// outside the span. Used for the raw (not entropy-coded) fields of coders;
// the arithmetic coder (codec/entropy, DESIGN.md §6) has its own byte I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "codec/core/status.h"

namespace famc {

class BitWriter {
 public:
  // Appends the n low bits of `value`, MSB first. Precondition: 0 <= n <= 64
  // (bits of `value` above n are ignored).
  void PutBits(uint64_t value, int n);
  void PutBit(bool bit) { PutBits(bit ? 1u : 0u, 1); }

  // Pads with zero bits to a byte boundary (no-op when already aligned).
  void Flush();

  // Number of bits written so far (including bits not yet flushed).
  size_t bit_count() const { return bytes_.size() * 8 + pending_bits_; }

  // The bytes; Flush() first, else the last partial byte is missing.
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  // Flushes and moves the bytes out; the writer is empty afterwards.
  std::vector<uint8_t> Take();

 private:
  std::vector<uint8_t> bytes_;
  uint32_t pending_ = 0;  // the low pending_bits_ bits are not yet a byte
  int pending_bits_ = 0;  // 0..7
};

class BitReader {
 public:
  // `name` (a file or chunk name) starts every error message.
  BitReader(std::span<const uint8_t> data, std::string name) : data_(data), name_(std::move(name)) {}

  // Reads n bits (0 <= n <= 64), MSB first, into *value (as its low bits).
  // Past the end: kCorruptStream, *value and the position unchanged.
  // n outside 0..64: kInvalidArgument.
  Status GetBits(int n, uint64_t* value);
  // Same for n <= 32 into a 32-bit value.
  Status GetBits(int n, uint32_t* value);
  Status GetBit(bool* bit);

  // Skips to the next byte boundary (no-op when aligned).
  void AlignToByte() { bit_pos_ = (bit_pos_ + 7) & ~size_t{7}; }

  size_t bit_position() const { return bit_pos_; }
  size_t bits_left() const { return data_.size() * 8 - bit_pos_; }
  bool AtEnd() const { return bits_left() == 0; }

 private:
  Status Error(const std::string& what) const;

  std::span<const uint8_t> data_;
  size_t bit_pos_ = 0;  // <= 8 * data_.size() at all times
  std::string name_;
};

}  // namespace famc
