#include "codec/rate/bit_allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace famc {
namespace {

Status ValidateSubbands(std::span<const SubbandModel> subbands, double target_bits, const char* what) {
  if (!std::isfinite(target_bits) || target_bits < 0)
    return InvalidArgumentError(std::string(what) + ": target " + std::to_string(target_bits) +
                                " bits is not a finite value >= 0");
  for (size_t i = 0; i < subbands.size(); ++i) {
    const SubbandModel& s = subbands[i];
    if (s.count < 0 || !std::isfinite(s.weight) || s.weight <= 0 || !std::isfinite(s.model.sigma) ||
        s.model.sigma < 0 || !std::isfinite(s.model.shape) || s.model.shape <= 0)
      return InvalidArgumentError(std::string(what) + ": subband " + std::to_string(i) +
                                  ": needs count >= 0, weight > 0, sigma >= 0 and shape > 0, all finite");
  }
  return Status::Ok();
}

bool Active(const SubbandModel& s) { return s.count > 0 && s.model.sigma > 0; }

// {min, max} of f over the active subbands ({inf, 0} when there are none).
template <typename F>
std::pair<double, double> ActiveRange(std::span<const SubbandModel> subbands, F f) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const SubbandModel& s : subbands)
    if (Active(s)) lo = std::min(lo, f(s)), hi = std::max(hi, f(s));
  return {lo, hi};
}

// Fills the model totals of an allocation from its normalised steps
// (u = 0: skipped).
Allocation Totals(std::span<const SubbandModel> subbands, const std::vector<double>& u,
                  const GgQuantizerTables& tables) {
  Allocation a;
  a.steps.assign(subbands.size(), 0.0);
  for (size_t i = 0; i < subbands.size(); ++i) {
    const SubbandModel& s = subbands[i];
    const double n = static_cast<double>(s.count);
    const double energy = n * s.weight * s.model.sigma * s.model.sigma;
    if (u[i] <= 0) {
      a.model_distortion += energy;
      continue;
    }
    const NormalisedRd rd = tables.Evaluate(s.model.shape, u[i]);
    a.steps[i] = u[i] * s.model.sigma;
    a.model_bits += n * rd.rate;
    a.model_distortion += energy * rd.distortion;
  }
  return a;
}

// Bisection on log(parameter) over [lo, hi] where the model rate decreases
// with the parameter: the allocation with the largest rate <= target.
template <typename AllocFn>
Allocation BisectRate(AllocFn alloc, double lo, double hi, double target_bits) {
  Allocation at_lo = alloc(lo);
  if (at_lo.model_bits <= target_bits) {  // the cap: the finest steps fit
    at_lo.finest = true;
    return at_lo;
  }
  Allocation best = alloc(hi);
  if (best.model_bits > target_bits) return best;  // caller guarantees a cheap hi
  double llo = std::log(lo), lhi = std::log(hi);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (llo + lhi);
    Allocation a = alloc(std::exp(mid));
    if (a.model_bits <= target_bits) {
      lhi = mid;
      best = std::move(a);
    } else {
      llo = mid;
    }
  }
  return best;
}

// Each subband's normalised curves on a grid 4x finer than the table's, from
// 2^kMinLog2Step to 2^kMaxTableLog2Step, sampled once per allocation so
// that a λ costs one pass over the grid per subband (no table lookups).
constexpr int kCurveStepsPerOctave = 4 * kTableStepsPerOctave;
constexpr int kCurvePoints = (kMaxTableLog2Step - kMinLog2Step) * kCurveStepsPerOctave + 1;
double CurveLevel(double k) { return kMinLog2Step + k / kCurveStepsPerOctave; }

struct Curves {
  std::vector<double> d, r;  // kCurvePoints per subband (empty for inactive ones)
};

std::vector<Curves> SampleCurves(std::span<const SubbandModel> subbands, const GgQuantizerTables& tables) {
  std::vector<Curves> out(subbands.size());
  for (size_t i = 0; i < subbands.size(); ++i) {
    if (!Active(subbands[i])) continue;
    out[i].d.resize(kCurvePoints);
    out[i].r.resize(kCurvePoints);
    for (int k = 0; k < kCurvePoints; ++k) {
      const NormalisedRd rd = tables.Evaluate(subbands[i].model.shape, std::exp2(CurveLevel(k)));
      out[i].d[static_cast<size_t>(k)] = rd.distortion;
      out[i].r[static_cast<size_t>(k)] = rd.rate;
    }
  }
  return out;
}

