#include "codec/signal/residual_quantizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

std::vector<double> RandomValues(size_t n, double lo, double hi, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("residual_quantizer: FAMC DCT levels, peak error and monotonicity", "[residual]") {
  std::vector<double> v = RandomValues(2000, -37.0, 51.0, 1);
  v.push_back(-51.5);  // the largest magnitude is negative
  for (int bits = 1; bits <= 16; ++bits) {
    INFO("bits = " << bits);
    auto q = FamcDctQuantizer::Fit(AllValues(v), bits);
    REQUIRE(q.ok());
    CHECK(q->max_abs() == 51.5);
    const int32_t levels = (1 << bits) - 1;
    CHECK(q->max_level() == levels);
    CHECK(q->step() == Approx(51.5 / levels));
    std::vector<int32_t> lv(v.size());
    REQUIRE(QuantizeAll(*q, AllValues(v), lv).ok());
    std::vector<double> back(v.size());
    REQUIRE(DequantizeAll(*q, lv, back).ok());
    for (size_t i = 0; i < v.size(); ++i) {
      REQUIRE(std::abs(lv[i]) <= levels);
      REQUIRE(std::abs(v[i] - back[i]) <= q->step() / 2 * (1 + 1e-12));
      REQUIRE(q->QuantizeValue(-v[i]) == -lv[i]);  // halves away from zero: odd
    }
    CHECK(q->QuantizeValue(-51.5) == -levels);
    CHECK(q->DequantizeValue(-levels) == Approx(-51.5));
    // Sorted inputs give non-decreasing levels and reconstructions.
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 1; i < sorted.size(); ++i) {
      REQUIRE(q->QuantizeValue(sorted[i - 1]) <= q->QuantizeValue(sorted[i]));
      REQUIRE(q->DequantizeValue(q->QuantizeValue(sorted[i - 1])) <= q->DequantizeValue(q->QuantizeValue(sorted[i])));
    }
    // Values past max_abs (a decoder-side rounded max) saturate.
    CHECK(q->QuantizeValue(1e9) == levels);
  }
  // The decoder rebuilds the same quantizer from the sent parameters.
  auto enc = FamcDctQuantizer::Fit(AllValues(v), 9);
  auto dec = FamcDctQuantizer::FromParameters(enc->max_abs(), enc->bits());
  REQUIRE(dec.ok());
  for (int32_t l = -511; l <= 511; ++l) REQUIRE(dec->DequantizeValue(l) == enc->DequantizeValue(l));
}

TEST_CASE("residual_quantizer: FAMC DCT degenerate and bad input", "[residual]") {
  const std::vector<double> zeros(50, 0.0);
  auto q = FamcDctQuantizer::Fit(AllValues(zeros), 8);
  REQUIRE(q.ok());
  CHECK(q->max_abs() == 0.0);
  CHECK(q->step() == 0.0);
  CHECK(q->QuantizeValue(0.0) == 0);
  CHECK(q->DequantizeValue(0) == 0.0);
  auto empty = FamcDctQuantizer::Fit(AllValues({}), 8);
  REQUIRE(empty.ok());
  CHECK(empty->max_abs() == 0.0);

  std::vector<double> bad = {1.0, 2.0, kNaN};
  const auto s = FamcDctQuantizer::Fit(AllValues(bad), 8);
  REQUIRE_FALSE(s.ok());
  CHECK(s.status().code() == StatusCode::kInvalidArgument);
  CHECK(s.status().message().find("value 2") != std::string::npos);
  bad[2] = -kInf;
  CHECK_FALSE(FamcDctQuantizer::Fit(AllValues(bad), 8).ok());
  CHECK_FALSE(FamcDctQuantizer::Fit(AllValues(zeros), 0).ok());
  CHECK_FALSE(FamcDctQuantizer::Fit(AllValues(zeros), 31).ok());
  CHECK_FALSE(FamcDctQuantizer::FromParameters(-1.0, 8).ok());
  CHECK_FALSE(FamcDctQuantizer::FromParameters(kNaN, 8).ok());
  CHECK_FALSE(FamcDctQuantizer::FromParameters(kInf, 8).ok());
  // The checked batch path rejects NaN even with a valid quantizer.
  auto good = FamcDctQuantizer::FromParameters(4.0, 8);
  REQUIRE(good.ok());
  std::vector<int32_t> out(3);
  bad[2] = kNaN;
  CHECK(QuantizeAll(*good, AllValues(bad), out).message().find("value 2") != std::string::npos);
  std::vector<int32_t> short_out(2);
  CHECK_FALSE(QuantizeAll(*good, AllValues(bad), short_out).ok());
}

