#include "bench/runner/bdrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>

#include "bench/runner/interpolation.h"

namespace famc {
namespace {

std::string Num(double v, const char* fmt = "%.6g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// A curve after validation, sorted by rate: log10(rate) and Q, both strictly
// increasing.
struct PreparedCurve {
  std::vector<double> log_rate;
  std::vector<double> quality;
};

StatusOr<PreparedCurve> Prepare(std::span<const RdPoint> points, ValueKind kind, BdMethod method,
                                const std::string& name) {
  if (points.size() < MinPointsFor(method)) {
    return InvalidArgumentError(name + ": " + std::to_string(points.size()) + " RD points, the " +
                                BdMethodName(method) + " BD fit needs at least " +
                                std::to_string(MinPointsFor(method)));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const RdPoint& p = points[i];
    if (!std::isfinite(p.rate) || !std::isfinite(p.value)) {
      return InvalidArgumentError(DescribePoint(name, points, i) + ": not finite");
    }
    if (!(p.rate > 0)) return InvalidArgumentError(DescribePoint(name, points, i) + ": rate must be > 0");
    if (kind == ValueKind::kError && !(p.value > 0)) {
      return InvalidArgumentError(DescribePoint(name, points, i) +
                                  ": an error value must be > 0 (it is mapped to -10*log10(error))");
    }
  }
  // Sort indices, not points, so messages can still name the original line
  // or index; stable so equal rates report in input order.
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return points[a].rate < points[b].rate; });
  PreparedCurve c;
  for (size_t k = 0; k < order.size(); ++k) {
    const RdPoint& p = points[order[k]];
    // Monotonicity is checked on Q so one rule covers both value kinds.
    const double q = QualityOf(p.value, kind);
    if (k > 0) {
      const RdPoint& prev = points[order[k - 1]];
      const std::string both =
          DescribePoint(name, points, order[k]) + " and " + DescribePoint(name, points, order[k - 1]);
      if (p.rate == prev.rate && p.value == prev.value) {
        return InvalidArgumentError("duplicate RD point: " + both);
      }
      if (p.rate == prev.rate) {
        return InvalidArgumentError("two RD points with the same rate: " + both);
      }
      if (!(q > c.quality.back())) {
        return InvalidArgumentError("non-monotone RD points: " + both + ": sorted by rate, the " +
                                    (kind == ValueKind::kError ? "error must decrease" : "quality must increase") +
                                    " strictly with the rate");
      }
    }
    c.log_rate.push_back(std::log10(p.rate));
    c.quality.push_back(q);
  }
  return c;
}

StatusOr<PiecewiseCubic> Fit(BdMethod method, std::span<const double> x, std::span<const double> y) {
  switch (method) {
    case BdMethod::kPchip:
      return FitPchip(x, y);
    case BdMethod::kCubic:
      return FitCubicLeastSquares(x, y);
    case BdMethod::kAkima:
      return FitAkima(x, y);
  }
  return InternalError("unknown BdMethod");
}

// Sampled check (256 intervals) that a fit rises on [lo, hi]. Both fitted
// directions (log-rate vs Q, Q vs log-rate) should increase; a fit that does
// not is the known failure of the cubic polynomial on irregular curves.
bool RisesOn(const PiecewiseCubic& f, double lo, double hi) {
  constexpr int kSamples = 256;
  double prev = f.Evaluate(lo);
  for (int i = 1; i <= kSamples; ++i) {
    const double v = f.Evaluate(lo + (hi - lo) * i / kSamples);
    if (v < prev) return false;
    prev = v;
  }
  return true;
}

struct AxisOverlap {
  double lo, hi, fraction;
};

// Both inputs are sorted ascending. The union length is the span covering
// both ranges, which is their union whenever they overlap.
AxisOverlap Overlap(std::span<const double> a, std::span<const double> b) {
  const double lo = std::max(a.front(), b.front());
  const double hi = std::min(a.back(), b.back());
  const double union_len = std::max(a.back(), b.back()) - std::min(a.front(), b.front());
  const double fraction = hi > lo && union_len > 0 ? (hi - lo) / union_len : 0.0;
  return {lo, hi, fraction};
}

std::string Percent(double fraction) { return Num(100 * fraction, "%.1f") + " %"; }

}  // namespace

const char* BdMethodName(BdMethod method) {
  switch (method) {
    case BdMethod::kPchip:
      return "pchip";
    case BdMethod::kCubic:
      return "cubic";
    case BdMethod::kAkima:
      return "akima";
  }
  return "?";
}

StatusOr<BdMethod> ParseBdMethod(std::string_view name) {
  for (BdMethod m : {BdMethod::kPchip, BdMethod::kCubic, BdMethod::kAkima}) {
    if (name == BdMethodName(m)) return m;
  }
  return InvalidArgumentError("unknown BD method \"" + std::string(name) + "\" (expected pchip, cubic or akima)");
}

size_t MinPointsFor(BdMethod method) { return method == BdMethod::kCubic ? 4 : 2; }

Status BdOptions::Validate() const {
  if (!(warn_overlap_below >= 0 && warn_overlap_below <= 1)) {
    return InvalidArgumentError("BdOptions.warn_overlap_below must be in [0, 1], got " + Num(warn_overlap_below));
  }
  return Status::Ok();
}

