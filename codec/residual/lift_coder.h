// The `lift` residual coder (DESIGN.md §5): residuals quantized to qCoord
// bits per component range, integer (4,2) lifting along time
// (lift_encoder.h, lift_decoder.h, layout in lift_shared.h).
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/residual/lift_shared.h"
#include "codec/residual/residual_coder.h"

namespace famc {

struct LiftOptions {
  int qCoord = 8;                                   // bits per quantized residual, [kMinLiftBits, kMaxLiftBits]
  Status Validate() const { return Status::Ok(); }  // no cross-field rule
};

// The matched qAT of lift: clamp(qCoord + 7, 12, 18) (docs/rate_control.md).
int LiftMatchedQat(int q_coord);

struct LiftCoderSpec {
  using Options = LiftOptions;
  static constexpr const char* kName = "lift";
  static constexpr const char* kSummary =
      "FAMC Lift: skinning motion model + residuals quantized to qCoord bits, integer (4,2) lifting";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"qCoord", "6"}, {"clusters", "3"}}; }
};

}  // namespace famc
