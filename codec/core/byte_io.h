// Byte-level readers and writers that check every bound.
//
// ByteWriter appends to a growable buffer. ByteReader reads from a borrowed
// span and returns a Status on every read that would pass its end: hostile
// input can make it fail, never overrun. `name` (a file or chunk name) is put
// in front of every error so the user learns where the bytes came from.
//
// Little-endian is the famc container's byte order (DESIGN.md §9); the
// big-endian getters serve MDD (DESIGN.md §3).
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

class ByteWriter {
 public:
  void PutU8(uint8_t v) { bytes_.push_back(v); }
  void PutU16LE(uint16_t v);
  void PutU32LE(uint32_t v);
  void PutU64LE(uint64_t v);
  void PutI32LE(int32_t v) { PutU32LE(static_cast<uint32_t>(v)); }
  void PutU32BE(uint32_t v);
  void PutI32BE(int32_t v) { PutU32BE(static_cast<uint32_t>(v)); }
  void PutF32LE(float v);
  void PutF32BE(float v);
  void PutF64LE(double v);
  // Unsigned LEB128 varint (7 bits per byte, low first): at most 10 bytes.
  void PutVarint(uint64_t v);
  // Zig-zag signed varint.
  void PutSignedVarint(int64_t v);
  void PutBytes(std::span<const uint8_t> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  // A varint length followed by the bytes.
  void PutString(const std::string& s);

  size_t size() const { return bytes_.size(); }
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<uint8_t> bytes_;
};

class ByteReader {
 public:
  ByteReader(std::span<const uint8_t> data, std::string name) : data_(data), name_(std::move(name)) {}

  size_t position() const { return pos_; }
  size_t size() const { return data_.size(); }
  size_t remaining() const { return data_.size() - pos_; }
  bool AtEnd() const { return pos_ == data_.size(); }
  const std::string& name() const { return name_; }

  Status GetU8(uint8_t* v);
  Status GetU16LE(uint16_t* v);
  Status GetU32LE(uint32_t* v);
  Status GetU64LE(uint64_t* v);
  Status GetI32LE(int32_t* v);
  Status GetU32BE(uint32_t* v);
  Status GetI32BE(int32_t* v);
  Status GetF32LE(float* v);
  Status GetF32BE(float* v);
  Status GetF64LE(double* v);
  // Fails on more than 10 bytes or a value that overflows 64 bits.
  Status GetVarint(uint64_t* v);
  Status GetSignedVarint(int64_t* v);
  // Reads a string written by PutString; fails if its length exceeds
  // `max_length` or the bytes left.
  Status GetString(std::string* s, size_t max_length = 1 << 16);
  // A view of the next n bytes (fails if fewer remain).
  Status GetSpan(size_t n, std::span<const uint8_t>* out);
  Status Skip(size_t n);

  // Error helper: "<name>: at byte <pos>: <what>".
  Status Error(const std::string& what) const;

 private:
  Status Need(size_t n) const;

  std::span<const uint8_t> data_;
  size_t pos_ = 0;
  std::string name_;
};

}  // namespace famc