StatusOr<BdResult> ComputeBdRate(std::span<const RdPoint> anchor, std::span<const RdPoint> test, ValueKind kind,
                                 BdMethod method, const BdOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(const PreparedCurve a, Prepare(anchor, kind, method, options.anchor_name));
  ASSIGN_OR_RETURN(const PreparedCurve t, Prepare(test, kind, method, options.test_name));
  const char* mname = BdMethodName(method);
  BdResult r;

  // BD-rate: log10(rate) as a function of Q over the Q overlap. Outside the
  // overlap one curve would be extrapolated, which BD never does.
  const AxisOverlap q = Overlap(a.quality, t.quality);
  if (!(q.hi > q.lo)) {
    return InvalidArgumentError("BD-rate undefined: the quality ranges do not overlap (" + options.anchor_name +
                                ": Q " + Num(a.quality.front()) + " .. " + Num(a.quality.back()) + ", " +
                                options.test_name + ": Q " + Num(t.quality.front()) + " .. " + Num(t.quality.back()) +
                                ")");
  }
  r.overlap_fraction = q.fraction;
  ASSIGN_OR_RETURN(const PiecewiseCubic fa, Fit(method, a.quality, a.log_rate));
  ASSIGN_OR_RETURN(const PiecewiseCubic ft, Fit(method, t.quality, t.log_rate));
  // Mean horizontal gap in log10(rate); 10^gap is the rate ratio.
  const double mean_dx = (ft.Integrate(q.lo, q.hi) - fa.Integrate(q.lo, q.hi)) / (q.hi - q.lo);
  r.bd_rate_percent = (std::pow(10.0, mean_dx) - 1) * 100;
  if (q.fraction < options.warn_overlap_below) {
    r.warnings.push_back("quality ranges overlap by only " + Percent(q.fraction) + " of their union (below " +
                         Percent(options.warn_overlap_below) + "): BD-rate rests on part of the curves");
  }
  for (const auto& [f, name] : {std::pair{&fa, &options.anchor_name}, std::pair{&ft, &options.test_name}}) {
    if (!RisesOn(*f, q.lo, q.hi)) {
      r.warnings.push_back("the " + std::string(mname) + " fit of log-rate vs quality of " + *name +
                           " is not monotone on the overlap: BD-rate may mislead (try pchip)");
    }
  }

  // BD-quality: Q as a function of log10(rate) over the log-rate overlap.
  // BD-quality: a large gain can leave the rate ranges disjoint while BD-rate
  // is well defined, so this half degrades to NaN with a warning instead of
  // failing the whole comparison.
  const AxisOverlap x = Overlap(a.log_rate, t.log_rate);
  r.rate_overlap_fraction = x.fraction;
  if (!(x.hi > x.lo)) {
    r.bd_quality = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back("BD-quality undefined: the rate ranges do not overlap");
    return r;
  }
  ASSIGN_OR_RETURN(const PiecewiseCubic ga, Fit(method, a.log_rate, a.quality));
  ASSIGN_OR_RETURN(const PiecewiseCubic gt, Fit(method, t.log_rate, t.quality));
  r.bd_quality = (gt.Integrate(x.lo, x.hi) - ga.Integrate(x.lo, x.hi)) / (x.hi - x.lo);
  if (x.fraction < options.warn_overlap_below) {
    r.warnings.push_back("rate ranges overlap by only " + Percent(x.fraction) + " of their union (log10 axis; below " +
                         Percent(options.warn_overlap_below) + "): BD-quality rests on part of the curves");
  }
  for (const auto& [g, name] : {std::pair{&ga, &options.anchor_name}, std::pair{&gt, &options.test_name}}) {
    if (!RisesOn(*g, x.lo, x.hi)) {
      r.warnings.push_back("the " + std::string(mname) + " fit of quality vs log-rate of " + *name +
                           " is not monotone on the overlap: BD-quality may mislead (try pchip)");
    }
  }
  return r;
}

StatusOr<BdAverage> AverageBdRates(std::span<const SequenceBdResult> per_sequence) {
  if (per_sequence.empty()) return InvalidArgumentError("BD average: no sequence");
  std::set<std::string> seen;
  BdAverage avg;
  double sum_rate = 0, sum_quality = 0;
  for (const SequenceBdResult& s : per_sequence) {
    // A repeated name would weight one sequence twice in the mean.
    if (!seen.insert(s.sequence).second) {
      return InvalidArgumentError("BD average: sequence \"" + s.sequence +
                                  "\" appears twice (average one BD figure per sequence)");
    }
    if (!std::isfinite(s.result.bd_rate_percent)) {
      return InvalidArgumentError("BD average: sequence \"" + s.sequence + "\" has a non-finite BD-rate");
    }
    sum_rate += s.result.bd_rate_percent;
    sum_quality += s.result.bd_quality;  // NaN propagates, as documented
    for (const std::string& w : s.result.warnings) avg.warnings.push_back(s.sequence + ": " + w);
  }
  avg.sequences = per_sequence.size();
  avg.bd_rate_percent = sum_rate / static_cast<double>(avg.sequences);
  avg.bd_quality = sum_quality / static_cast<double>(avg.sequences);
  return avg;
}

}  // namespace famc
