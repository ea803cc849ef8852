#include "codec/rate/gg_model.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>

namespace famc {
namespace {

constexpr double kLn2 = 0.69314718055994530942;

// Upper regularised incomplete gamma Q(a, x) = Γ(a, x)/Γ(a), x >= 0, given
// lgamma(a), for the three a[k] of GgTails (increasing) at once. Power
// series of P below x = a + 1, the Legendre continued fraction (modified
// Lentz evaluation) above; both to ~1e-16 relative. The three lanes run
// side by side, each with its own stopping test: their iteration chains
// overlap instead of following each other (the tables' build is bound by
// the latency of these divisions).
void UpperGammaQ3(const double a[3], double x, const double lgamma_a[3], double out[3]) {
  if (x <= 0) {
    out[0] = out[1] = out[2] = 1.0;
    return;
  }
  double prefix[3];
  const double log_x = std::log(x);
  for (int k = 0; k < 3; ++k) prefix[k] = std::exp(a[k] * log_x - x - lgamma_a[k]);
  // Lanes below `first_series` take the continued fraction (x >= a + 1).
  int first_series = 0;
  while (first_series < 3 && !(x < a[first_series] + 1.0)) ++first_series;
  {
    double term[3] = {}, sum[3] = {};
    bool active[3] = {};
    for (int k = first_series; k < 3; ++k) term[k] = sum[k] = 1.0 / a[k], active[k] = true;
    for (int n = 1; n < 2000 && first_series < 3; ++n) {
      bool any = false;
      for (int k = first_series; k < 3; ++k) {
        if (!active[k]) continue;
        term[k] *= x / (a[k] + n);
        sum[k] += term[k];
        active[k] = !(term[k] < sum[k] * 1e-17);
        any |= active[k];
      }
      if (!any) break;
    }
    for (int k = first_series; k < 3; ++k) out[k] = std::max(0.0, 1.0 - prefix[k] * sum[k]);
  }
  constexpr double kTiny = 1e-300;
  double b[3] = {}, c[3] = {}, d[3] = {}, h[3] = {};
  bool active[3] = {};
  for (int k = 0; k < first_series; ++k) {
    b[k] = x + 1.0 - a[k], c[k] = 1.0 / kTiny, d[k] = 1.0 / b[k], h[k] = d[k];
    active[k] = true;
  }
  for (int i = 1; i < 2000 && first_series > 0; ++i) {
    bool any = false;
    for (int k = 0; k < first_series; ++k) {
      if (!active[k]) continue;
      const double an = -i * (i - a[k]);
      b[k] += 2.0;
      d[k] = an * d[k] + b[k];
      if (std::abs(d[k]) < kTiny) d[k] = kTiny;
      c[k] = b[k] + an / c[k];
      if (std::abs(c[k]) < kTiny) c[k] = kTiny;
      d[k] = 1.0 / d[k];
      const double delta = d[k] * c[k];
      h[k] *= delta;
      active[k] = !(std::abs(delta - 1.0) < 1e-16);
      any |= active[k];
    }
    if (!any) break;
  }
  for (int k = 0; k < first_series; ++k) out[k] = std::min(1.0, prefix[k] * h[k]);
}

// Tail moments of the unit-variance GG: T_k(t) = ∫_t^∞ x^k p(x) dx for
// k = 0, 1, 2 (one side). With y = (ηx)^α, T_k(t) = Γ((k+1)/α) / (2 η^k
// Γ(1/α)) · Q((k+1)/α, (ηt)^α). Tails rather than ∫_0^t so that far bins
// (tiny masses) are differences of small numbers.
class GgTails {
 public:
  explicit GgTails(double alpha) : alpha_(alpha) {
    const double lg1 = std::lgamma(1.0 / alpha);
    eta_ = std::exp(0.5 * (std::lgamma(3.0 / alpha) - lg1));
    for (int k = 0; k < 3; ++k) {
      a_[k] = (k + 1.0) / alpha;
      lgamma_[k] = std::lgamma(a_[k]);
      scale_[k] = std::exp(lgamma_[k] - lg1) / (2.0 * std::pow(eta_, k));
    }
  }
  void At(double t, double out[3]) const {
    const double y = std::pow(eta_ * t, alpha_);
    UpperGammaQ3(a_, y, lgamma_, out);
    for (int k = 0; k < 3; ++k) out[k] *= scale_[k];
  }