TEST_CASE("residual_quantizer: FAMC Lift range, peak error and monotonicity", "[residual]") {
  std::vector<double> v = RandomValues(3000, -3.0, 7.0, 2);
  const double lo = *std::min_element(v.begin(), v.end());
  const double hi = *std::max_element(v.begin(), v.end());
  for (int bits = 1; bits <= 16; ++bits) {
    INFO("bits = " << bits);
    auto q = FamcLiftQuantizer::Fit(AllValues(v), bits);
    REQUIRE(q.ok());
    CHECK(q->min() == lo);
    CHECK(q->max() == hi);
    const int32_t levels = (1 << bits) - 1;
    CHECK(q->QuantizeValue(lo) == 0);
    CHECK(q->QuantizeValue(hi) == levels);
    CHECK(q->DequantizeValue(0) == lo);
    CHECK(q->DequantizeValue(levels) == Approx(hi));
    std::vector<int32_t> lv(v.size());
    REQUIRE(QuantizeAll(*q, AllValues(v), lv).ok());
    for (size_t i = 0; i < v.size(); ++i) {
      REQUIRE(lv[i] >= 0);
      REQUIRE(lv[i] <= levels);
      REQUIRE(std::abs(q->DequantizeValue(lv[i]) - v[i]) <= q->step() / 2 * (1 + 1e-9));
    }
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 1; i < sorted.size(); ++i) REQUIRE(q->QuantizeValue(sorted[i - 1]) <= q->QuantizeValue(sorted[i]));
    // Outside the range (a decoder's float32-rounded range): clamped.
    CHECK(q->QuantizeValue(lo - 1) == 0);
    CHECK(q->QuantizeValue(hi + 1) == levels);
  }
  // Peak error shrinks by 2 per bit (the RD knob works).
  auto q4 = FamcLiftQuantizer::Fit(AllValues(v), 4);
  auto q5 = FamcLiftQuantizer::Fit(AllValues(v), 5);
  CHECK(q5->step() < q4->step() * 0.52);
}

TEST_CASE("residual_quantizer: FAMC Lift zero-on-grid fit covers the range with 0 as a level", "[residual]") {
  std::vector<double> v = RandomValues(3000, -3.0, 7.0, 5);
  const double lo = *std::min_element(v.begin(), v.end());
  const double hi = *std::max_element(v.begin(), v.end());
  for (int bits = 2; bits <= 16; ++bits) {
    INFO("bits = " << bits);
    auto q = FamcLiftQuantizer::FitZeroOnGrid(AllValues(v), bits);
    REQUIRE(q.ok());
    const int32_t levels = (1 << bits) - 1;
    CHECK(q->min() <= lo);
    CHECK(q->max() >= hi);
    CHECK(q->step() == Approx((hi - lo) / (levels - 1)));
    // 0 reconstructs to 0 (up to rounding), so values near 0 do not flip.
    CHECK(std::abs(q->DequantizeValue(q->QuantizeValue(0.0))) <= 1e-9 * (hi - lo));
    CHECK(q->QuantizeValue(1e-6 * q->step()) == q->QuantizeValue(-1e-6 * q->step()));
    std::vector<int32_t> lv(v.size());
    REQUIRE(QuantizeAll(*q, AllValues(v), lv).ok());
    for (size_t i = 0; i < v.size(); ++i)
      REQUIRE(std::abs(q->DequantizeValue(lv[i]) - v[i]) <= q->step() / 2 * (1 + 1e-9));
    // The decoder rebuilds the same quantizer from the transmitted range.
    auto d = FamcLiftQuantizer::FromParameters(q->min(), q->max(), bits);
    REQUIRE(d.ok());
    CHECK(d->step() == q->step());
  }
  // One-sided values and 1 bit: the plain fit.
  std::vector<double> pos = RandomValues(100, 1.0, 2.0, 6);
  auto a = FamcLiftQuantizer::FitZeroOnGrid(AllValues(pos), 6);
  auto b = FamcLiftQuantizer::Fit(AllValues(pos), 6);
  CHECK(a->min() == b->min());
  CHECK(a->max() == b->max());
  auto one = FamcLiftQuantizer::FitZeroOnGrid(AllValues(v), 1);
  CHECK(one->min() == lo);
}

