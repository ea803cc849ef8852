// `lift-opt` residual encoder (paper §3.2; layout and steps in
// lift_opt_shared.h; allocation in codec/rate/bit_allocation.h, DESIGN.md §5.2).
//
// Rate control: the payload is sized to params.budget_bytes by searching
// the allocation's model target against the real coded size, on a probe
// block of every kLiftOptProbeStride-th vertex calibrated once against the
// whole block, then on the whole block (at most kLiftOptMaxPasses full
// passes); the pass closest to the budget is returned, within
// kLiftOptSizeTolerance of it where a pass lands there. A preview
// (LiftOptParams::preview) stops before its final full pass; resumed with its
// LiftOptReport::hint, the search codes that pass first. The algorithm and
// the measurements behind its constants: docs/rate_control.md.
//
// Limits.
//   - A budget below LiftOptMinimumBytes(N) (the step table and an empty
//     coefficient payload, every subband skipped) is an InvalidArgument
//     ("lift-opt residual: budget N bytes below the M bytes its header
//     needs").
//   - Near that minimum the cheapest non-empty allocation may not fit: the
//     payload is then the all-skipped one, smaller than the budget.
//   - Cap: no step is finer than 2^kMinLog2Step·σ of its subband (about 9
//     bits per coefficient, RMS error σ/900, near-lossless for a residual); a
//     budget above what those steps cost gives that smaller payload.
//   - N <= kMaxEnergyLength (the weights are computed numerically).
#pragma once

#include <cstdint>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/rate/gg_model.h"
#include "codec/residual/lift_opt_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

inline constexpr int kLiftOptMaxPasses = 4;       // full entropy-coding passes
inline constexpr int kLiftOptMaxProbePasses = 6;  // probe passes per full pass (18 in all at most)
inline constexpr int kLiftOptProbeStride = 8;     // probe = every 8th vertex
// Calibration rows: windows of 16 finest-band rows (32 frames), every 4th.
inline constexpr int kLiftOptCalibrationWindow = 16;
inline constexpr int kLiftOptCalibrationPeriod = 4;
// A full pass this close to the budget (relative) ends the search.
inline constexpr double kLiftOptSizeTolerance = 0.02;

// Rate-control state of an earlier call on the same residual (a preview,
// below), to resume its search: the scale it measured and the model target
// of the pass it would code next. The search then starts there: its first
// probe pass confirms the target and its first full pass is the preview's
// second one. Only the number of passes depends on it.
struct LiftOptRateHint {
  double scale = 0;         // full / probe coded bytes (beyond the minimum) measured, > 0; 0 = none
  double target_ratio = 0;  // model target [bits] / coded bytes wanted (budget - minimum), > 0; 0 = none
};

struct LiftOptParams {
  int64_t budget_bytes = 0;  // target size of the residual payload [bytes], > 0
  bool allocate = true;      // false: one common step for every subband (the ablation of issue 4)
  // The vertex adjacency (V vertices) for the spatial prediction of the
  // coded levels (coefficient_coding.h), or nullptr for none; the decoder
  // must be given the same. The rate-control probe is coded without it (its
  // vertices are not a mesh); the full/probe size ratio absorbs the gain.
  const CsrAdjacency* spatial = nullptr;
  LiftOptRateHint hint;  // LiftOptReport::hint of a preview of the same residual, or none
  // Preview: stop where the first full pass on a calibrated scale (else the
  // second full pass) would be coded and return, with empty bytes, the
  // reconstruction of the allocation it would code (the error the encode
  // reaches when that pass meets the budget: famc_encoder.cc picks the
  // matched qAT from it without paying for the pass). A first pass within
  // tolerance is returned whole.
  bool preview = false;
  // False: ResidualEncoding::reconstruction is left empty (the same bytes),
  // except for a preview that stops, whose reconstruction is what it returns.
  bool reconstruction = true;
  // budget_bytes > 0 and the hint's fields finite and >= 0 (the minimum for a block size is checked by the encoder).
  Status Validate() const;
};

// What the encoder did (for tests, benchmarks and reports).
struct LiftOptReport {
  int passes = 0;               // full entropy-coding passes run, 1..kLiftOptMaxPasses (a preview: 0 or 1)
  int probe_passes = 0;         // passes on the probe block (1/8 of the vertices)
  int64_t minimum_bytes = 0;    // LiftOptMinimumBytes(N)
  double model_bits = 0;        // model rate of the returned allocation [bits]
  double lambda = 0;            // its multiplier (0 with allocate = false)
  bool capped = false;          // the finest steps were reached (budget above near-lossless)
  std::vector<double> steps;    // the transmitted steps, subband order (0 = skipped)
  std::vector<double> shapes;   // estimated GG shape α per subband
  std::vector<double> weights;  // w_i per subband (per-coefficient mean of the band)
  double calibrated_scale = 0;  // full / probe size from the calibration rows (0: not calibrated)
  LiftOptRateHint hint;         // where the search stands: resumes a preview (scale 0 when not measured)
  bool complete = true;         // false: a preview stopped before a full pass (empty bytes)
};

// The curves lift-opt's allocation reads: GgQuantizerTables::Build for
// {kLiftOptDeadZone, kLiftOptReconstruction}, computed when the project is
// built (codec/residual/tools/gg_tables_gen.cc), not by the process.
const GgQuantizerTables& LiftOptGgTables();

// The smallest payload for N rows: the step table plus the coefficient
// payload of zero coded rows [bytes]. N >= 1.
int64_t LiftOptMinimumBytes(int rows, bool spatial = false);

// residual: N x 3V finite (1 <= N <= kMaxEnergyLength, V >= 1). The bytes
// decode with DecodeLiftOptResidual(bytes, N, 3V, ...) to exactly
// `reconstruction`. Deterministic, identical for any OpenMP thread count.
StatusOr<ResidualEncoding> EncodeLiftOptResidual(const SignalBlock& residual, const LiftOptParams& params);
StatusOr<ResidualEncoding> EncodeLiftOptResidual(const SignalBlock& residual, const LiftOptParams& params,
                                                 LiftOptReport* report);
// The same, transforming `residual` in place instead of a copy of it (left
// moved-from, whatever the outcome).
StatusOr<ResidualEncoding> EncodeLiftOptResidual(SignalBlock&& residual, const LiftOptParams& params,
                                                 LiftOptReport* report);

}  // namespace famc
