#include "bench/runner/interpolation.h"

#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

// Slow oracle for Integrate: composite Simpson with many panels on
// Evaluate. Per piece the integrand is a cubic, for which Simpson is exact, so
// only rounding separates the two when the panels do not straddle a break.
double SimpsonIntegral(const PiecewiseCubic& f, double a, double b, int panels = 20000) {
  const double h = (b - a) / panels;
  double s = f.Evaluate(a) + f.Evaluate(b);
  for (int i = 1; i < panels; ++i) s += f.Evaluate(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

// Slow oracle for the cubic fit: the least-squares solution makes the
// residual orthogonal to 1, x, x^2, x^3 (normal equations).
void CheckNormalEquations(const PiecewiseCubic& f, const std::vector<double>& x, const std::vector<double>& y) {
  for (int k = 0; k < 4; ++k) {
    double dot = 0, scale = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - f.Evaluate(x[i]);
      dot += r * std::pow(x[i] - 2.0, k);
      scale += std::abs(y[i] * std::pow(x[i] - 2.0, k));
    }
    CHECK(std::abs(dot) <= 1e-12 * scale);
  }
}

const std::vector<double> kX = {0.0, 0.4, 1.5, 2.0, 3.7, 4.1, 6.0};
const std::vector<double> kMonotoneY = {1.0, 1.1, 3.0, 3.0, 7.5, 7.6, 12.0};
const std::vector<double> kWigglyY = {0.0, 2.0, -1.0, 0.5, 3.0, 2.9, -2.0};

}  // namespace

TEST_CASE("interpolation: PCHIP reproduces the data and is C1", "[runner]") {
  for (const auto* y : {&kMonotoneY, &kWigglyY}) {
    auto f = FitPchip(kX, *y);
    REQUIRE(f.ok());
    for (size_t i = 0; i < kX.size(); ++i) CHECK(f->Evaluate(kX[i]) == Approx((*y)[i]).margin(1e-14));
    for (size_t i = 1; i + 1 < kX.size(); ++i) {
      CHECK(f->Derivative(kX[i] - 1e-9) == Approx(f->Derivative(kX[i] + 1e-9)).margin(1e-6));
    }
  }
}

TEST_CASE("interpolation: PCHIP is monotone on monotone data and flat at extrema", "[runner]") {
  auto f = FitPchip(kX, kMonotoneY);
  REQUIRE(f.ok());
  double prev = f->Evaluate(kX.front());
  for (int i = 1; i <= 6000; ++i) {
    const double v = f->Evaluate(kX.front() + (kX.back() - kX.front()) * i / 6000.0);
    CHECK(v >= prev - 1e-14);
    prev = v;
  }
  // A repeated value (3.0, 3.0) makes that piece flat: no overshoot.
  for (int i = 0; i <= 100; ++i) CHECK(f->Evaluate(1.5 + 0.5 * i / 100.0) == Approx(3.0).margin(1e-14));
  // At a local extremum of the data the derivative is zero.
  auto g = FitPchip(kX, kWigglyY);
  REQUIRE(g.ok());
  CHECK(g->Derivative(0.4) == Approx(0.0).margin(1e-14));
  CHECK(g->Derivative(1.5) == Approx(0.0).margin(1e-14));
}

TEST_CASE("interpolation: PCHIP derivatives follow the weighted harmonic mean and end rule", "[runner]") {
  // Hand computation for x = 0, 1, 3 and y = 0, 1, 5: h = 1, 2; m = 1, 2.
  // Interior: w1 = 2*2 + 1 = 5 (on m0), w2 = 2 + 2*1 = 4 (on m1):
  //   d1 = 9 / (5/1 + 4/2) = 9/7.
  // Left end: ((2*1 + 2)*1 - 1*2) / 3 = 2/3. Right end:
  //   ((2*2 + 1)*2 - 2*1) / 3 = 8/3.
  const std::vector<double> x = {0, 1, 3}, y = {0, 1, 5};
  auto f = FitPchip(x, y);
  REQUIRE(f.ok());
  CHECK(f->Derivative(0.0) == Approx(2.0 / 3.0).epsilon(1e-13));
  CHECK(f->Derivative(1.0) == Approx(9.0 / 7.0).epsilon(1e-13));
  CHECK(f->Derivative(3.0) == Approx(8.0 / 3.0).epsilon(1e-13));
  // Two points: the line.
  auto line = FitPchip(std::vector<double>{1, 3}, std::vector<double>{2, 6});
  REQUIRE(line.ok());
  CHECK(line->Evaluate(2.2) == Approx(4.4).epsilon(1e-14));
}

