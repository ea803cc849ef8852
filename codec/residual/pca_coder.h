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

// How the payload codes its level arrays (pca_shared.h): `none` is the
// paper's layout (version 1), `levels` codes each array as the residual of
// its cheapest predictor (version 2; docs/motion.md, "The pca coder's
// level prediction").
enum class PcaPrediction { kNone = 0, kLevels = 1 };

struct PcaOptions : RateTargetOptions {
  PcaPrediction prediction = PcaPrediction::kNone;
};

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
