// The generalized-Gaussian (GG) rate and distortion model of a dead-zone
// uniform quantizer (DESIGN.md §5.2; paper §3.2.1 after Payan & Antonini):
// a GG fit per subband and tabulated normalised distortion and rate curves,
// the model that the Lagrangian bit allocation (bit_allocation.h) and
// `lift-opt` (codec/residual/lift_opt_*) evaluate.
//
// Model. A subband i of n_i coefficients (one lifting level, one coordinate)
// is modelled as i.i.d. zero-mean GG with shape α_i and deviation σ_i:
//   p(x) = α·η / (2σ·Γ(1/α)) · exp(-(η|x|/σ)^α),  η = sqrt(Γ(3/α)/Γ(1/α)),
// (α = 2 Gaussian, α = 1 Laplacian). Quantized by DeadZoneQuantizer with step
// Δ = u·σ (u the normalised step), its distortion is D = σ²·D̃_α(u) per
// coefficient and its rate R̃_α(u) bits per coefficient, the zero-order
// entropy of the quantized symbols. D̃ and R̃ depend on α, u and the
// quantizer's dead zone z and offset g only; GgQuantizerTables tabulates them
// once on a grid of α and log2(u) and interpolates bilinearly (R̃ and log D̃).
//
// Everything here is deterministic (the tables' rows are independent, so
// their values do not depend on the thread count).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// The GG shape grid of the tables, [kGgMinShape, kGgMaxShape] in steps of
// kGgShapeStep. Shapes estimated outside are clamped: below 0.4 the tails are
// so heavy that the tables would need thousands of bins per step. (Measured
// on Chicken and Cow motion: coarse bands 0.8-1.5, the finest detail bands
// reach the 0.4 clamp, so the model overstates their rate.)
inline constexpr double kGgMinShape = 0.4;
inline constexpr double kGgMaxShape = 3.0;
inline constexpr double kGgShapeStep = 0.1;

// Normalised steps u = Δ/σ: tabulated on [2^kMinTableLog2Step,
// 2^kMaxTableLog2Step] at kTableStepsPerOctave points per octave. Below the
// table the high-rate law is used (D̃ ∝ u², R̃ grows by log2 of the ratio), down
// to 2^kMinLog2Step, the finest step the allocation ever gives (about 9 bits
// per Gaussian coefficient, RMS error σ/900: near-lossless for a residual).
// Above the table the quantizer is treated as its last point (at u = 64 no
// tabulated shape has a zero-bin miss probability above 1e-9).
inline constexpr int kMinTableLog2Step = -6;
inline constexpr int kMaxTableLog2Step = 6;
inline constexpr int kTableStepsPerOctave = 8;
inline constexpr int kMinLog2Step = -10;

// E|x| / sqrt(E x²) of a GG of shape α: Γ(2/α) / sqrt(Γ(1/α)·Γ(3/α)).
// Increasing in α: -> 0 as α -> 0, 0.7071 at α = 1 (1/sqrt(2)), 0.7979 at
// α = 2 (sqrt(2/π)), -> sqrt(3)/2 as α -> ∞ (uniform).
double GgAbsMomentRatio(double alpha);

// The shape whose ratio is `ratio` (bisection on GgAbsMomentRatio), clamped to
// [kGgMinShape, kGgMaxShape]; a non-finite or non-positive ratio gives
// kGgMinShape.
double EstimateGgShape(double ratio);

// Sums over one subband's coefficients, to fit its model.
struct SubbandMoments {
  int64_t count = 0;   // coefficients
  double sum_abs = 0;  // Σ |x|
  double sum_sq = 0;   // Σ x²
  double max_abs = 0;  // max |x|
  void Add(double x);
};

// GG model of one subband.
struct GgModel {
  double shape = 2.0;  // α, in [kGgMinShape, kGgMaxShape]
  double sigma = 0.0;  // RMS of the coefficients (about 0) [signal units], >= 0
};
// σ = sqrt(sum_sq / count), α = EstimateGgShape(mean |x| / σ); σ = 0 (and
// α = 2) for an empty or all-zero subband.
GgModel FitGgModel(const SubbandMoments& m);

// The dead-zone quantizer the curves are for (residual_quantizer.h
// DeadZoneParams without the step: z = dead_zone, g = reconstruction).
struct DeadZoneShape {
  double dead_zone = 1.0;       // z, zero-bin half-width [steps], in [0.5, 16]
  double reconstruction = 0.5;  // g, position of x̂ inside its bin [bins], in [0, 1]
  Status Validate() const;
};

// D̃ and R̃ at one point.
struct NormalisedRd {
  double distortion = 1.0;  // D̃ = E[(x - x̂)²] / σ² (1 = everything in the zero bin)
  double rate = 0.0;        // R̃, zero-order entropy [bits per coefficient]
};

// The exact curves of a unit-variance GG of shape α (any α in [0.2, 10])
// quantized with normalised step u > 0, by integration over the bins (closed
// form through the regularised incomplete gamma function; bins are summed
// until the tail holds less than 1e-12 of the second moment). The tables'
// oracle. Cost ~ (tail extent)/u bins.
NormalisedRd ExactGgQuantizerRd(double alpha, double u, const DeadZoneShape& shape);

// D̃_α(u) and R̃_α(u) tabulated for one dead-zone shape (see the top of the
// file). The values are immutable once computed, so the tables are safe to
// share between threads; copies share one storage.
class GgQuantizerTables {
 public:
  // Builds the tables (27 shapes x 97 steps; measured 0.15 s at -O2, ~1.5 s
  // under ASan: build once and share).
  static StatusOr<GgQuantizerTables> Build(const DeadZoneShape& shape);
  // The same tables (the same values), each shape's row of 97 steps computed
  // on the first Evaluate that needs it (thread-safe, once): a process that
  // meets few shapes pays for those only (Chicken's lift-opt subbands,
  // α 0.40-0.75: 5 rows, 2/3 of Build's time, since the small shapes with
  // their long tails cost the most).
  static StatusOr<GgQuantizerTables> BuildLazy(const DeadZoneShape& shape);

  // Tables from cells computed earlier by Build for the same shape (the
  // build generates lift-opt's: codec/residual/tools/gg_tables_gen.cc), so a
  // process pays nothing for them. log_distortion and rate are shape-major
  // (row a = kGgMinShape + a·kGgShapeStep, column s = log2 u =
  // kMinTableLog2Step + s / kTableStepsPerOctave), as Cells returns them.
  // InvalidArgument for a bad shape, a size other than shapes x steps, or a
  // non-finite cell.
  static StatusOr<GgQuantizerTables> FromCells(const DeadZoneShape& shape, std::span<const double> log_distortion,
                                               std::span<const double> rate);
  struct Cells {
    std::vector<double> log_distortion;  // ln D̃
    std::vector<double> rate;            // R̃ [bits per coefficient]
  };
  // Every cell (rows not computed yet are computed first).
  Cells cells() const;

  const DeadZoneShape& shape() const;
  // Interpolated curves: α clamped to the shape grid, u to [2^kMinLog2Step,
  // ∞) (see kMinLog2Step for the extrapolation below the table). u > 0.
  NormalisedRd Evaluate(double alpha, double u) const;

 private:
  struct Storage;  // the cells and a once-flag per shape row (gg_model.cc)
  GgQuantizerTables() = default;
  std::shared_ptr<Storage> storage_;
};

}  // namespace famc