 private:
  double alpha_, eta_ = 1;
  double a_[3] = {}, lgamma_[3] = {}, scale_[3] = {};
};

double EntropyTerm(double p) { return p > 0 ? -p * std::log2(p) : 0.0; }

int NumTableSteps() { return (kMaxTableLog2Step - kMinTableLog2Step) * kTableStepsPerOctave + 1; }
int NumTableShapes() { return static_cast<int>(std::lround((kGgMaxShape - kGgMinShape) / kGgShapeStep)) + 1; }

}  // namespace

double GgAbsMomentRatio(double alpha) {
  return std::exp(std::lgamma(2.0 / alpha) - 0.5 * (std::lgamma(1.0 / alpha) + std::lgamma(3.0 / alpha)));
}

double EstimateGgShape(double ratio) {
  if (!(ratio > 0) || !std::isfinite(ratio)) return kGgMinShape;
  double lo = kGgMinShape, hi = kGgMaxShape;
  if (ratio <= GgAbsMomentRatio(lo)) return lo;
  if (ratio >= GgAbsMomentRatio(hi)) return hi;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (GgAbsMomentRatio(mid) < ratio ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void SubbandMoments::Add(double x) {
  const double a = std::abs(x);
  ++count;
  sum_abs += a;
  sum_sq += x * x;
  max_abs = std::max(max_abs, a);
}

GgModel FitGgModel(const SubbandMoments& m) {
  GgModel g;
  if (m.count <= 0 || !(m.sum_sq > 0)) return g;
  const double n = static_cast<double>(m.count);
  g.sigma = std::sqrt(m.sum_sq / n);
  g.shape = EstimateGgShape(m.sum_abs / n / g.sigma);
  return g;
}

Status DeadZoneShape::Validate() const {
  if (!(dead_zone >= 0.5 && dead_zone <= 16.0))
    return InvalidArgumentError("dead zone: dead_zone " + std::to_string(dead_zone) + " outside [0.5, 16]");
  if (!(reconstruction >= 0.0 && reconstruction <= 1.0))
    return InvalidArgumentError("dead zone: reconstruction " + std::to_string(reconstruction) + " outside [0, 1]");
  return Status::Ok();
}

NormalisedRd ExactGgQuantizerRd(double alpha, double u, const DeadZoneShape& shape) {
  const GgTails tails(alpha);
  const double z = shape.dead_zone, g = shape.reconstruction;
  double lo[3], hi[3];
  tails.At(0.0, lo);
  tails.At(z * u, hi);
  // Zero bin [-zu, zu), reconstructed at 0 (both sides).
  double distortion = 2.0 * (lo[2] - hi[2]);
  double rate = EntropyTerm(2.0 * (lo[0] - hi[0]));
  const double second_moment = lo[2];  // 1/2 (one side)
  for (int q = 1; q < 50'000'000; ++q) {
    std::copy(hi, hi + 3, lo);
    const double a = (z + q - 1) * u;
    if (lo[2] < 1e-12 * second_moment) {
      // Tail left over: its distortion is at most its second moment.
      distortion += 2.0 * lo[2];
      break;
    }
    tails.At(a + u, hi);
    const double m0 = lo[0] - hi[0], m1 = lo[1] - hi[1], m2 = lo[2] - hi[2];
    const double c = a + g * u;
    distortion += 2.0 * std::max(0.0, m2 - 2.0 * c * m1 + c * c * m0);
    rate += 2.0 * EntropyTerm(m0);
  }
  return {std::clamp(distortion, 0.0, 1.0), std::max(0.0, rate)};
}

struct GgQuantizerTables::Storage {
  DeadZoneShape shape;
  int num_shapes = 0;
  int num_steps = 0;
  std::vector<double> log_distortion;        // num_shapes x num_steps, ln D̃
  std::vector<double> rate;                  // num_shapes x num_steps, R̃ [bits]
  std::unique_ptr<std::once_flag[]> filled;  // one per shape row
  bool complete = false;                     // every row given (FromCells), fixed once shared

  // Row a is computed once; every reader of it calls this first (so its
  // writes happen before the reads). Rows are disjoint: no other sharing.
  void Ensure(int a) {
    if (complete) return;
    std::call_once(filled[static_cast<size_t>(a)], [this, a] {
      const double alpha = kGgMinShape + a * kGgShapeStep;
      for (int s = 0; s < num_steps; ++s) {
        const double u = std::exp2(kMinTableLog2Step + static_cast<double>(s) / kTableStepsPerOctave);
        const NormalisedRd rd = ExactGgQuantizerRd(alpha, u, shape);
        const size_t cell = static_cast<size_t>(a) * static_cast<size_t>(num_steps) + static_cast<size_t>(s);
        log_distortion[cell] = std::log(std::max(rd.distortion, 1e-300));
        rate[cell] = rd.rate;
      }
    });
  }
};

StatusOr<GgQuantizerTables> GgQuantizerTables::BuildLazy(const DeadZoneShape& shape) {
  RETURN_IF_ERROR(shape.Validate());
  GgQuantizerTables t;
  t.storage_ = std::make_shared<Storage>();
  Storage& st = *t.storage_;
  st.shape = shape;
  st.num_shapes = NumTableShapes();
  st.num_steps = NumTableSteps();
  const size_t cells = static_cast<size_t>(st.num_shapes) * static_cast<size_t>(st.num_steps);
  st.log_distortion.resize(cells);
  st.rate.resize(cells);
  st.filled = std::make_unique<std::once_flag[]>(static_cast<size_t>(st.num_shapes));
  return t;
}

StatusOr<GgQuantizerTables> GgQuantizerTables::Build(const DeadZoneShape& shape) {
  ASSIGN_OR_RETURN(GgQuantizerTables t, BuildLazy(shape));
  Storage& st = *t.storage_;
  // Rows are independent (the same values with any thread count); the
  // small shapes, with the longest tails, cost the most: dynamic schedule.
#pragma omp parallel for schedule(dynamic)
  for (int a = 0; a < st.num_shapes; ++a) st.Ensure(a);
  return t;
}

StatusOr<GgQuantizerTables> GgQuantizerTables::FromCells(const DeadZoneShape& shape,
                                                         std::span<const double> log_distortion,
                                                         std::span<const double> rate) {
  ASSIGN_OR_RETURN(GgQuantizerTables t, BuildLazy(shape));
  Storage& st = *t.storage_;
  const size_t cells = st.log_distortion.size();
  if (log_distortion.size() != cells || rate.size() != cells)
    return InvalidArgumentError("GG tables: " + std::to_string(log_distortion.size()) + " distortion and " +
                                std::to_string(rate.size()) + " rate cells given, not " + std::to_string(cells) + " (" +
                                std::to_string(st.num_shapes) + " shapes x " + std::to_string(st.num_steps) +
                                " steps)");
  for (size_t i = 0; i < cells; ++i)
    if (!std::isfinite(log_distortion[i]) || !std::isfinite(rate[i]))
      return InvalidArgumentError("GG tables: cell " + std::to_string(i) + " is not finite");
  std::copy(log_distortion.begin(), log_distortion.end(), st.log_distortion.begin());
  std::copy(rate.begin(), rate.end(), st.rate.begin());
  st.complete = true;
  return t;
}

GgQuantizerTables::Cells GgQuantizerTables::cells() const {
  Storage& st = *storage_;
  for (int a = 0; a < st.num_shapes; ++a) st.Ensure(a);
  return {st.log_distortion, st.rate};
}

const DeadZoneShape& GgQuantizerTables::shape() const { return storage_->shape; }

NormalisedRd GgQuantizerTables::Evaluate(double alpha, double u) const {
  Storage& st = *storage_;
  const double fa = (std::clamp(alpha, kGgMinShape, kGgMaxShape) - kGgMinShape) / kGgShapeStep;
  const int ia = std::clamp(static_cast<int>(std::floor(fa)), 0, st.num_shapes - 2);
  st.Ensure(ia);
  st.Ensure(ia + 1);
  const double ta = fa - ia;
  double l = std::max(std::log2(u), static_cast<double>(kMinLog2Step));
  // Below the table: the high-rate law from its first point.
  const double below = std::max(0.0, kMinTableLog2Step - l);
  l = std::clamp(l, static_cast<double>(kMinTableLog2Step), static_cast<double>(kMaxTableLog2Step));
  const double fs = (l - kMinTableLog2Step) * kTableStepsPerOctave;
  const int is = std::clamp(static_cast<int>(std::floor(fs)), 0, st.num_steps - 2);
  const double ts = fs - is;
  auto bilinear = [&](const std::vector<double>& v) {
    const size_t r0 = static_cast<size_t>(ia) * static_cast<size_t>(st.num_steps) + static_cast<size_t>(is);
    const size_t r1 = r0 + static_cast<size_t>(st.num_steps);
    return (1 - ta) * ((1 - ts) * v[r0] + ts * v[r0 + 1]) + ta * ((1 - ts) * v[r1] + ts * v[r1 + 1]);
  };
  NormalisedRd rd;
  rd.distortion = std::min(1.0, std::exp(bilinear(st.log_distortion) - 2.0 * kLn2 * below));
  rd.rate = std::max(0.0, bilinear(st.rate)) + below;
  return rd;
}

}  // namespace famc