TEST_CASE("interpolation: Akima reproduces linear data and the data points", "[runner]") {
  std::vector<double> lin;
  for (double xi : kX) lin.push_back(3.0 - 0.75 * xi);
  auto f = FitAkima(kX, lin);
  REQUIRE(f.ok());
  for (int i = 0; i <= 200; ++i) {
    const double t = -1.0 + 8.0 * i / 200.0;  // also the extrapolated ends
    CHECK(f->Evaluate(t) == Approx(3.0 - 0.75 * t).margin(1e-12));
  }
  auto g = FitAkima(kX, kWigglyY);
  REQUIRE(g.ok());
  for (size_t i = 0; i < kX.size(); ++i) CHECK(g->Evaluate(kX[i]) == Approx(kWigglyY[i]).margin(1e-14));
  // Akima's locality: changing the last point leaves pieces 3 knots away alone.
  std::vector<double> y2 = kWigglyY;
  y2.back() = 10.0;
  auto h = FitAkima(kX, y2);
  REQUIRE(h.ok());
  CHECK(h->Evaluate(1.0) == g->Evaluate(1.0));
  CHECK(h->Evaluate(5.0) != Approx(g->Evaluate(5.0)));
}

TEST_CASE("interpolation: Akima derivative matches the hand formula", "[runner]") {
  // x = 0..4, y = 0, 1, 1, 3, 6: slopes m = 1, 0, 2, 3; extended m_-1 = 2,
  // m_-2 = 3, m_4 = 4, m_5 = 5. At knot 2 (between m1 = 0 and m2 = 2):
  // w_right = |m3 - m2| = 1, w_left = |m1 - m0| = 1 -> (1*0 + 1*2) / 2 = 1.
  // At knot 0: w_right = |m1 - m0| = 1, w_left = |m_-1 - m_-2| = 1 -> (2 + 1)/2.
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {0, 1, 1, 3, 6};
  auto f = FitAkima(x, y);
  REQUIRE(f.ok());
  CHECK(f->Derivative(2.0) == Approx(1.0).epsilon(1e-13));
  CHECK(f->Derivative(0.0) == Approx(1.5).epsilon(1e-13));
}

TEST_CASE("interpolation: cubic least squares reproduces an exact cubic", "[runner]") {
  auto cubic = [](double t) { return 0.3 * t * t * t - 2.0 * t * t + 0.5 * t + 40.0; };
  std::vector<double> x = {34.851, 40.037, 36.845, 38.615, 35.5, 39.2};  // unsorted, ~40 dB
  std::vector<double> y;
  for (double xi : x) y.push_back(cubic(xi));
  auto f = FitCubicLeastSquares(x, y);
  REQUIRE(f.ok());
  CHECK(f->breaks().front() == 34.851);
  CHECK(f->breaks().back() == 40.037);
  for (int i = 0; i <= 50; ++i) {
    const double t = 34.0 + 7.0 * i / 50.0;
    CHECK(f->Evaluate(t) == Approx(cubic(t)).epsilon(1e-10));
  }
}

TEST_CASE("interpolation: cubic least squares satisfies the normal equations", "[runner]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<double> x, y;
  for (int i = 0; i < 12; ++i) {
    x.push_back(0.37 * i);
    y.push_back(std::sin(x.back()) + noise(rng));
  }
  auto f = FitCubicLeastSquares(x, y);
  REQUIRE(f.ok());
  CheckNormalEquations(*f, x, y);
  // Fewer than 4 distinct abscissae is rank deficient.
  const std::vector<double> x3 = {1, 2, 3, 3, 2}, y3 = {1, 2, 3, 4, 5};
  auto bad = FitCubicLeastSquares(x3, y3);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.status().message(), Catch::Contains("4 distinct"));
  CHECK_FALSE(FitCubicLeastSquares(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2, 3}).ok());
}

TEST_CASE("interpolation: analytic integral agrees with Simpson on every fit", "[runner]") {
  std::vector<StatusOr<PiecewiseCubic>> fits;
  fits.push_back(FitPchip(kX, kWigglyY));
  fits.push_back(FitAkima(kX, kWigglyY));
  fits.push_back(FitCubicLeastSquares(kX, kWigglyY));
  for (const auto& f : fits) {
    REQUIRE(f.ok());
    // Panels aligned with no break: the per-panel error is only rounding,
    // but a panel that straddles a break sees a non-smooth integrand; 20000
    // panels keep that below 1e-9.
    for (auto [a, b] : {std::pair{0.0, 6.0}, std::pair{0.3, 4.05}, std::pair{1.6, 1.9}, std::pair{-0.5, 6.5}}) {
      CHECK(f->Integrate(a, b) == Approx(SimpsonIntegral(*f, a, b)).margin(1e-9));
      CHECK(f->Integrate(b, a) == Approx(-f->Integrate(a, b)).margin(1e-15));
    }
  }
}

TEST_CASE("interpolation: refuses unsorted, short and non-finite input", "[runner]") {
  CHECK_FALSE(FitPchip(std::vector<double>{0, 2, 1}, std::vector<double>{0, 1, 2}).ok());
  CHECK_FALSE(FitPchip(std::vector<double>{0, 0}, std::vector<double>{0, 1}).ok());
  CHECK_FALSE(FitAkima(std::vector<double>{1}, std::vector<double>{1}).ok());
  CHECK_FALSE(FitPchip(std::vector<double>{0, NAN}, std::vector<double>{0, 1}).ok());
  CHECK_FALSE(FitAkima(std::vector<double>{0, 1, 2}, std::vector<double>{0, 1}).ok());
}
