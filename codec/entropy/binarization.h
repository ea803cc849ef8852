// Binarizations on top of the arithmetic coder (DESIGN.md §6): UEG-k for
// unsigned values and significance + UEG-k + sign for signed values, in the
// style of H.264 CABAC's coefficient levels and motion-vector differences.
// Encoder and decoder side by side (they must mirror each other bin by bin).
//
// UEG-k of an unsigned value v with cut-off c (UegConfig):
//   prefix: min(v, c) one-bins, then a zero-bin if v < c (truncated unary);
//           prefix bin i is context coded with prefix[min(i, prefix_contexts - 1)];
//   suffix (only when v >= c): Exp-Golomb of order k of u = v - c, in bypass:
//           while u >= 2^k { 1; u -= 2^k; k += 1 }  0  then k bits of u, MSB first.
// With a Rice split of b bits (UegConfig::rice_bits), the above codes v >> b
// and the b low bits of v follow in bypass, MSB first: the context-coded
// prefix then learns the shape of large-magnitude distributions (whose low
// bits are close to uniform) instead of saturating at the cut-off.
// Signed value s:
//   significance bin (s != 0) with its own context; if s != 0:
//   UEG-k of |s| - 1, then the sign in bypass (1 = negative).
// Every int32_t (INT32_MIN included) and every uint32_t is representable.
//
// Hostile input: the decoders do bounded work (the Exp-Golomb prefix is cut
// at the longest one a 32-bit value can need) and report impossible codes
// through ArithmeticDecoder::ReportCorrupt, returning 0; check
// ArithmeticDecoder::Finish() after the last value.
#pragma once

#include <array>
#include <cassert>
#include <cstdint>

#include "codec/core/status.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/arithmetic_shared.h"

namespace famc {

// Most distinct contexts a unary prefix can use.
inline constexpr uint32_t kMaxPrefixContexts = 16;
// Longest unary prefix (in bins).
inline constexpr uint32_t kMaxUegCutoff = 32;
// Largest Exp-Golomb order.
inline constexpr uint32_t kMaxUegOrder = 31;
// Largest Rice split.
inline constexpr uint32_t kMaxRiceBits = 31;

// Binarization parameters of one value stream. Encoder and decoder must use
// the same values (coders put them in the stream or freeze them).
struct UegConfig {
  // Exp-Golomb order of the bypass suffix [bits], 0..31.
  uint32_t k = 0;
  // Unary prefix length before the suffix starts [bins], 0..32 (0: pure EG-k).
  uint32_t cutoff = 12;
  // Distinct contexts over the prefix positions [contexts],
  // 1..kMaxPrefixContexts; prefix bin i uses context min(i, prefix_contexts - 1).
  uint32_t prefix_contexts = 6;
  // Low bits of the value sent in bypass after the UEG-k of value >> rice_bits
  // [bits], 0..kMaxRiceBits (0: plain UEG-k).
  uint32_t rice_bits = 0;