TEST_CASE("residual_quantizer: FAMC Lift degenerate and bad input", "[residual]") {
  const std::vector<double> flat(40, 2.75);
  auto q = FamcLiftQuantizer::Fit(AllValues(flat), 12);
  REQUIRE(q.ok());
  CHECK(q->min() == 2.75);
  CHECK(q->max() == 2.75);
  CHECK(q->step() == 0.0);
  CHECK(q->QuantizeValue(2.75) == 0);
  CHECK(q->DequantizeValue(0) == 2.75);  // exact: no distortion on a flat component
  const std::vector<double> bad = {0.0, kNaN, 1.0};
  const auto s = FamcLiftQuantizer::Fit(AllValues(bad), 8);
  REQUIRE_FALSE(s.ok());
  CHECK(s.status().message().find("value 1") != std::string::npos);
  CHECK_FALSE(FamcLiftQuantizer::FromParameters(1.0, 0.0, 8).ok());
  CHECK_FALSE(FamcLiftQuantizer::FromParameters(kNaN, 0.0, 8).ok());
  CHECK_FALSE(FamcLiftQuantizer::FromParameters(-1e308, 1e308, 8).ok());
  CHECK_FALSE(FamcLiftQuantizer::FromParameters(0.0, 1.0, 0).ok());
  CHECK(FamcLiftQuantizer::FromParameters(1.0, 1.0, 8).ok());
}

TEST_CASE("residual_quantizer: component views of an N x 3V block", "[residual]") {
  SignalBlock b(2, 6);
  b << 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11;
  const StridedValues y = ComponentValues(b, 1);
  REQUIRE(y.count == 4);
  CHECK(y[0] == 1);
  CHECK(y[1] == 4);
  CHECK(y[2] == 7);
  CHECK(y[3] == 10);
  auto q = FamcLiftQuantizer::Fit(ComponentValues(b, 2), 8);
  REQUIRE(q.ok());
  CHECK(q->min() == 2);
  CHECK(q->max() == 11);
}

TEST_CASE("residual_quantizer: dead-zone uniform rounding has peak error step/2", "[residual]") {
  DeadZoneParams p;
  p.step = 0.37;
  p.dead_zone = 0.5;
  p.reconstruction = 0.5;
  auto q = DeadZoneQuantizer::Create(p);
  REQUIRE(q.ok());
  const std::vector<double> v = RandomValues(5000, -20.0, 20.0, 3);
  for (double x : v) {
    const int32_t l = q->QuantizeValue(x);
    REQUIRE(l == static_cast<int32_t>(std::round(x / p.step)));
    REQUIRE(q->DequantizeValue(l) == Approx(l * p.step).epsilon(1e-14));
    REQUIRE(std::abs(q->DequantizeValue(l) - x) <= p.step / 2 * (1 + 1e-12));
  }
}

