// Adaptive binary arithmetic decoder, the inverse of ArithmeticEncoder
// (arithmetic_encoder.h; engine and model in arithmetic_shared.h).
//
// Safety contract (DESIGN.md §9: never crash or hang on hostile input):
//   - the decoder never reads outside its span; past the end it feeds zero
//     bytes and counts them (virtual_bytes_read());
//   - every decode call does a bounded amount of work, whatever the bytes;
//   - errors are sticky, not thrown: bad bytes yield some bins, and Finish()
//     reports the stream as corrupt. Binarization code on top (UEG-k) records
//     its own errors with ReportCorrupt(). Callers that allocate or index
//     from a decoded value must still check that value's range themselves.
//
// Usage:
//   ArithmeticDecoder dec(bytes, "residual chunk");
//   bool b = dec.DecodeBin(ctx[i]);
//   ...
//   RETURN_IF_ERROR(dec.Finish());   // after the last bin
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/entropy/arithmetic_shared.h"

namespace famc {

// The most context-coded bins an arithmetic stream of `bytes` bytes can
// hold: a bin narrows the range at least to P(MPS) = 32697/32768 of itself
// (the model's saturation, arithmetic_shared.h), i.e. costs at least 0.00313
// bit, so a stream holds at most 2559 bins per byte (bypass bins cost a whole
// bit), plus what its 4-byte window and the 3 or 4 bytes past its end that
// the decoder may read hold. Sizes from a stream are claims (STYLE.md lesson
// 19): a decoder whose values take at least one bin each compares their
// count with this before it allocates anything for them.
inline constexpr int64_t kMaxBinsPerByte = 2600;
inline int64_t MaxBinsInStream(size_t bytes) { return (static_cast<int64_t>(bytes) + 8) * kMaxBinsPerByte; }

// OK when `count` values of at least one bin each can come from an arithmetic
// stream of `bytes` bytes; else kCorruptStream "<where>: <count> <what>
// cannot fit in an arithmetic stream of <bytes> bytes".
Status CheckCodedCount(int64_t count, size_t bytes, const std::string& where, const std::string& what);

class ArithmeticDecoder {
 public:
  // `name` (chunk or file) starts every error message. `data` is borrowed
  // and must outlive the decoder.
  ArithmeticDecoder(std::span<const uint8_t> data, std::string name);

  // Decodes a bin coded with EncodeBin(ctx, .) and adapts `ctx` the same way.
  bool DecodeBin(ContextModel& ctx) {
    const uint32_t bound = static_cast<uint32_t>((uint64_t{range_} * ctx.p1()) >> kProbBits);
    const bool bin = code_ < bound;
    if (bin) {
      range_ = bound;
    } else {
      code_ -= bound;
      range_ -= bound;
    }
    ctx.Update(bin);
    Renormalize();
    return bin;
  }

  // Decodes a bin coded with EncodeBypass.
  bool DecodeBypass() {
    range_ >>= 1;
    const bool bin = code_ >= range_;
    code_ -= bin ? range_ : 0u;
    Renormalize();
    return bin;
  }

  // Decodes n bypass bins (0 <= n <= 32), most significant first.
  uint32_t DecodeBypassBits(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 1) | (DecodeBypass() ? 1u : 0u);
    return v;
  }

  // Records that the stream is malformed (first message wins); Finish()
  // then fails with it. For the binarization layer and for coders that find
  // an out-of-range decoded value.
  void ReportCorrupt(const char* what);

  // Call after the last bin. kCorruptStream when: a decode step found an
  // impossible state or ReportCorrupt() was called; the decoder read past
  // the end by more than the termination allows (overrun(): truncated
  // stream, or more bins decoded than coded); or by less (trailing bytes,
  // or fewer bins decoded than coded). Message: "<name>: arithmetic stream:
  // <what> (byte <offset> of <size>...)".
  Status Finish() const;

  // True once the decoder has read more zero bytes past the end than a
  // correct stream leaves it with (3, or 4 for the empty stream; see
  // kDecoderLookaheadBytes): the stream is truncated or corrupt, or the
  // caller decoded more bins than were coded.
  bool overrun() const { return virtual_bytes_ > ExpectedVirtualBytes(); }
  // True when ReportCorrupt() was called or the state was impossible.
  bool corrupt() const { return corrupt_what_ != nullptr || impossible_ || code_ >= range_; }
  // Bytes of the span consumed so far, and zero bytes fed past its end.
  size_t bytes_read() const { return pos_; }
  size_t virtual_bytes_read() const { return virtual_bytes_; }

 private:
  void Renormalize() {
    while (range_ < kRangeTop) {
      // A valid stream keeps code_ < range_; hostile bytes can break it
      // (bits would then be lost by the shift). Checked here, off the
      // per-bin path, and reported by Finish().
      impossible_ |= code_ >= range_;
      code_ = (code_ << 8) | NextByte();
      range_ <<= 8;
    }
  }
  size_t ExpectedVirtualBytes() const { return data_.empty() ? kDecoderLookaheadBytes : kDecoderLookaheadBytes - 1; }
  uint32_t NextByte() {
    if (pos_ < data_.size()) return data_[pos_++];
    ++virtual_bytes_;
    return 0;
  }

  std::span<const uint8_t> data_;
  std::string name_;
  size_t pos_ = 0;
  size_t virtual_bytes_ = 0;
  // code_ = (value of the stream) - (encoder's low), over the 32-bit window;
  // code_ < range_ for every stream the encoder can write.
  uint32_t code_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  bool impossible_ = false;             // code_ >= range_ was seen
  const char* corrupt_what_ = nullptr;  // static string, first error only
};

}  // namespace famc