  // Names the bad field and its allowed range.
  Status Validate() const;
};

// The contexts of one value stream (one subband and coordinate, say).
// Value-initialized to P(1) = 1/2; coders keep one per context class, e.g.
// std::vector<ValueContexts>(levels * 3).
struct ValueContexts {
  ContextModel significance;                            // signed values only
  std::array<ContextModel, kMaxPrefixContexts> prefix;  // unary prefix bins
};

// ---- unsigned: UEG-k ----------------------------------------------------

// Precondition (both sides): cfg.Validate().ok(), checked by assert only
// (hot path): a coder validates a config read from a stream before use.
inline void EncodeUeg(ArithmeticEncoder& enc, ValueContexts& ctx, const UegConfig& cfg, uint32_t value) {
  assert(cfg.Validate().ok());
  const uint32_t low = value & ((uint32_t{1} << cfg.rice_bits) - 1u);
  value >>= cfg.rice_bits;
  const uint32_t last = cfg.prefix_contexts - 1;
  const uint32_t ones = value < cfg.cutoff ? value : cfg.cutoff;
  for (uint32_t i = 0; i < ones; ++i) enc.EncodeBin(ctx.prefix[i < last ? i : last], true);
  if (value < cfg.cutoff) {
    enc.EncodeBin(ctx.prefix[value < last ? value : last], false);
    enc.EncodeBypassBits(low, static_cast<int>(cfg.rice_bits));
    return;
  }
  uint64_t u = value - cfg.cutoff;
  uint32_t k = cfg.k;
  while (u >= (uint64_t{1} << k)) {
    enc.EncodeBypass(true);
    u -= uint64_t{1} << k;
    ++k;
  }
  enc.EncodeBypass(false);
  enc.EncodeBypassBits(static_cast<uint32_t>(u), static_cast<int>(k));  // k <= 32
  enc.EncodeBypassBits(low, static_cast<int>(cfg.rice_bits));
}

// The UEG-k part, without the Rice split's low bits.
inline uint32_t DecodeUegHigh(ArithmeticDecoder& dec, ValueContexts& ctx, const UegConfig& cfg) {
  const uint32_t last = cfg.prefix_contexts - 1;
  uint32_t i = 0;
  while (i < cfg.cutoff && dec.DecodeBin(ctx.prefix[i < last ? i : last])) ++i;
  if (i < cfg.cutoff) return i;
  uint64_t base = 0;
  uint32_t k = cfg.k;
  while (dec.DecodeBypass()) {
    base += uint64_t{1} << k;
    // A 32-bit value never needs a suffix of more than 32 bits.
    if (++k > 32) {
      dec.ReportCorrupt("UEG-k: Exp-Golomb prefix longer than any 32-bit value needs");
      return 0;
    }
  }
  const uint64_t v = uint64_t{cfg.cutoff} + base + dec.DecodeBypassBits(static_cast<int>(k));
  if (v > UINT32_MAX) {
    dec.ReportCorrupt("UEG-k: value does not fit in 32 bits");
    return 0;
  }
  return static_cast<uint32_t>(v);
}

inline uint32_t DecodeUeg(ArithmeticDecoder& dec, ValueContexts& ctx, const UegConfig& cfg) {
  assert(cfg.Validate().ok());
  const uint64_t high = DecodeUegHigh(dec, ctx, cfg);
  const uint64_t v = (high << cfg.rice_bits) | dec.DecodeBypassBits(static_cast<int>(cfg.rice_bits));
  if (v > UINT32_MAX) {
    dec.ReportCorrupt("UEG-k: value does not fit in 32 bits");
    return 0;
  }
  return static_cast<uint32_t>(v);
}

// ---- signed: significance + UEG-k of |v| - 1 + sign -----------------------

inline void EncodeSigned(ArithmeticEncoder& enc, ValueContexts& ctx, const UegConfig& cfg, int32_t value) {
  enc.EncodeBin(ctx.significance, value != 0);
  if (value == 0) return;
  const uint32_t magnitude = value < 0 ? 0u - static_cast<uint32_t>(value) : static_cast<uint32_t>(value);
  EncodeUeg(enc, ctx, cfg, magnitude - 1);
  enc.EncodeBypass(value < 0);
}

inline int32_t DecodeSigned(ArithmeticDecoder& dec, ValueContexts& ctx, const UegConfig& cfg) {
  if (!dec.DecodeBin(ctx.significance)) return 0;
  const uint64_t magnitude = uint64_t{DecodeUeg(dec, ctx, cfg)} + 1;
  const bool negative = dec.DecodeBypass();
  // |INT32_MIN| = 2^31 is the only magnitude above INT32_MAX, and only negative.
  if (magnitude > (uint64_t{1} << 31) || (magnitude == (uint64_t{1} << 31) && !negative)) {
    dec.ReportCorrupt("signed value: magnitude does not fit in int32");
    return 0;
  }
  return static_cast<int32_t>(negative ? -static_cast<int64_t>(magnitude) : static_cast<int64_t>(magnitude));
}

}  // namespace famc
