// One-dimensional curve fits used by the Bjøntegaard metric (DESIGN.md §8):
// PCHIP, Akima and the least-squares cubic polynomial of VCEG-M33.
//
// All three produce a PiecewiseCubic: a list of cubic pieces, each stored in
// the power basis of a local, normalised variable, so that evaluation and
// integration are exact closed forms (integration is analytic, no quadrature).
//
// Written by hand from the published definitions; the behaviour (not the
// code) of SciPy's PchipInterpolator / Akima1DInterpolator and numpy.polyfit
// was the reference, so that the golden BD-rates of DESIGN.md §8 (computed
// with those) are reproduced.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// A function made of cubic pieces on consecutive intervals
// [breaks[k], breaks[k+1]], k = 0 .. pieces-1. Piece k is
//   p_k(t) = c0 + c1 u + c2 u^2 + c3 u^3,  u = (t - origin_k) / scale_k.
// Outside [breaks.front(), breaks.back()] the end pieces are extended
// (polynomial extrapolation), as SciPy's interpolators do by default.
class PiecewiseCubic {
 public:
  struct Piece {
    double origin = 0;                 // t at u = 0 (same unit as t)
    double scale = 1;                  // t units per unit of u, > 0
    std::array<double, 4> coef{};      // c0..c3 in the power basis of u
  };

  PiecewiseCubic() = default;

  // Builds the cubic Hermite interpolant of values y and first derivatives d
  // (dy/dt) at strictly increasing knots x (all three of the same size >= 2).
  static StatusOr<PiecewiseCubic> Hermite(std::span<const double> x,
                                          std::span<const double> y,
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

// PCHIP: piecewise cubic Hermite with shape-preserving derivatives
// (Fritsch & Carlson 1980 monotonicity conditions, with the weighted harmonic
// mean of Fritsch & Butland 1984 at interior knots and the one-sided,
// shape-preserving three-point rule at the two ends; this is the pchip of
// MATLAB/SciPy and the JCT-VC/JVET BD-rate spreadsheets). At a local extremum
// of the data the derivative is 0, so the interpolant is monotone wherever the
// data are. Needs n >= 2 strictly increasing x; with n == 2 it is the line.
StatusOr<PiecewiseCubic> FitPchip(std::span<const double> x, std::span<const double> y);

// Akima (1970) interpolation: the derivative at knot i is the average of the
// neighbouring chord slopes weighted by the change of slope on the far side,
// t_i = (|m_{i+1} - m_i| m_{i-1} + |m_{i-1} - m_{i-2}| m_i) / (sum of weights),
// with two extra slopes extrapolated linearly at each end (m_{-1} = 2 m_0 -
// m_1, ...) and the plain mean (m_{i-1} + m_i) / 2 where both weights vanish
// (below 1e-9 of the largest weight sum, as SciPy's threshold). Reproduces
// linear data exactly. Needs n >= 2 strictly increasing x; with n == 2 it is
// the line.
StatusOr<PiecewiseCubic> FitAkima(std::span<const double> x, std::span<const double> y);

// Least-squares cubic polynomial through n >= 4 points (VCEG-M33, the
// numpy.polyfit(x, y, 3) of the classic BD scripts), valid as one piece on
// [min x, max x]. Solved by Householder QR on the Vandermonde matrix of the
// centred and scaled abscissa u = (x - mid) / half_range, which keeps the
// problem well conditioned (raw Q values near 40 dB would not be). x need not
// be sorted but must hold at least 4 distinct values.
StatusOr<PiecewiseCubic> FitCubicLeastSquares(std::span<const double> x,
                                              std::span<const double> y);

}  // namespace famc