Allocation ForLambda(std::span<const SubbandModel> subbands, const std::vector<Curves>& curves, double lambda,
                     const GgQuantizerTables& tables) {
  std::vector<double> u(subbands.size(), 0.0);
  for (size_t i = 0; i < subbands.size(); ++i) {
    const SubbandModel& s = subbands[i];
    if (!Active(s)) continue;
    // Normalised cost D̃ + μ·R̃ with μ = λ / (w σ²); skipped costs 1.
    const double mu = lambda / (s.weight * s.model.sigma * s.model.sigma);
    const Curves& c = curves[i];
    int best_k = -1;
    double best = 1.0;
    for (int k = 0; k < kCurvePoints; ++k) {
      const double cost = c.d[static_cast<size_t>(k)] + mu * c.r[static_cast<size_t>(k)];
      if (cost < best) best = cost, best_k = k;
    }
    if (best_k < 0) continue;  // skipping is cheapest
    // Vertex of the parabola through the neighbours, so the step (and the
    // rate) moves continuously with λ instead of in grid jumps.
    double k_star = best_k;
    if (best_k > 0 && best_k + 1 < kCurvePoints) {
      auto cost = [&](int k) { return c.d[static_cast<size_t>(k)] + mu * c.r[static_cast<size_t>(k)]; };
      const double cm = cost(best_k - 1), c0 = best, cp = cost(best_k + 1);
      const double curvature = cm - 2 * c0 + cp;
      if (curvature > 0) k_star += std::clamp(0.5 * (cm - cp) / curvature, -1.0, 1.0);
    }
    u[i] = std::exp2(CurveLevel(k_star));
  }
  Allocation out = Totals(subbands, u, tables);
  out.lambda = lambda;
  return out;
}

}  // namespace

Allocation AllocateForLambda(std::span<const SubbandModel> subbands, double lambda, const GgQuantizerTables& tables) {
  return ForLambda(subbands, SampleCurves(subbands, tables), lambda, tables);
}

StatusOr<Allocation> AllocateBits(std::span<const SubbandModel> subbands, double target_bits,
                                  const GgQuantizerTables& tables) {
  RETURN_IF_ERROR(ValidateSubbands(subbands, target_bits, "bit allocation"));
  const auto [emin, emax] =
      ActiveRange(subbands, [](const SubbandModel& s) { return s.weight * s.model.sigma * s.model.sigma; });
  if (emax == 0) return Totals(subbands, std::vector<double>(subbands.size(), 0.0), tables);
  // μ = λ/(wσ²) spans the slopes of the curves: ~1e-7 at the finest step,
  // and every subband is skipped well before μ = 1e4.
  const std::vector<Curves> curves = SampleCurves(subbands, tables);
  return BisectRate([&](double lambda) { return ForLambda(subbands, curves, lambda, tables); }, emin * 1e-12,
                    emax * 1e4, target_bits);
}

StatusOr<Allocation> AllocateCommonStep(std::span<const SubbandModel> subbands, double target_bits,
                                        const GgQuantizerTables& tables) {
  RETURN_IF_ERROR(ValidateSubbands(subbands, target_bits, "common step"));
  const auto [smin, smax] = ActiveRange(subbands, [](const SubbandModel& s) { return s.model.sigma; });
  if (smax == 0) return Totals(subbands, std::vector<double>(subbands.size(), 0.0), tables);
  const double finest = std::exp2(kMinLog2Step);
  auto alloc = [&](double step) {
    std::vector<double> u(subbands.size(), 0.0);
    for (size_t i = 0; i < subbands.size(); ++i)
      if (Active(subbands[i])) u[i] = std::max(step / subbands[i].model.sigma, finest);
    return Totals(subbands, u, tables);
  };
  // Beyond 2^kMaxTableLog2Step·max σ every subband's rate is ~0; a target
  // below even that skips everything.
  const double coarsest = smax * std::exp2(kMaxTableLog2Step);
  Allocation a = BisectRate(alloc, smin * finest, coarsest, target_bits);
  if (a.model_bits > target_bits) return Totals(subbands, std::vector<double>(subbands.size(), 0.0), tables);
  return a;
}

}  // namespace famc
