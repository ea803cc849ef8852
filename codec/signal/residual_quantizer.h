// The scalar quantizers of the residual coders, one piece of code for every
// coder that needs them (STYLE.md "What to avoid": no copy-and-tweak).
//
//   FamcDctQuantizer   the `dct` coder's (DESIGN.md §5 table, ref
//                      DCTEncoder::Quantize): one step per component over all
//                      vertices and frequencies, q = round(c·(2^bits-1)/max|c|),
//                      max|c| sent in the stream.
//   FamcLiftQuantizer  the `lift` coder's (ref LiftCodec::Quantize): uniform to
//                      `bits` over the component's range [min, max],
//                      q = round((x-min)/(max-min)·(2^bits-1)), min and max sent.
//   DeadZoneQuantizer  uniform with a dead zone, one per subband in `lift-opt`
//                      (DESIGN.md §5.2), step chosen by the bit allocation.
//
// round() is to nearest, halves away from zero, as in the reference. Every
// quantizer has inline QuantizeValue / DequantizeValue for the coders' loops
// (precondition: a finite input; out-of-range inputs saturate, they never
// overflow) and the checked batch functions QuantizeAll / DequantizeAll
// below, which reject NaN and infinities with an InvalidArgument naming the
// value's index. The encoder and decoder must build the quantizer from the
// same parameters: the decoder calls FromParameters with exactly the values
// the encoder's quantizer reports (if the stream stores them with less
// precision, say as float32, the encoder must round them first and use
// FromParameters too).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/signal/signal_block.h"

namespace famc {

// A read-only view of count doubles at data[0], data[stride], ... (one
// component of an interleaved block, or a plain array with stride 1).
struct StridedValues {
  const double* data = nullptr;
  size_t count = 0;
  size_t stride = 1;
  double operator[](size_t i) const { return data[i * stride]; }
};

inline StridedValues AllValues(std::span<const double> v) { return {v.data(), v.size(), 1}; }
// Component j (0 = x, 1 = y, 2 = z) of an N x 3V block (row f = frame f as
// x0 y0 z0 x1 ...): every third value, N·V of them. Precondition: block.cols()
// is a multiple of 3 and 0 <= component < 3.
inline StridedValues ComponentValues(const SignalBlock& block, int component) {
  return {block.data() + component, static_cast<size_t>(block.size()) / 3, 3};
}

// Bits per value accepted by the FAMC quantizers: 2^bits - 1 levels must fit
// an int32.
inline constexpr int kMinQuantBits = 1;
inline constexpr int kMaxQuantBits = 30;

namespace quantizer_internal {
// Round half away from zero, saturated to [lo, hi] (inputs must not be NaN).
inline int32_t RoundClamp(double v, double lo, double hi) {
  const double r = std::round(v);
  return static_cast<int32_t>(r < lo ? lo : (r > hi ? hi : r));
}
}  // namespace quantizer_internal

// FAMC DCT: symmetric uniform quantizer with 2^(bits+1) - 1 levels
// q in [-(2^bits-1), 2^bits-1], step = max_abs / (2^bits - 1).
class FamcDctQuantizer {
 public:
  // Encoder side: max_abs = max |values| (0 for no values). Fails on bits
  // outside [kMinQuantBits, kMaxQuantBits] or a non-finite value.
  static StatusOr<FamcDctQuantizer> Fit(StridedValues values, int bits);
  // Decoder side, from the transmitted parameters. max_abs finite, >= 0.
  static StatusOr<FamcDctQuantizer> FromParameters(double max_abs, int bits);

  double max_abs() const { return max_abs_; }
  int bits() const { return bits_; }
  // Reconstruction step (units of the coefficients); 0 when max_abs == 0,
  // in which case every value quantizes to 0 and reconstructs to 0.
  double step() const { return step_; }
  int32_t max_level() const { return levels_; }

  int32_t QuantizeValue(double c) const { return quantizer_internal::RoundClamp(c * scale_, -levels_, levels_); }
  double DequantizeValue(int32_t q) const { return q * step_; }

 private:
  FamcDctQuantizer(double max_abs, int bits);
  double max_abs_ = 0;
  int bits_ = 0;
  int32_t levels_ = 0;  // 2^bits - 1
  double scale_ = 0;    // levels / max_abs, or 0
  double step_ = 0;     // max_abs / levels
};

// FAMC Lift: uniform quantizer to q in [0, 2^bits-1] over [min, max],
// step = (max - min) / (2^bits - 1); reconstruction min + q·step. When
// max == min every value quantizes to 0 and reconstructs to min exactly (the
// reference's delta = 1 guard gives the same).
class FamcLiftQuantizer {
 public:
  // Encoder side: min and max of `values` (an empty view gives [0, 0]).
  static StatusOr<FamcLiftQuantizer> Fit(StridedValues values, int bits);
  // Encoder side, zero on the level grid: when the values straddle 0 and
  // bits >= 2, step = (max - min) / (2^bits - 2) and the range starts at
  // floor(min / step)·step, so [min, max] stays covered (one level spare)
  // and 0 is a reconstruction level. With the plain Fit, 0 falls anywhere
  // between two levels: near-zero residuals (most of a skinning residual)
  // then flip between them from frame to frame, and the lifting turns that
  // into detail coefficients of ±1 everywhere (measured: Chicken qCoord 5
  // cost 2.8x its qCoord 4). The stream is the same format (min, max).
  static StatusOr<FamcLiftQuantizer> FitZeroOnGrid(StridedValues values, int bits);
  // Decoder side: finite min <= max.
  static StatusOr<FamcLiftQuantizer> FromParameters(double min, double max, int bits);

