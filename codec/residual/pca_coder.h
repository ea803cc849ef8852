// The `pca` residual coder (paper §3.1): per-cluster PCA of the residuals,
// RD-optimised to a rate target (pca_encoder.h, pca_decoder.h, layout in
// pca_shared.h; rate control in rate_target.h).
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/residual/rate_target.h"
#include "codec/residual/residual_coder.h"

namespace famc {

struct PcaOptions : RateTargetOptions {};

struct PcaCoderSpec {
  using Options = PcaOptions;
  static constexpr const char* kName = "pca";
  static constexpr const char* kSummary =
      "PCA-FAMC (paper §3.1): skinning motion model + per-cluster PCA of the residuals, RD-optimised to a rate target";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"target_bpvf", "40"}, {"clusters", "3"}}; }
};

}  // namespace famc