TEST_CASE("residual_quantizer: dead-zone bins, reconstruction rule and monotonicity", "[residual]") {
  for (double z : {0.5, 0.75, 1.0, 1.5}) {
    for (double g : {0.0, 0.3, 0.5, 1.0}) {
      INFO("dead_zone " << z << " reconstruction " << g);
      auto q = DeadZoneQuantizer::Create({2.0, z, g});
      REQUIRE(q.ok());
      // Zero bin (-z·Δ, z·Δ); bin 1 starts at z·Δ.
      CHECK(q->QuantizeValue(0.0) == 0);
      CHECK(q->QuantizeValue(z * 2.0 * 0.999) == 0);
      CHECK(q->QuantizeValue(-z * 2.0 * 0.999) == 0);
      CHECK(q->QuantizeValue(z * 2.0) == 1);
      CHECK(q->QuantizeValue(-z * 2.0) == -1);
      CHECK(q->QuantizeValue((z + 1) * 2.0 * 1.001) == 2);
      CHECK(q->DequantizeValue(1) == Approx((z + g) * 2.0));
      CHECK(q->DequantizeValue(-3) == Approx(-(z + 2 + g) * 2.0));
      std::vector<double> v = RandomValues(3000, -30.0, 30.0, 4);
      std::sort(v.begin(), v.end());
      for (size_t i = 0; i < v.size(); ++i) {
        const int32_t l = q->QuantizeValue(v[i]);
        const double err = std::abs(q->DequantizeValue(l) - v[i]);
        if (l == 0) {
          REQUIRE(err < z * 2.0);
        } else {
          REQUIRE(err <= std::max(g, 1 - g) * 2.0 * (1 + 1e-12));
        }
        REQUIRE(q->QuantizeValue(-v[i]) == -l);
        if (i > 0) {
          REQUIRE(q->QuantizeValue(v[i - 1]) <= l);
          REQUIRE(q->DequantizeValue(q->QuantizeValue(v[i - 1])) <= q->DequantizeValue(l));
        }
      }
    }
  }
}

TEST_CASE("residual_quantizer: dead-zone levels follow the floor rule at bin edges and saturation", "[residual]") {
  // QuantizeValue computes floor(|x|/Δ - z) + 1 without branches; this is
  // the rule written out, with std::floor and explicit saturation.
  for (double step : {0.37, 2.0, 1e-6}) {
    const double z = 0.75;
    auto q = DeadZoneQuantizer::Create({step, z, 0.4});
    REQUIRE(q.ok());
    auto rule = [&](double x) -> int32_t {
      const double a = std::abs(x) * (1.0 / step);
      if (a < z) return 0;
      const double m = std::floor(a - z) + 1;
      const int32_t mag = m >= 2147483647.0 ? std::numeric_limits<int32_t>::max() : static_cast<int32_t>(m);
      return x < 0 ? -mag : mag;
    };
    std::vector<double> xs = {0.0, -0.0, 1e300, -1e300, 2147483646.0 * step, 2147483647.5 * step};
    for (int k = 0; k < 40; ++k) {
      const double edge = (z + k) * step;  // bin k + 1 starts here
      for (double x : {edge, std::nextafter(edge, 0.0), std::nextafter(edge, 1e308)}) {
        xs.push_back(x);
        xs.push_back(-x);
      }
    }
    for (double x : RandomValues(2000, -50.0 * step, 50.0 * step, 9)) xs.push_back(x);
    for (double x : xs) {
      INFO("step " << step << " x " << x);
      REQUIRE(q->QuantizeValue(x) == rule(x));
    }
  }
}

TEST_CASE("residual_quantizer: dead-zone parameters and values are validated", "[residual]") {
  CHECK(DeadZoneParams{}.Validate().ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({0.0, 1.0, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({-1.0, 1.0, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({kNaN, 1.0, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({kInf, 1.0, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({1e-320, 1.0, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({1.0, 0.3, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({1.0, kNaN, 0.5}).ok());
  CHECK_FALSE(DeadZoneQuantizer::Create({1.0, 1.0, 1.5}).ok());
  const Status s = DeadZoneParams{1.0, 1.0, -0.1}.Validate();
  CHECK(s.message().find("reconstruction") != std::string::npos);
  auto q = DeadZoneQuantizer::Create({1e-6, 1.0, 0.5});
  REQUIRE(q.ok());
  std::vector<int32_t> out(2);
  const std::vector<double> huge = {1.0, 1e300};
  const Status h = QuantizeAll(*q, AllValues(huge), out);
  CHECK(h.code() == StatusCode::kInvalidArgument);
  CHECK(h.message().find("value 1") != std::string::npos);
  CHECK(q->QuantizeValue(-1e300) == -std::numeric_limits<int32_t>::max());  // saturates
  const std::vector<double> nan = {kNaN, 0.0};
  CHECK_FALSE(QuantizeAll(*q, AllValues(nan), out).ok());
}
