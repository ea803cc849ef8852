// Curve fits of the Bjøntegaard metric (DESIGN.md §8): PCHIP, Akima and the
// least-squares cubic of VCEG-M33, each a PiecewiseCubic whose integral is
// analytic. Written from the published definitions; SciPy's pchip/Akima and
// numpy.polyfit served as behaviour references (the §8 goldens use them).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// Cubic pieces on [breaks[k], breaks[k+1]]: p_k(t) = sum_i c_i u^i with
// u = (t - origin_k) / scale_k. The end pieces extend beyond the breaks.
class PiecewiseCubic {
 public:
  struct Piece {
    double origin = 0;             // t at u = 0 (same unit as t)
    double scale = 1;              // t units per unit of u, > 0
    std::array<double, 4> coef{};  // c0..c3 in the power basis of u
  };

  PiecewiseCubic() = default;

  // Cubic Hermite interpolant of values y and slopes d (dy/dt) at strictly
  // increasing knots x (all of one size >= 2).
  static StatusOr<PiecewiseCubic> Hermite(std::span<const double> x, std::span<const double> y,
                                          std::span<const double> d);

  // A single cubic valid on [lo, hi] (lo < hi), in u = (t - origin) / scale.
  static StatusOr<PiecewiseCubic> SinglePiece(double lo, double hi, const Piece& piece);

  double Evaluate(double t) const;
  double Derivative(double t) const;
  // Exact integral of the function from a to b (b < a gives the negative).
  double Integrate(double a, double b) const;

  const std::vector<double>& breaks() const { return breaks_; }
  const std::vector<Piece>& pieces() const { return pieces_; }

 private:
  size_t PieceIndex(double t) const;  // the piece that owns t (end pieces extend)

  std::vector<double> breaks_;  // size pieces_.size() + 1, strictly increasing
  std::vector<Piece> pieces_;
};

// PCHIP (Fritsch-Carlson monotone cubic Hermite as in MATLAB/SciPy pchip and
// the JCT-VC/JVET sheets): interior slopes are the weighted harmonic mean of
// Fritsch-Butland 1984, 0 at a local extremum; ends use the clipped
// three-point rule. Monotone wherever the data are. n >= 2 increasing x (n = 2:
// the line).
StatusOr<PiecewiseCubic> FitPchip(std::span<const double> x, std::span<const double> y);

// Akima 1970: t_i = (|m_{i+1} - m_i| m_{i-1} + |m_{i-1} - m_{i-2}| m_i) / (sum
// of weights) over chord slopes m, two extrapolated each end (m_{-1} = 2 m_0 -
// m_1); (m_{i-1} + m_i) / 2 where the weights sum below 1e-9 of their maximum.
// Exact on linear data. n >= 2 increasing x (n = 2: the line).
StatusOr<PiecewiseCubic> FitAkima(std::span<const double> x, std::span<const double> y);

// Least-squares cubic (VCEG-M33, numpy.polyfit(x, y, 3)) as one piece on
// [min x, max x], by Householder QR in u = (x - mid) / half_range (raw Q near
// 40 dB would be ill conditioned). x in any order, >= 4 distinct values.
StatusOr<PiecewiseCubic> FitCubicLeastSquares(std::span<const double> x, std::span<const double> y);

}  // namespace famc
