#include "codec/core/byte_io.h"

#include <bit>

namespace famc {

void ByteWriter::PutU16LE(uint16_t v) {
  PutU8(static_cast<uint8_t>(v));
  PutU8(static_cast<uint8_t>(v >> 8));
}
void ByteWriter::PutU32LE(uint32_t v) {
  for (int i = 0; i < 4; ++i) PutU8(static_cast<uint8_t>(v >> (8 * i)));
}
void ByteWriter::PutU64LE(uint64_t v) {
  for (int i = 0; i < 8; ++i) PutU8(static_cast<uint8_t>(v >> (8 * i)));
}
void ByteWriter::PutU32BE(uint32_t v) {
  for (int i = 3; i >= 0; --i) PutU8(static_cast<uint8_t>(v >> (8 * i)));
}
void ByteWriter::PutF32LE(float v) { PutU32LE(std::bit_cast<uint32_t>(v)); }
void ByteWriter::PutF32BE(float v) { PutU32BE(std::bit_cast<uint32_t>(v)); }
void ByteWriter::PutF64LE(double v) { PutU64LE(std::bit_cast<uint64_t>(v)); }

void ByteWriter::PutVarint(uint64_t v) {
  while (v >= 0x80) {
    PutU8(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  PutU8(static_cast<uint8_t>(v));
}
void ByteWriter::PutSignedVarint(int64_t v) {
  PutVarint((static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63));
}
void ByteWriter::PutString(const std::string& s) {
  PutVarint(s.size());
  bytes_.insert(bytes_.end(), s.begin(), s.end());
}

Status ByteReader::Error(const std::string& what) const {
  return CorruptStreamError(name_ + ": at byte " + std::to_string(pos_) + ": " + what);
}

Status ByteReader::Need(size_t n) const {
  if (n > remaining()) {
    return Error("truncated: need " + std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left");
  }
  return Status::Ok();
}

Status ByteReader::GetU8(uint8_t* v) {
  RETURN_IF_ERROR(Need(1));
  *v = data_[pos_++];
  return Status::Ok();
}
Status ByteReader::GetU16LE(uint16_t* v) {
  RETURN_IF_ERROR(Need(2));
  *v = static_cast<uint16_t>(data_[pos_] | (data_[pos_ + 1] << 8));
  pos_ += 2;
  return Status::Ok();
}
Status ByteReader::GetU32LE(uint32_t* v) {
  RETURN_IF_ERROR(Need(4));
  uint32_t r = 0;
  for (int i = 0; i < 4; ++i) r |= static_cast<uint32_t>(data_[pos_ + i]) << (8 * i);
  *v = r;
  pos_ += 4;
  return Status::Ok();
}
Status ByteReader::GetU64LE(uint64_t* v) {
  RETURN_IF_ERROR(Need(8));
  uint64_t r = 0;
  for (int i = 0; i < 8; ++i) r |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
  *v = r;
  pos_ += 8;
  return Status::Ok();
}
Status ByteReader::GetI32LE(int32_t* v) {
  uint32_t u;
  RETURN_IF_ERROR(GetU32LE(&u));
  *v = static_cast<int32_t>(u);
  return Status::Ok();
}
Status ByteReader::GetU32BE(uint32_t* v) {
  RETURN_IF_ERROR(Need(4));
  uint32_t r = 0;
  for (int i = 0; i < 4; ++i) r = (r << 8) | data_[pos_ + i];
  *v = r;
  pos_ += 4;
  return Status::Ok();
}
Status ByteReader::GetI32BE(int32_t* v) {
  uint32_t u;
  RETURN_IF_ERROR(GetU32BE(&u));
  *v = static_cast<int32_t>(u);
  return Status::Ok();
}
Status ByteReader::GetF32LE(float* v) {
  uint32_t u;
  RETURN_IF_ERROR(GetU32LE(&u));
  *v = std::bit_cast<float>(u);
  return Status::Ok();
}
Status ByteReader::GetF32BE(float* v) {
  uint32_t u;
  RETURN_IF_ERROR(GetU32BE(&u));
  *v = std::bit_cast<float>(u);
  return Status::Ok();
}
Status ByteReader::GetF64LE(double* v) {
  uint64_t u;
  RETURN_IF_ERROR(GetU64LE(&u));
  *v = std::bit_cast<double>(u);
  return Status::Ok();
}

Status ByteReader::GetVarint(uint64_t* v) {
  uint64_t r = 0;
  for (int i = 0; i < 10; ++i) {
    uint8_t b;
    RETURN_IF_ERROR(GetU8(&b));
    if (i == 9 && b > 1) return Error("varint overflows 64 bits");
    r |= static_cast<uint64_t>(b & 0x7f) << (7 * i);
    if ((b & 0x80) == 0) {
      *v = r;
      return Status::Ok();
    }
  }
  return Error("varint longer than 10 bytes");
}

Status ByteReader::GetSignedVarint(int64_t* v) {
  uint64_t u;
  RETURN_IF_ERROR(GetVarint(&u));
  *v = static_cast<int64_t>((u >> 1) ^ (~(u & 1) + 1));
  return Status::Ok();
}

Status ByteReader::GetString(std::string* s, size_t max_length) {
  uint64_t n;
  RETURN_IF_ERROR(GetVarint(&n));
  if (n > max_length) return Error("string length " + std::to_string(n) + " exceeds " + std::to_string(max_length));
  RETURN_IF_ERROR(Need(static_cast<size_t>(n)));
  s->assign(reinterpret_cast<const char*>(data_.data() + pos_), static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return Status::Ok();
}

Status ByteReader::GetSpan(size_t n, std::span<const uint8_t>* out) {
  RETURN_IF_ERROR(Need(n));
  *out = data_.subspan(pos_, n);
  pos_ += n;
  return Status::Ok();
}

Status ByteReader::Skip(size_t n) {
  RETURN_IF_ERROR(Need(n));
  pos_ += n;
  return Status::Ok();
}

}  // namespace famc
