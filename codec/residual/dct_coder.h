// The `dct` residual coder (DESIGN.md §5): orthonormal temporal DCT of the
// residuals, coefficients quantized at qDCT bits (dct_encoder.h,
// dct_decoder.h, layout in dct_shared.h).
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/residual/dct_shared.h"
#include "codec/residual/residual_coder.h"

namespace famc {

struct DctOptions {
  int qDCT = 8;                                     // bits of the DCT coefficient quantizer, [kMinDctBits, kMaxDctBits]
  Status Validate() const { return Status::Ok(); }  // no cross-field rule
};

// dct's matched qAT, clamp(qDCT + 8, 10, 13), and skinning-weight bits,
// clamp(qDCT + 7, 10, 12) (docs/rate_control.md).
int DctMatchedQat(int q_dct);
int DctMatchedQweights(int q_dct);

struct DctCoderSpec {
  using Options = DctOptions;
  static constexpr const char* kName = "dct";
  static constexpr const char* kSummary =
      "FAMC DCT: skinning motion model + orthonormal temporal DCT of the residuals at qDCT bits";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"qDCT", "5"}, {"clusters", "3"}}; }
};

}  // namespace famc
