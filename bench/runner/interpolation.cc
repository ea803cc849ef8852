#include "bench/runner/interpolation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace famc {
namespace {

Status CheckKnots(std::span<const double> x, std::span<const double> y, size_t min_points, const char* what) {
  if (x.size() != y.size()) {
    return InvalidArgumentError(std::string(what) + ": " + std::to_string(x.size()) + " abscissae but " +
                                std::to_string(y.size()) + " values");
  }
  if (x.size() < min_points) {
    return InvalidArgumentError(std::string(what) + ": needs at least " + std::to_string(min_points) + " points, got " +
                                std::to_string(x.size()));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      return InvalidArgumentError(std::string(what) + ": point " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      return InvalidArgumentError(std::string(what) + ": abscissae must increase strictly (point " + std::to_string(i) +
                                  ")");
    }
  }
  return Status::Ok();
}

// -1, 0 or +1; PCHIP compares signs of slopes, and a zero slope has its own
// class (it forces a flat derivative).
int Sign(double v) { return (v > 0) - (v < 0); }

// SciPy/MATLAB end rule: the three-point non-centred estimate, clipped so the
// end piece does not overshoot (Fritsch-Carlson region).
double PchipEndSlope(double h0, double h1, double m0, double m1) {
  double d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
  if (Sign(d) != Sign(m0)) {
    d = 0;
  } else if (Sign(m0) != Sign(m1) && std::abs(d) > 3 * std::abs(m0)) {
    d = 3 * m0;
  }
  return d;
}

}  // namespace

StatusOr<PiecewiseCubic> PiecewiseCubic::Hermite(std::span<const double> x, std::span<const double> y,
                                                 std::span<const double> d) {
  RETURN_IF_ERROR(CheckKnots(x, y, 2, "Hermite interpolant"));
  if (d.size() != x.size()) {
    return InvalidArgumentError("Hermite interpolant: " + std::to_string(d.size()) + " derivatives for " +
                                std::to_string(x.size()) + " knots");
  }
  // Each piece uses u = (t - x_k) / h in [0, 1]; the Hermite basis expanded
  // in powers of u gives the coefficients below.
  PiecewiseCubic f;
  f.breaks_.assign(x.begin(), x.end());
  for (size_t k = 0; k + 1 < x.size(); ++k) {
    const double h = x[k + 1] - x[k];
    const double dy = y[k + 1] - y[k];
    Piece p;
    p.origin = x[k];
    p.scale = h;
    p.coef = {y[k], h * d[k], 3 * dy - 2 * h * d[k] - h * d[k + 1], -2 * dy + h * d[k] + h * d[k + 1]};
    f.pieces_.push_back(p);
  }
  return f;
}

StatusOr<PiecewiseCubic> PiecewiseCubic::SinglePiece(double lo, double hi, const Piece& piece) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    return InvalidArgumentError("cubic piece: empty or non-finite interval [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  if (!(piece.scale > 0)) return InvalidArgumentError("cubic piece: scale must be > 0");
  PiecewiseCubic f;
  f.breaks_ = {lo, hi};
  f.pieces_ = {piece};
  return f;
}

size_t PiecewiseCubic::PieceIndex(double t) const {
  // breaks_[1 .. size-2] are the interior boundaries; t on a boundary belongs
  // to the piece on its right (both pieces agree there anyway).
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, t);
  return static_cast<size_t>(it - (breaks_.begin() + 1));
}

double PiecewiseCubic::Evaluate(double t) const {
  const Piece& p = pieces_[PieceIndex(t)];
  const double u = (t - p.origin) / p.scale;
  return p.coef[0] + u * (p.coef[1] + u * (p.coef[2] + u * p.coef[3]));
}

double PiecewiseCubic::Derivative(double t) const {
  const Piece& p = pieces_[PieceIndex(t)];
  const double u = (t - p.origin) / p.scale;
  return (p.coef[1] + u * (2 * p.coef[2] + u * 3 * p.coef[3])) / p.scale;
}

// Sums the closed-form integral of each piece over its share of [a, b]; the
// end pieces own (-inf, breaks[1]] and [breaks[n-2], +inf) so extrapolated
// ranges are integrated consistently with Evaluate.
double PiecewiseCubic::Integrate(double a, double b) const {
  if (a > b) return -Integrate(b, a);
  double total = 0;
  for (size_t k = 0; k < pieces_.size(); ++k) {
    const double lo = k == 0 ? -std::numeric_limits<double>::infinity() : breaks_[k];
    const double hi = k + 1 == pieces_.size() ? std::numeric_limits<double>::infinity() : breaks_[k + 1];
    const double from = std::max(a, lo);
    const double to = std::min(b, hi);
    if (!(to > from)) continue;
    const Piece& p = pieces_[k];
    // Antiderivative in u; dt = scale du.
    auto prim = [&p](double u) {
      return u * (p.coef[0] + u * (p.coef[1] / 2 + u * (p.coef[2] / 3 + u * p.coef[3] / 4)));
    };
    total += p.scale * (prim((to - p.origin) / p.scale) - prim((from - p.origin) / p.scale));
  }
  return total;
}