  double min() const { return min_; }
  double max() const { return max_; }
  int bits() const { return bits_; }
  double step() const { return step_; }  // 0 when max == min
  int32_t max_level() const { return levels_; }

  int32_t QuantizeValue(double x) const { return quantizer_internal::RoundClamp((x - min_) * scale_, 0, levels_); }
  double DequantizeValue(int32_t q) const { return min_ + q * step_; }

 private:
  FamcLiftQuantizer(double min, double max, int bits);
  double min_ = 0, max_ = 0;
  int bits_ = 0;
  int32_t levels_ = 0;
  double scale_ = 0;
  double step_ = 0;
};

// Uniform scalar quantizer with a dead zone (lift-opt, DESIGN.md §5.2),
// with step Δ, zero-bin half-width z·Δ and reconstruction offset g:
//   q = 0                                   if |x| <  z·Δ
//   q = sign(x)·(floor(|x|/Δ - z) + 1)      otherwise
//   x̂ = sign(q)·(z + |q| - 1 + g)·Δ        (0 for q = 0)
// Bin q >= 1 is [z + q - 1, z + q)·Δ and x̂ sits at fraction g of it.
// z = 0.5, g = 0.5: plain uniform rounding, x̂ = q·Δ, |x - x̂| <= Δ/2.
// z = 1, g = 0.5: the classic dead zone (zero bin twice as wide, JPEG 2000).
// Peak error: z·Δ in the zero bin, max(g, 1-g)·Δ elsewhere.
struct DeadZoneParams {
  double step = 1.0;            // Δ, in the signal's units; finite, > 0
  double dead_zone = 1.0;       // z, zero-bin half-width in steps; [0.5, 16]
  double reconstruction = 0.5;  // g, position of x̂ inside its bin, in bins; [0, 1]
  Status Validate() const;
};

class DeadZoneQuantizer {
 public:
  static StatusOr<DeadZoneQuantizer> Create(const DeadZoneParams& params);
  const DeadZoneParams& params() const { return p_; }
  double step() const { return p_.step; }
  int32_t max_level() const { return std::numeric_limits<int32_t>::max(); }

  int32_t QuantizeValue(double x) const {
    const double a = std::abs(x) * inv_step_;
    // floor(y) + 1 with y = a - z >= 0, saturating at 2^31 - 1: y capped at
    // 2^31 - 2 first (a NaN y takes the cap), then the truncating conversion
    // is that floor. Without branches (selects): the coders' loops meet
    // zero-bin and coded values in no predictable order.
    const double y = a - p_.dead_zone;
    const double capped = y < kMaxMagnitude - 1.0 ? y : kMaxMagnitude - 1.0;
    const int32_t mag = a >= p_.dead_zone ? static_cast<int32_t>(capped) + 1 : 0;
    return x < 0 ? -mag : mag;
  }
  double DequantizeValue(int32_t q) const {
    if (q == 0) return 0.0;
    const double mag = (p_.dead_zone + (std::abs(static_cast<double>(q)) - 1.0) + p_.reconstruction) * p_.step;
    return q < 0 ? -mag : mag;
  }

 private:
  static constexpr double kMaxMagnitude = 2147483647.0;
  explicit DeadZoneQuantizer(const DeadZoneParams& p) : p_(p), inv_step_(1.0 / p.step) {}
  DeadZoneParams p_;
  double inv_step_ = 1.0;
};

// Checked batch quantization with any of the quantizers above: out[i] =
// q.QuantizeValue(values[i]). InvalidArgument (naming the index) for a NaN or
// infinite value, a level of magnitude 2^31 - 1 (a dead-zone value that
// saturated), or out.size() != values.count.
template <typename Quantizer>
Status QuantizeAll(const Quantizer& q, StridedValues values, std::span<int32_t> out);
// out[i] = q.DequantizeValue(levels[i]); InvalidArgument on a size mismatch.
template <typename Quantizer>
Status DequantizeAll(const Quantizer& q, std::span<const int32_t> levels, std::span<double> out);

// ---------------------------------------------------------------------------
// Implementation of the templates.

template <typename Quantizer>
Status QuantizeAll(const Quantizer& q, StridedValues values, std::span<int32_t> out) {
  if (out.size() != values.count) {
    return InvalidArgumentError("quantize: " + std::to_string(values.count) + " values but " +
                                std::to_string(out.size()) + " outputs");
  }
  for (size_t i = 0; i < values.count; ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) {
      return InvalidArgumentError("quantize: value " + std::to_string(i) + " is not finite");
    }
    out[i] = q.QuantizeValue(v);
    // Only the dead-zone quantizer can saturate (the FAMC ones clamp to
    // their own range by design, max_level() <= 2^30 - 1).
    if (out[i] == std::numeric_limits<int32_t>::max() || out[i] == -std::numeric_limits<int32_t>::max()) {
      return InvalidArgumentError("quantize: value " + std::to_string(i) + " (" + std::to_string(v) +
                                  ") reaches the largest int32 level");
    }
  }
  return Status::Ok();
}

template <typename Quantizer>
Status DequantizeAll(const Quantizer& q, std::span<const int32_t> levels, std::span<double> out) {
  if (out.size() != levels.size()) {
    return InvalidArgumentError("dequantize: " + std::to_string(levels.size()) + " levels but " +
                                std::to_string(out.size()) + " outputs");
  }
  for (size_t i = 0; i < levels.size(); ++i) out[i] = q.DequantizeValue(levels[i]);
  return Status::Ok();
}

}  // namespace famc
