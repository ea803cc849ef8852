#include "codec/signal/residual_quantizer.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace famc {
namespace {

Status CheckBits(const char* what, int bits) {
  if (bits < kMinQuantBits || bits > kMaxQuantBits) {
    return InvalidArgumentError(std::string(what) + ": bits " + std::to_string(bits) + " outside [" +
                                std::to_string(kMinQuantBits) + ", " + std::to_string(kMaxQuantBits) + "]");
  }
  return Status::Ok();
}

Status NotFinite(const char* what, size_t i) {
  return InvalidArgumentError(std::string(what) + ": value " + std::to_string(i) + " is not finite");
}

}  // namespace

FamcDctQuantizer::FamcDctQuantizer(double max_abs, int bits)
    : max_abs_(max_abs), bits_(bits), levels_((int32_t{1} << bits) - 1) {
  // A zero range keeps scale 0 so every value maps to level 0 (reference:
  // delta = 1 on an all-zero spectrum, the same levels).
  if (max_abs > 0) {
    scale_ = levels_ / max_abs;
    step_ = max_abs / levels_;
  }
}

// Fit scans every value once: it is the API boundary where a NaN residual
// (a broken upstream stage) must become an error, not a silent level 0.
StatusOr<FamcDctQuantizer> FamcDctQuantizer::Fit(StridedValues values, int bits) {
  RETURN_IF_ERROR(CheckBits("FAMC DCT quantizer", bits));
  double max_abs = 0;
  for (size_t i = 0; i < values.count; ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) return NotFinite("FAMC DCT quantizer", i);
    max_abs = std::max(max_abs, std::abs(v));
  }
  return FamcDctQuantizer(max_abs, bits);
}

StatusOr<FamcDctQuantizer> FamcDctQuantizer::FromParameters(double max_abs, int bits) {
  RETURN_IF_ERROR(CheckBits("FAMC DCT quantizer", bits));
  if (!std::isfinite(max_abs) || max_abs < 0) {
    return InvalidArgumentError("FAMC DCT quantizer: max |c| " + std::to_string(max_abs) +
                                " is not a finite value >= 0");
  }
  return FamcDctQuantizer(max_abs, bits);
}

FamcLiftQuantizer::FamcLiftQuantizer(double min, double max, int bits)
    : min_(min), max_(max), bits_(bits), levels_((int32_t{1} << bits) - 1) {
  // max == min keeps scale and step 0: level 0 reconstructs to min exactly,
  // where the reference's delta = 1 would give the same level.
  if (max > min) {
    scale_ = levels_ / (max - min);
    step_ = (max - min) / levels_;
  }
}

StatusOr<FamcLiftQuantizer> FamcLiftQuantizer::Fit(StridedValues values, int bits) {
  RETURN_IF_ERROR(CheckBits("FAMC Lift quantizer", bits));
  double lo = 0, hi = 0;
  for (size_t i = 0; i < values.count; ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) return NotFinite("FAMC Lift quantizer", i);
    if (i == 0 || v < lo) lo = v;
    if (i == 0 || v > hi) hi = v;
  }
  return FamcLiftQuantizer(lo, hi, bits);
}

StatusOr<FamcLiftQuantizer> FamcLiftQuantizer::FitZeroOnGrid(StridedValues values, int bits) {
  ASSIGN_OR_RETURN(const FamcLiftQuantizer plain, Fit(values, bits));
  const double lo = plain.min(), hi = plain.max();
  const int32_t levels = plain.max_level();
  if (levels < 2 || !(lo < 0 && hi > 0)) return plain;
  const double step = (hi - lo) / (levels - 1);
  const double start = std::floor(lo / step) * step;
  const double end = start + levels * step;
  // Rounding could leave the end a hair below hi; the plain fit is then
  // the safe choice (it never happens for ranges of sane magnitude).
  if (!(start <= lo && end >= hi) || !std::isfinite(end)) return plain;
  return FamcLiftQuantizer(start, end, bits);
}

StatusOr<FamcLiftQuantizer> FamcLiftQuantizer::FromParameters(double min, double max, int bits) {
  RETURN_IF_ERROR(CheckBits("FAMC Lift quantizer", bits));
  if (!std::isfinite(min) || !std::isfinite(max) || min > max) {
    return InvalidArgumentError("FAMC Lift quantizer: range [" + std::to_string(min) + ", " + std::to_string(max) +
                                "] is not finite with min <= max");
  }
  // (max - min) must be finite too, or the step would be infinite.
  if (!std::isfinite(max - min)) {
    return InvalidArgumentError("FAMC Lift quantizer: range width overflows");
  }
  return FamcLiftQuantizer(min, max, bits);
}

Status DeadZoneParams::Validate() const {
  if (!std::isfinite(step) || !(step > 0)) {
    return InvalidArgumentError("dead-zone quantizer: step " + std::to_string(step) + " must be finite and > 0");
  }
  if (!(dead_zone >= 0.5 && dead_zone <= 16)) {
    return InvalidArgumentError("dead-zone quantizer: dead_zone " + std::to_string(dead_zone) + " outside [0.5, 16]");
  }
  if (!(reconstruction >= 0 && reconstruction <= 1)) {
    return InvalidArgumentError("dead-zone quantizer: reconstruction " + std::to_string(reconstruction) +
                                " outside [0, 1]");
  }
  // A subnormal step would make 1/step infinite and every level saturate.
  if (!std::isfinite(1.0 / step)) {
    return InvalidArgumentError("dead-zone quantizer: step " + std::to_string(step) +
                                " is too small (1/step overflows)");
  }
  return Status::Ok();
}

StatusOr<DeadZoneQuantizer> DeadZoneQuantizer::Create(const DeadZoneParams& params) {
  RETURN_IF_ERROR(params.Validate());
  return DeadZoneQuantizer(params);
}

}  // namespace famc
