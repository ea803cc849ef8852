// Encoder of the `kg-pca` baseline (Karni & Gotsman 2004; model, steps and
// layout in kg_pca_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/kg_pca_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// What the encoder decided, for reports and tests.
struct KgPcaStats {
  int components = 0;        // r actually kept (<= the PCA's numerical rank)
  int rank = 0;              // components with s_i > 1e-6 · s_0
  double truncation_sq = 0;  // Σ_{i>=r} s_i², squared error of the discarded components
  double budget_sq = 0;      // E_q = N·D·Δ_q²/12
  double coef_step = 0;      // Δ_c, same unit as positions
};

// Codes frame 0 on the Δ_q grid and frames 1..F−1 as eq. (1) of
// kg_pca_shared.h. `stats` (optional) receives the decisions. The
// reconstruction is exactly the decoder's output. The stream does not depend
// on the OpenMP thread count. Fails (kInvalidArgument) on invalid options,
// V·F > kMaxStreamVertexFrames, non-finite positions, or a q so fine that a
// level would exceed kKgPcaMaxLevel. Precondition: animation.Validate() is OK.
StatusOr<BaselineEncoded> EncodeKgPca(const Animation& animation, const KgPcaOptions& options, KgPcaStats* stats);
inline StatusOr<BaselineEncoded> EncodeKgPca(const Animation& animation, const KgPcaOptions& options) {
  return EncodeKgPca(animation, options, nullptr);
}

}  // namespace famc
