// The `lift-opt` residual coder (paper §3.2): real (4,2) lifting with a
// model-based quantization step per subband for a rate target
// (lift_opt_encoder.h, lift_opt_decoder.h, layout in lift_opt_shared.h; the
// qAT search in rate_target.h, with lift-opt's preview: the probe's first
// pass is only planned, and coded only if the probe stands).
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/residual/rate_target.h"
#include "codec/residual/residual_coder.h"

namespace famc {

struct LiftOptOptions : RateTargetOptions {
  bool allocate = true;  // model-based step per subband; false: one common step (the ablation)
};

struct LiftOptCoderSpec {
  using Options = LiftOptOptions;
  static constexpr const char* kName = "lift-opt";
  static constexpr const char* kSummary =
      "optimized lifting (paper §3.2): skinning motion model + real (4,2) lifting, model-based step per subband for a "
      "rate target";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"target_bpvf", "40"}, {"clusters", "3"}}; }
};

}  // namespace famc
