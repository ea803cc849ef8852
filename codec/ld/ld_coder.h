// The `ld` residual coder (DESIGN.md §5): layered decomposition of the
// residuals (spatial layers, I/P/B frames, delta / linear /
// rotation-invariant prediction; ld_encoder.h, ld_decoder.h, layout in
// ld_shared.h). With skinning = 0 it codes x_t - frame 0 without any
// motion model. Its streams decode partially (fewer layers, I/P only).
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/ld/ld_shared.h"
#include "codec/residual/residual_coder.h"

namespace famc {

inline constexpr int kMaxLdP = 65536;  // largest ldP [frames]

struct LdOptions {
  LdParams params;       // qLD, ldLayers, ldP, ldB, ldPred (ranges in the table)
  bool skinning = true;  // on the skinning residuals; false: no motion model, x_t - frame 0
  // The cross-field rule: ldP <= 2^ldB.
  Status Validate() const;
};

// ld's matched qAT: clamp(qLD + 7, 12, 18) (its bin is lift's step at
// qCoord = qLD; docs/rate_control.md).
int LdMatchedQat(int q_ld);

struct LdCoderSpec {
  using Options = LdOptions;
  static constexpr const char* kName = "ld";
  static constexpr const char* kSummary =
      "FAMC LD: skinning motion model + layered decomposition of the residuals (spatial layers, I/P/B frames, "
      "delta/linear/rotation-invariant prediction); skinning=0 codes x_t - frame 0 without motion model";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"qLD", "7"}, {"clusters", "3"}}; }
};

}  // namespace famc