StatusOr<PiecewiseCubic> FitPchip(std::span<const double> x, std::span<const double> y) {
  RETURN_IF_ERROR(CheckKnots(x, y, 2, "PCHIP"));
  const size_t n = x.size();
  std::vector<double> h(n - 1), m(n - 1), d(n);
  for (size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    m[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) {
    d[0] = d[1] = m[0];  // the three-point end rule needs 3 knots
  } else {
    for (size_t k = 1; k + 1 < n; ++k) {
      if (Sign(m[k - 1]) != Sign(m[k]) || m[k - 1] == 0 || m[k] == 0) {
        d[k] = 0;  // local extremum or flat: keeps the interpolant monotone
      } else {
        // Fritsch-Butland weights: the slope of the shorter interval counts
        // more, which keeps d within the Fritsch-Carlson monotone region.
        const double w1 = 2 * h[k] + h[k - 1];
        const double w2 = h[k] + 2 * h[k - 1];
        d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
      }
    }
    d[0] = PchipEndSlope(h[0], h[1], m[0], m[1]);
    d[n - 1] = PchipEndSlope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
  }
  return PiecewiseCubic::Hermite(x, y, d);
}

StatusOr<PiecewiseCubic> FitAkima(std::span<const double> x, std::span<const double> y) {
  RETURN_IF_ERROR(CheckKnots(x, y, 2, "Akima"));
  const size_t n = x.size();
  if (n == 2) {
    // The slope extrapolation below needs two chords; with one, every
    // extended slope equals it and Akima reduces to the line.
    const double s = (y[1] - y[0]) / (x[1] - x[0]);
    const double d[2] = {s, s};
    return PiecewiseCubic::Hermite(x, y, d);
  }
  // ms[j + 2] holds chord slope m_j for j = -2 .. n (two extrapolated each side).
  std::vector<double> ms(n + 3);
  for (size_t k = 0; k + 1 < n; ++k) ms[k + 2] = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
  ms[1] = 2 * ms[2] - ms[3];
  ms[0] = 2 * ms[1] - ms[2];
  ms[n + 1] = 2 * ms[n] - ms[n - 1];
  ms[n + 2] = 2 * ms[n + 1] - ms[n];
  std::vector<double> w_right(n), w_left(n);
  double w_max = 0;
  for (size_t i = 0; i < n; ++i) {
    // Knot i sits between slopes m_{i-1} = ms[i+1] and m_i = ms[i+2].
    w_right[i] = std::abs(ms[i + 3] - ms[i + 2]);
    w_left[i] = std::abs(ms[i + 1] - ms[i]);
    w_max = std::max(w_max, w_right[i] + w_left[i]);
  }
  std::vector<double> d(n);
  for (size_t i = 0; i < n; ++i) {
    const double sum = w_right[i] + w_left[i];
    if (sum > 1e-9 * w_max) {
      d[i] = (w_right[i] * ms[i + 1] + w_left[i] * ms[i + 2]) / sum;
    } else {
      d[i] = 0.5 * (ms[i + 1] + ms[i + 2]);
    }
  }
  return PiecewiseCubic::Hermite(x, y, d);
}

StatusOr<PiecewiseCubic> FitCubicLeastSquares(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) {
    return InvalidArgumentError("cubic fit: " + std::to_string(x.size()) + " abscissae but " +
                                std::to_string(y.size()) + " values");
  }
  const size_t n = x.size();
  if (n < 4) {
    return InvalidArgumentError("cubic fit: needs at least 4 points, got " + std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      return InvalidArgumentError("cubic fit: point " + std::to_string(i) + " is not finite");
    }
  }
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) return InvalidArgumentError("cubic fit: all abscissae are equal");
  // Mapping x to [-1, 1] keeps the Vandermonde columns of similar size: with
  // raw Q ~ 40 dB the u^3 column would be ~6e4 times the constant one.
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);

  // Householder QR of the n x 4 Vandermonde matrix A (column-major), applied
  // to b alongside; then back substitution R c = Q^T b.
  std::vector<double> a(n * 4), b(y.begin(), y.end());
  for (size_t i = 0; i < n; ++i) {
    const double u = (x[i] - mid) / half;
    a[i] = 1;
    a[n + i] = u;
    a[2 * n + i] = u * u;
    a[3 * n + i] = u * u * u;
  }
  std::array<double, 4> r_diag{};
  for (size_t j = 0; j < 4; ++j) {
    double* col = &a[j * n];
    double norm = 0;
    for (size_t i = j; i < n; ++i) norm += col[i] * col[i];
    norm = std::sqrt(norm);
    // Columns of the scaled Vandermonde matrix have norms of order sqrt(n);
    // a pivot below 1e-10 of that means fewer than 4 distinct abscissae.
    if (norm < 1e-10 * std::sqrt(static_cast<double>(n))) {
      return InvalidArgumentError("cubic fit: needs at least 4 distinct abscissae");
    }
    const double alpha = col[j] > 0 ? -norm : norm;
    col[j] -= alpha;                         // v = x - alpha e_j, stored in place
    const double vtv = -2 * alpha * col[j];  // |v|^2 = 2 norm (norm + |x_j|)
    r_diag[j] = alpha;
    auto reflect = [&](double* target) {
      double dot = 0;
      for (size_t i = j; i < n; ++i) dot += col[i] * target[i];
      const double f = 2 * dot / vtv;
      for (size_t i = j; i < n; ++i) target[i] -= f * col[i];
    };
    for (size_t k = j + 1; k < 4; ++k) reflect(&a[k * n]);
    reflect(b.data());
  }
  // QR rather than the normal equations: those square the condition number.
  std::array<double, 4> c{};
  for (size_t jj = 4; jj-- > 0;) {
    double s = b[jj];
    for (size_t k = jj + 1; k < 4; ++k) s -= a[k * n + jj] * c[k];
    c[jj] = s / r_diag[jj];
  }
  PiecewiseCubic::Piece piece;
  piece.origin = mid;
  piece.scale = half;
  piece.coef = c;
  return PiecewiseCubic::SinglePiece(lo, hi, piece);
}

}  // namespace famc
