#include "codec/residual/lift_opt_encoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "codec/core/byte_io.h"
#include "codec/residual/bit_allocation.h"
#include "codec/residual/coefficient_coding.h"
#include "codec/residual/lift_opt_decoder.h"
#include "codec/residual/lifting_transform.h"
#include "codec/residual/residual_quantizer.h"

namespace famc {
namespace {

// Built on first use (a function-local static: thread-safe), each shape row
// when an encode first meets it (BuildLazy).
const GgQuantizerTables& LiftOptTables() {
  static const GgQuantizerTables tables =
      GgQuantizerTables::BuildLazy({kLiftOptDeadZone, kLiftOptReconstruction}).value();
  return tables;
}

// Before a full pass has measured it: the full block (with spatial
// prediction) codes to about this fraction of vertex ratio x probe size,
// given the probe's coded bits per coefficient b. Fitted to the Chicken and
// Cow skinning residuals at 40-1200 kbps (0.61-0.90, rising with the rate;
// within ~7 % of the measured ratio above 0.1 bit). Only the number of
// passes depends on it.
double SpatialGainGuess(double b) { return std::clamp(0.72 + 0.03 * b, 0.6, 0.92); }

DeadZoneQuantizer QuantizerFor(double step) {
  DeadZoneParams p;
  p.step = step;
  p.dead_zone = kLiftOptDeadZone;
  p.reconstruction = kLiftOptReconstruction;
  return DeadZoneQuantizer::Create(p).value();  // step is checked by the caller
}

// One entropy-coding pass with the given steps.
struct Pass {
  std::vector<double> steps;
  std::vector<uint8_t> bytes;
  IntSignalBlock levels;
  LiftOptCodedRows coded;
};

// Rounds the steps to what the stream stores (f32), keeps the largest level
// inside int32 (step >= max|x| / 2^30), marks a subband whose levels would
// all be 0 as skipped and quantizes (no entropy coding: bytes empty). Into
// `pass`, whose level block keeps its storage when the shape is unchanged (the
// search's passes reuse two: no fresh pages per pass).
void QuantizePass(const SignalBlock& coeffs, const std::vector<int>& band_of_row,
                  const std::vector<SubbandMoments>& moments, const std::vector<double>& steps, Pass* pass) {
  Pass& p = *pass;
  const size_t num_subbands = steps.size();
  p.steps.assign(num_subbands, 0.0);
  p.bytes.clear();
  std::vector<bool> band_coded(num_subbands / 3, false);
  std::vector<DeadZoneQuantizer> quant;
  for (size_t s = 0; s < num_subbands; ++s) {
    double step = steps[s];
    if (step > 0) {
      step = std::clamp(std::max(step, moments[s].max_abs * 0x1p-30), kLiftOptMinStep, kLiftOptMaxStep);
      step = static_cast<double>(static_cast<float>(step));
      if (QuantizerFor(step).QuantizeValue(moments[s].max_abs) == 0) step = 0;
    }
    p.steps[s] = step;
    quant.push_back(QuantizerFor(step > 0 ? step : 1.0));
    if (step > 0) band_coded[s / 3] = true;
  }
  p.coded = LiftingCodedBands(static_cast<int>(coeffs.rows()), band_coded);
  const Eigen::Index cols = coeffs.cols();
  p.levels.resize(static_cast<Eigen::Index>(p.coded.rows.size()), cols);
  for (size_t k = 0; k < p.coded.rows.size(); ++k) {
    const int t = p.coded.rows[k];
    const size_t base = static_cast<size_t>(3 * band_of_row[static_cast<size_t>(t)]);
    const double* in = coeffs.row(t).data();
    int32_t* out = p.levels.row(static_cast<Eigen::Index>(k)).data();
    // One coordinate (one subband) at a time, its quantizer held locally.
    for (Eigen::Index j = 0; j < 3; ++j) {
      const size_t s = base + static_cast<size_t>(j);
      const DeadZoneQuantizer q = quant[s];
      if (p.steps[s] > 0)
        for (Eigen::Index c = j; c < cols; c += 3) out[c] = q.QuantizeValue(in[c]);
      else
        for (Eigen::Index c = j; c < cols; c += 3) out[c] = 0;
    }
  }
}

// QuantizePass, then the step table and the coded levels.
void CodePass(const SignalBlock& coeffs, const std::vector<int>& band_of_row,
              const std::vector<SubbandMoments>& moments, const std::vector<double>& steps,
              const CsrAdjacency* spatial, Pass* pass) {
  QuantizePass(coeffs, band_of_row, moments, steps, pass);
  Pass& p = *pass;
  ByteWriter w;
  for (double step : p.steps) w.PutF32LE(static_cast<float>(step));
  // One coding per pass (no weight trials): the rate search compares passes.
  w.PutBytes(EncodeCoefficients(p.levels, p.coded.bands, spatial, /*try_weights=*/false));
  p.bytes = w.Take();
}

// One rate-control pass: log model target, log real coded bytes (beyond the
// minimum).
struct RatePoint {
  double log_target = 0;
  double log_real = 0;
};

// The next model target (log-log line through two passes: the pair that
// brackets the wanted size if there is one, else the last two; one pass
// only: the ratio step). The real size grows with the target, so a slope
// outside [0.2, 5] means the points are too close or noisy: ratio step.
double NextTarget(const std::vector<RatePoint>& tried, double log_want) {
  const RatePoint& last = tried.back();
  double log_next = last.log_target + (log_want - last.log_real);
  const RatePoint* lo = nullptr;
  const RatePoint* hi = nullptr;
  for (const RatePoint& p : tried) {
    if (p.log_real < log_want && (!lo || p.log_real > lo->log_real)) lo = &p;
    if (p.log_real > log_want && (!hi || p.log_real < hi->log_real)) hi = &p;
  }
  if (!(lo && hi) && tried.size() >= 2) lo = &tried[tried.size() - 2], hi = &last;
  if (lo && hi && lo->log_target != hi->log_target) {
    const double slope = (hi->log_real - lo->log_real) / (hi->log_target - lo->log_target);
    if (slope > 0.2 && slope < 5.0) log_next = hi->log_target + (log_want - hi->log_real) / slope;
  }
  return std::exp(log_next);
}

bool FullPassesBracket(const std::vector<RatePoint>& points, double log_want) {
  bool below = false, above = false;
  for (const RatePoint& p : points) below |= p.log_real < log_want, above |= p.log_real > log_want;
  return below && above;
}

}  // namespace

Status LiftOptParams::Validate() const {
  if (budget_bytes <= 0)
    return InvalidArgumentError("lift-opt residual: budget_bytes " + std::to_string(budget_bytes) +
                                " must be > 0");
  for (const double h : {hint.scale, hint.target_ratio})
    if (!std::isfinite(h) || h < 0)
      return InvalidArgumentError("lift-opt residual: rate hint " + std::to_string(h) + " must be finite and >= 0");
  return Status::Ok();
}

int64_t LiftOptMinimumBytes(int rows, bool spatial) {
  const LiftOptCodedRows none =
      LiftingCodedBands(rows, std::vector<bool>(LiftingSubbands(rows).size(), false));
  const IntSignalBlock empty(0, 3);
  // Spatial prediction adds its weights, one byte per (band, coordinate).
  const size_t weights = spatial ? 3 * static_cast<size_t>(none.bands.num_bands) : 0;
  return static_cast<int64_t>(LiftOptHeaderBytes(rows) + weights + EncodeCoefficients(empty, none.bands).size());
}

StatusOr<ResidualEncoding> EncodeLiftOptResidual(const SignalBlock& residual, const LiftOptParams& params) {
  return EncodeLiftOptResidual(residual, params, nullptr);
}

StatusOr<ResidualEncoding> EncodeLiftOptResidual(const SignalBlock& residual, const LiftOptParams& params,
                                                 LiftOptReport* report) {
  RETURN_IF_ERROR(params.Validate());
  const Eigen::Index n = residual.rows(), cols = residual.cols();
  if (n < 1 || n > kMaxEnergyLength || cols < 3 || cols % 3 != 0)
    return InvalidArgumentError("lift-opt residual: block must be N x 3V with 1 <= N <= " +
                                std::to_string(kMaxEnergyLength) + " and V >= 1, not " +
                                std::to_string(n) + " x " + std::to_string(cols));
  const int rows = static_cast<int>(n);
  if (params.spatial && 3 * params.spatial->size() != cols)
    return InvalidArgumentError("lift-opt residual: adjacency of " + std::to_string(params.spatial->size()) +
                                " vertices for a block of " + std::to_string(cols / 3));
  const int64_t minimum = LiftOptMinimumBytes(rows, params.spatial != nullptr);
  if (params.budget_bytes < minimum)
    return InvalidArgumentError("lift-opt residual: budget " + std::to_string(params.budget_bytes) +
                                " bytes below the " + std::to_string(minimum) + " bytes its header needs");
  for (Eigen::Index t = 0; t < n; ++t)
    for (Eigen::Index c = 0; c < cols; ++c)
      if (!std::isfinite(residual(t, c)))
        return InvalidArgumentError("lift-opt residual: value (" + std::to_string(t) + ", " +
                                    std::to_string(c) + ") is not finite");

  SignalBlock coeffs = residual;
  RETURN_IF_ERROR(ForwardLiftingReal(coeffs));
  const std::vector<LiftingSubband> bands = LiftingSubbands(rows);
  std::vector<int> band_of_row(static_cast<size_t>(rows));
  for (size_t b = 0; b < bands.size(); ++b)
    for (int r = bands[b].offset; r < bands[b].offset + bands[b].length; ++r)
      band_of_row[static_cast<size_t>(r)] = static_cast<int>(b);
  const size_t num_subbands = 3 * bands.size();
  std::vector<SubbandMoments> moments(num_subbands);
  for (Eigen::Index t = 0; t < n; ++t) {
    const size_t base = static_cast<size_t>(3 * band_of_row[static_cast<size_t>(t)]);
    for (Eigen::Index c = 0; c < cols; ++c) moments[base + static_cast<size_t>(c % 3)].Add(coeffs(t, c));
  }
  ASSIGN_OR_RETURN(const LiftingEnergies energies, ComputeLiftingEnergies(rows));
  std::vector<SubbandModel> models(num_subbands);
  for (size_t s = 0; s < num_subbands; ++s) {
    models[s].count = moments[s].count;
    models[s].weight = energies.per_subband[s / 3];
    models[s].model = FitGgModel(moments[s]);
  }
  const GgQuantizerTables& tables = LiftOptTables();

  // Rate control (header comment): fit the real coded size to the budget.
  // The probe holds every kLiftOptProbeStride-th vertex (small blocks are
  // their own probe).
  const Eigen::Index vertices = cols / 3;
  const Eigen::Index stride = vertices >= 64 * kLiftOptProbeStride ? kLiftOptProbeStride : 1;
  SignalBlock probe_block;
  if (stride > 1) {
    const Eigen::Index probe_vertices = (vertices + stride - 1) / stride;
    probe_block.resize(n, 3 * probe_vertices);
    for (Eigen::Index v = 0; v < probe_vertices; ++v)
      probe_block.middleCols(3 * v, 3) = coeffs.middleCols(3 * v * stride, 3);
  }
  const SignalBlock& probe = stride > 1 ? probe_block : coeffs;
  const double budget = static_cast<double>(params.budget_bytes);
  const double fixed = static_cast<double>(minimum);
  const double want = std::max(1.0, budget - fixed);  // coded bytes wanted
  // Full coded bytes ≈ scale x probe coded bytes; measured after each full
  // pass. Until then: the vertex ratio, times the gain of the spatial
  // prediction the probe lacks (SpatialGainGuess).
  const double vertex_ratio = static_cast<double>(cols) / static_cast<double>(probe.cols());
  const bool guess_gain = params.spatial && stride > 1;
  double scale = vertex_ratio * (guess_gain ? SpatialGainGuess(0) : 1.0);
  bool measured = false;  // scale comes from a full pass (this one's or the hint's)
  if (params.hint.scale > 0 && stride > 1) scale = params.hint.scale, measured = true;
  auto allocate = [&](double bits) {
    return params.allocate ? AllocateBits(models, bits, tables) : AllocateCommonStep(models, bits, tables);
  };
  std::vector<RatePoint> probe_points;  // (log target, log probe excess)
  std::vector<RatePoint> full_points;   // (log target, log excess) of the full passes
  bool stride_for_scale = false;        // this pass's target came from the probe
  double target_bits = params.hint.target_ratio > 0 ? params.hint.target_ratio * want : 8.0 * want;
  double best_target = target_bits;
  Pass best, current, probe_pass;
  bool have_best = false;
  Allocation best_alloc;
  bool capped = false;
  bool preview_stop = false;  // best holds a preview's levels, not coded
  int passes = 0, probe_passes = 0;
  for (int full = 0; full < kLiftOptMaxPasses; ++full) {
    double probe_excess = 0;
    if (FullPassesBracket(full_points, std::log(want))) {
      // Two full passes bracket the budget (the real size can jump where a
      // band starts being coded): interpolate between them directly.
      target_bits = NextTarget(full_points, std::log(want));
      stride_for_scale = false;
    } else if (stride > 1) {
      stride_for_scale = true;
      // Search the probe (cheap) for the target whose scaled size is wanted.
      double log_want = std::log(want / scale);
      for (int k = 0; k < kLiftOptMaxProbePasses && probe_passes < 3 * kLiftOptMaxProbePasses; ++k) {
        if (!probe_points.empty() && guess_gain && !measured) {
          const double b = 8.0 * std::exp(probe_points.back().log_real) / static_cast<double>(probe.size());
          scale = vertex_ratio * SpatialGainGuess(b);
          log_want = std::log(want / scale);
        }
        if (!probe_points.empty())
          target_bits = std::clamp(NextTarget(probe_points, log_want), target_bits / 16, target_bits * 16);
        ASSIGN_OR_RETURN(const Allocation a, allocate(target_bits));
        // Every target above the finest allocation's model rate gives that
        // allocation: it stands for all of them (else the secant stalls there).
        if (a.finest) target_bits = std::min(target_bits, a.model_bits);
        CodePass(probe, band_of_row, moments, a.steps, nullptr, &probe_pass);
        probe_excess = std::max(1.0, static_cast<double>(probe_pass.bytes.size()) - fixed);
        ++probe_passes;
        probe_points.push_back({std::log(target_bits), std::log(probe_excess)});
        // The finest steps end the search only when they are still too small.
        if (std::abs(std::log(probe_excess) - log_want) < 0.005 || (a.finest && std::log(probe_excess) < log_want)) break;
      }
    }
    ASSIGN_OR_RETURN(Allocation alloc, allocate(target_bits));
    if (alloc.finest) target_bits = std::min(target_bits, alloc.model_bits);
    if (params.preview && full == 1) {
      // The second pass's levels stand for the encode's (header comment).
      QuantizePass(coeffs, band_of_row, moments, alloc.steps, &best);
      best_alloc = alloc;
      best_target = target_bits;
      preview_stop = true;
      break;
    }
    CodePass(coeffs, band_of_row, moments, alloc.steps, params.spatial, &current);
    ++passes;
    const double size = static_cast<double>(current.bytes.size());
    const bool better = !have_best ||
                        std::abs(size - budget) < std::abs(static_cast<double>(best.bytes.size()) - budget);
    // The finest steps already fit: more target cannot add anything.
    const bool at_cap = alloc.finest && size < budget;
    const bool close = std::abs(size - budget) <= kLiftOptSizeTolerance * budget || at_cap;
    if (better) {
      std::swap(best, current);
      have_best = true;
      best_alloc = alloc;
      best_target = target_bits;
      capped = at_cap;
    }
    const double excess = std::max(1.0, size - fixed);
    if (stride > 1 && stride_for_scale) scale = excess / probe_excess, measured = true;
    if (close) break;
    full_points.push_back({std::log(target_bits), std::log(excess)});
    if (stride == 1) {
      probe_points.push_back({std::log(target_bits), std::log(excess)});
      // At most 16x per pass (an all-skipped pass has no coded bytes to scale).
      target_bits = std::clamp(NextTarget(probe_points, std::log(want)), target_bits / 16, target_bits * 16);
    }
  }
  ASSIGN_OR_RETURN(SignalBlock reconstruction,
                   ReconstructLiftOpt(best.levels, best.coded, best.steps, rows, static_cast<int>(cols),
                                      "lift-opt encoder"));
  if (report) {
    report->passes = passes;
    report->probe_passes = probe_passes;
    report->minimum_bytes = minimum;
    report->model_bits = best_alloc.model_bits;
    report->lambda = best_alloc.lambda;
    report->capped = capped;
    report->steps = best.steps;
    report->shapes.clear();
    report->weights.clear();
    for (const SubbandModel& m : models) {
      report->shapes.push_back(m.model.shape);
      report->weights.push_back(m.weight);
    }
    report->hint.scale = stride > 1 && measured ? scale : 0.0;
    report->hint.target_ratio = best_target / want;
    report->complete = !preview_stop;
  }
  ResidualEncoding out;
  out.bytes = std::move(best.bytes);
  out.reconstruction = std::move(reconstruction);
  return out;
}

}  // namespace famc
