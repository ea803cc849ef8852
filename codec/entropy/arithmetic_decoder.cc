#include "codec/entropy/arithmetic_decoder.h"

#include <utility>

namespace famc {

ArithmeticDecoder::ArithmeticDecoder(std::span<const uint8_t> data, std::string name)
    : data_(data), name_(std::move(name)) {
  // The encoder's first 4 bytes (or zeros past the end) fill the window.
  for (size_t i = 0; i < kDecoderLookaheadBytes; ++i) code_ = (code_ << 8) | NextByte();
  // The encoder starts with range 2^32 - 1, so a window of 0xFFFFFFFF is
  // impossible; Renormalize() checks the same invariant later on.
  impossible_ = code_ >= range_;
}

Status CheckCodedCount(int64_t count, size_t bytes, const std::string& where, const std::string& what) {
  if (count <= MaxBinsInStream(bytes)) return Status::Ok();
  return CorruptStreamError(where + ": " + std::to_string(count) + " " + what +
                            " cannot fit in an arithmetic stream of " + std::to_string(bytes) + " bytes");
}

void ArithmeticDecoder::ReportCorrupt(const char* what) {
  if (corrupt_what_ == nullptr) corrupt_what_ = what;
}

Status ArithmeticDecoder::Finish() const {
  const char* what = nullptr;
  std::string detail;
  if (corrupt_what_ != nullptr) {
    what = corrupt_what_;
  } else if (impossible_ || code_ >= range_) {
    what = "impossible coder state (corrupt bytes)";
  } else if (overrun()) {
    what = "read past the end (truncated stream, or more bins decoded than coded)";
    detail = ", " + std::to_string(virtual_bytes_) + " bytes past the end";
  } else if (virtual_bytes_ < ExpectedVirtualBytes()) {
    what = "stream not fully consumed (trailing bytes, or fewer bins decoded than coded)";
  }
  if (what == nullptr) return Status::Ok();
  return CorruptStreamError(name_ + ": arithmetic stream: " + what + " (byte " + std::to_string(pos_) + " of " +
                            std::to_string(data_.size()) + detail + ")");
}

}  // namespace famc
