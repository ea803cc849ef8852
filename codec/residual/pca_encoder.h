// `pca` residual encoder (paper §3.1, DESIGN.md §5; layout in pca_shared.h,
// decomposition in codec/linalg/pca_decomposition.h). Cluster k's component i has energy
// s_i², a unit eigenvector e_i (3·V_k values) and coefficients c_i = s_i·T_i
// (N values); r_k components are kept, ê_i and ĉ_i each with its own step.
//
// RD optimisation (Lagrangian over all clusters, after Heu et al.): minimise
// D + λ·R (D: squared error of the block, R: bits). With ê = e + δe and
// ĉ = c + δc, D_i ≈ s_i²·‖δe‖² + ‖δc‖² when kept and s_i² when dropped, so at
// high rate Δ_c = sqrt(6λ/ln 2) and Δ_e = Δ_c / s_i. The encoder tries the
// grid steps within ±2 of those (measured D, R estimated as the levels'
// zero-order entropy under the coder's binarization, of the cheapest
// predictor's residual with PcaLayout::predict_levels), keeps the prefix r_k
// with the largest gain Σ (s_i² - D_i - λ·R_i), and bisects log λ until the
// estimated total meets the budget, mixing the two bracketing choices
// cluster by cluster. Coefficients are then re-fitted on the quantized basis
// (C = X·Ê·(ÊᵀÊ)⁻¹, zero for a ê_i that quantized to 0) and quantized.
// Rate control uses real coded sizes: each pass codes and measures, the next
// re-aims the estimate (measured ratio, then interpolation between passes
// below and above), until within tolerance/2 or max_coding_passes; the pass
// closest to the budget wins. A budget beyond the finest steps gives a
// smaller payload. Bytes do not depend on the thread count (per-cluster
// work, ordered sums, serial entropy coding).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/residual/pca_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

struct PcaParams {
  int64_t budget_bytes = 0;    // target size of the residual payload [bytes], > 0
  double tolerance = 0.02;     // accepted |size - budget| / budget of the real payload [fraction], (0, 0.5]
  int max_coding_passes = 6;   // real coding passes of the rate control [passes], 1..16
  bool reconstruction = true;  // false: ResidualEncoding::reconstruction is left empty (the same bytes)
  // Set: *squared_error = ‖X̂ - X‖², the sum RangeAndError forms
  // ((reconstruction - residual).squaredNorm(), bit for bit), whether or not
  // the reconstruction is returned.
  double* squared_error = nullptr;
  // The encoder is not used again: its decompositions are freed once the
  // payload is chosen, before the reconstruction or the error is formed
  // (the encoder's peak memory); a later Encode is an error.
  bool release = false;
  Status Validate() const;
};

// The payload layout (pca_shared.h).
struct PcaLayout {
  // Version 2: each level array coded as the residual of the predictor its
  // estimated bits favour (the RD search estimates with them too); false:
  // version 1, the paper's layout.
  bool predict_levels = false;
  // The mesh's vertex adjacency (V entries), for the eigenvectors' neighbour
  // predictor; without it they use the raw and previous-vertex ones. The
  // decoder must be given the same (DecodePcaResidual).
  const CsrAdjacency* adjacency = nullptr;
};

// What the encoder chose (for tests, benchmarks and reports).
struct PcaEncodeInfo {
  std::vector<int> components;      // r_k per cluster
  int coding_passes = 0;            // real coding passes made
  double lambda = 0;                // the Lagrange multiplier of the returned pass [units² / bit]
  int64_t side_info_bytes = 0;      // size of the payload with r_k = 0 everywhere [bytes]
  double estimated_distortion = 0;  // estimate of ‖X - X̂‖² of the returned choice [units²]
};

// The encoder of one residual block and partition, for coding it at several
// budgets (an RD ladder: the FAMC residual does not depend on the residual
// coder's budget): Create decomposes every cluster once, each Encode runs
// only the RD search and the coding passes. Encode gives the same bytes as
// EncodePcaResidual with the same arguments (memoised tables are pure
// functions of the block). Not thread-safe: one Encode at a time.
class PcaResidualEncoder {
 public:
  // Arguments and errors as EncodePcaResidual's (below).
  static StatusOr<PcaResidualEncoder> Create(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaLayout& layout = {});
  // The same encoder; the residual is freed (left empty) once every cluster
  // has its copy of its columns, before the decompositions.
  static StatusOr<PcaResidualEncoder> Create(SignalBlock&& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaLayout& layout = {});
  StatusOr<ResidualEncoding> Encode(const PcaParams& params, PcaEncodeInfo* info = nullptr);
  // Size of the payload with r_k = 0 everywhere, the smallest budget [bytes].
  int64_t side_info_bytes() const;
  // The same for num_clusters clusters, before any encoder is made.
  static int64_t SideInfoBytes(int num_clusters);

  PcaResidualEncoder(PcaResidualEncoder&&) noexcept;
  PcaResidualEncoder& operator=(PcaResidualEncoder&&) noexcept;
  ~PcaResidualEncoder();

 private:
  struct State;
  explicit PcaResidualEncoder(std::unique_ptr<State> state);
  static StatusOr<PcaResidualEncoder> Create(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaLayout& layout, SignalBlock* consumed);
  std::unique_ptr<State> state_;
};

// residual: N x 3V finite (N >= 1; row = frame, column 3v+j = coordinate j of
// vertex v). cluster_of_vertex: V entries in [0, num_clusters), every cluster
// non-empty. ResidualEncoding (lift_encoder.h): bytes + reconstruction =
// exactly what DecodePcaResidual returns. InvalidArgument for bad input, and
// "pca residual: budget N bytes below the M bytes its side information
// needs" when budget_bytes < side_info_bytes.
StatusOr<ResidualEncoding> EncodePcaResidual(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaParams& params);
// The same, reporting the choice in *info (may be null).
StatusOr<ResidualEncoding> EncodePcaResidual(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaParams& params, PcaEncodeInfo* info);

}  // namespace famc
