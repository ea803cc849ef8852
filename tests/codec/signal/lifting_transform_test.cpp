#include "codec/signal/lifting_transform.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/codec/signal/lifting_for_test.h"

using namespace famc;

namespace {

// n x (ranges.size() x 3) block: 3 random columns per magnitude range.
IntSignalBlock RandomIntBlock(int n, const std::vector<int64_t>& ranges, uint64_t seed) {
  std::mt19937_64 rng(seed);
  IntSignalBlock b(n, static_cast<int>(ranges.size()) * 3);
  for (int c = 0; c < b.cols(); ++c) {
    std::uniform_int_distribution<int64_t> u(-ranges[c / 3], ranges[c / 3]);
    for (int t = 0; t < n; ++t) b(t, c) = static_cast<int32_t>(u(rng));
  }
  return b;
}

SignalBlock RandomRealBlock(int n, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 10.0);
  SignalBlock b(n, cols);
  for (int t = 0; t < n; ++t)
    for (int c = 0; c < cols; ++c) b(t, c) = g(rng) + 0.05 * t * t;  // noise on a trend
  return b;
}

template <typename Block>
std::vector<double> Column(const Block& b, int c) {
  std::vector<double> v(b.rows());
  for (int t = 0; t < b.rows(); ++t) v[t] = static_cast<double>(b(t, c));
  return v;
}

}  // namespace

TEST_CASE("lifting: integer forward then inverse is exact for every length 1..200", "[residual]") {
  const std::vector<int64_t> ranges = {1, 255, 65535, 1 << 24};
  for (int n = 1; n <= 200; ++n) {
    INFO("N = " << n);
    const IntSignalBlock x = RandomIntBlock(n, ranges, static_cast<uint64_t>(n));
    IntSignalBlock c = x;
    REQUIRE(ForwardLiftingInt(c).ok());
    if (n >= 7) REQUIRE(c != x);  // something happened
    REQUIRE(InverseLiftingInt(c).ok());
    REQUIRE(c == x);
  }
}

TEST_CASE("lifting: integer version matches the rounded slow oracle", "[residual]") {
  for (int n = 1; n <= 200; ++n) {
    INFO("N = " << n);
    // Small values run in 32-bit arithmetic, 2^26 in 64-bit: both match.
    const IntSignalBlock x = RandomIntBlock(n, {1000, 1 << 20, 1 << 26}, 500 + n);
    IntSignalBlock c = x;
    REQUIRE(ForwardLiftingInt(c).ok());
    for (int col = 0; col < x.cols(); ++col) {
      const std::vector<double> want = testing::SlowLiftForward(Column(x, col), true);
      REQUIRE(Column(c, col) == want);
      REQUIRE(testing::SlowLiftInverse(want, true) == Column(x, col));
    }
  }
}

TEST_CASE("lifting: real version matches the slow oracle to 1e-12", "[residual]") {
  double worst = 0;
  for (int n = 1; n <= 200; ++n) {
    INFO("N = " << n);
    const SignalBlock x = RandomRealBlock(n, 3, 900 + n);
    SignalBlock c = x;
    REQUIRE(ForwardLiftingReal(c).ok());
    SignalBlock back = c;
    REQUIRE(InverseLiftingReal(back).ok());
    const double scale_x = x.cwiseAbs().maxCoeff();
    REQUIRE((back - x).cwiseAbs().maxCoeff() <= 1e-12 * scale_x);
    for (int col = 0; col < x.cols(); ++col) {
      const std::vector<double> want = testing::SlowLiftForward(Column(x, col), false);
      const std::vector<double> got = Column(c, col);
      double scale = 0, err = 0;
      for (size_t i = 0; i < want.size(); ++i) {
        scale = std::max(scale, std::abs(want[i]));
        err = std::max(err, std::abs(got[i] - want[i]));
      }
      worst = std::max(worst, err / scale);
      REQUIRE(err <= 1e-12 * scale);
      // The oracle's inverse of the fast forward gives back the signal too.
      const std::vector<double> inv = testing::SlowLiftInverse(got, false);
      for (size_t i = 0; i < inv.size(); ++i) REQUIRE(std::abs(inv[i] - x(i, col)) <= 1e-12 * scale_x);
    }
  }
  WARN("worst relative error against the oracle: " << worst);
}

TEST_CASE("lifting: cubic polynomials have zero detail bands (border rules are cubic)", "[residual]") {
  for (int n : {7, 8, 9, 10, 13, 14, 48, 70, 175, 201, 204, 400}) {
    INFO("N = " << n);
    SignalBlock x(n, 4);
    for (int t = 0; t < n; ++t) {
      const double u = t / 10.0;
      x(t, 0) = 3.0;
      x(t, 1) = 2.0 * u - 1.0;
      x(t, 2) = u * u - 4.0 * u;
      x(t, 3) = u * u * u - 2.0 * u * u + u + 7.0;
    }
    SignalBlock c = x;
    REQUIRE(ForwardLiftingReal(c).ok());
    const auto bands = LiftingSubbands(n);
    const int low = bands.front().length;
    REQUIRE(c.bottomRows(n - low).cwiseAbs().maxCoeff() <= 1e-9);
    // The low band is the signal subsampled by 2^J (no update happened).
    const int step = 1 << LiftingLevels(n);
    for (int i = 0; i < low; ++i) REQUIRE(c(i, 3) == Approx(x(i * step, 3)).margin(1e-9));
  }
}

TEST_CASE("lifting: levels and subband layout", "[residual]") {
  CHECK(LiftingLevels(1) == 0);
  CHECK(LiftingLevels(6) == 0);
  CHECK(LiftingLevels(7) == 1);
  CHECK(LiftingLevels(12) == 1);
  CHECK(LiftingLevels(13) == 2);
  CHECK(LiftingLevels(48) == 3);
  CHECK(LiftingLevels(70) == 4);
  CHECK(LiftingLevels(175) == 5);
  CHECK(LiftingLevels(201) == 6);
  CHECK(LiftingLevels(204) == 6);
  CHECK(LiftingLevels(400) == 7);
  for (int n = 1; n <= 5000; ++n) {
    // J(n) = #{j >= 0 : 6·2^j < n}, the header's closed form.
    int expect = 0;
    while (6LL << expect < n) ++expect;
    REQUIRE(LiftingLevels(n) == expect);
    const auto bands = LiftingSubbands(n);
    REQUIRE(static_cast<int>(bands.size()) == expect + 1);
    int next = 0;
    for (size_t b = 0; b < bands.size(); ++b) {
      REQUIRE(bands[b].offset == next);
      REQUIRE(bands[b].length >= 1);
      REQUIRE(bands[b].level == (b == 0 ? 0 : expect + 1 - static_cast<int>(b)));
      next += bands[b].length;
    }
    REQUIRE(next == n);
    if (expect >= 1) {
      REQUIRE(bands.back().length == n / 2);  // H_1 = the odd samples
      REQUIRE(bands.front().length >= 4);
      REQUIRE(bands.front().length <= 6);
    }
  }
  // An impulse at odd time 2r+1 is H_1 row r, i.e. row ceil(N/2) + r, and
  // nothing else in H_1 (the evens are zero, so no prediction from them).
  for (int n : {201, 400}) {
    SignalBlock x = SignalBlock::Zero(n, 1);
    x(2 * 37 + 1, 0) = 1.0;
    REQUIRE(ForwardLiftingReal(x).ok());
    const LiftingSubband h1 = LiftingSubbands(n).back();
    REQUIRE(h1.level == 1);
    REQUIRE(h1.offset == (n + 1) / 2);
    for (int r = 0; r < h1.length; ++r) REQUIRE(x(h1.offset + r, 0) == (r == 37 ? 1.0 : 0.0));
  }
}

TEST_CASE("lifting: integer transform is odd-symmetric and shift-free on constants", "[residual]") {
  const IntSignalBlock x = RandomIntBlock(201, {4095}, 3);
  IntSignalBlock a = x, b = -x;
  REQUIRE(ForwardLiftingInt(a).ok());
  REQUIRE(ForwardLiftingInt(b).ok());
  CHECK(b == -a);  // halves rounded away from zero
  IntSignalBlock k = IntSignalBlock::Constant(400, 5, -17);
  REQUIRE(ForwardLiftingInt(k).ok());
  CHECK(k.topRows(LiftingSubbands(400).front().length).cwiseEqual(-17).all());
  CHECK(k.bottomRows(400 - LiftingSubbands(400).front().length).cwiseEqual(0).all());
}

TEST_CASE("lifting: wide blocks and row ranges give the per-column result", "[residual]") {
  // 150 columns: three column groups, the last one partial.
  const IntSignalBlock x = RandomIntBlock(70, std::vector<int64_t>(50, 1000), 11);
  IntSignalBlock whole = x;
  REQUIRE(ForwardLiftingInt(whole).ok());
  for (int col = 0; col < x.cols(); ++col) {
    IntSignalBlock one = x.col(col);
    REQUIRE(ForwardLiftingInt(one).ok());
    REQUIRE(one == whole.col(col));
  }
  SignalBlock big = RandomRealBlock(150, 7, 2);
  const SignalBlock before = big;
  SignalBlock seg = big.middleRows(40, 70);
  REQUIRE(ForwardLiftingReal(big.middleRows(40, 70)).ok());
  REQUIRE(ForwardLiftingReal(seg).ok());
  CHECK(big.middleRows(40, 70) == seg);
  CHECK(big.topRows(40) == before.topRows(40));
  CHECK(big.bottomRows(40) == before.bottomRows(40));
}

TEST_CASE("lifting: out-of-range values are errors, not wrap-around", "[residual]") {
  IntSignalBlock empty(0, 3);
  CHECK(ForwardLiftingInt(empty).code() == StatusCode::kInvalidArgument);
  SignalBlock empty_real(0, 2);
  CHECK(ForwardLiftingReal(empty_real).code() == StatusCode::kInvalidArgument);
  // Alternating extremes: the odd samples' details are about 2^32.
  IntSignalBlock x(64, 2);
  for (int t = 0; t < 64; ++t) {
    x(t, 0) = t % 2 ? std::numeric_limits<int32_t>::min() : std::numeric_limits<int32_t>::max();
    x(t, 1) = 0;
  }
  const Status s = ForwardLiftingInt(x);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(s.message().find("32 bits") != std::string::npos);
  // Hostile coefficients (as from a corrupt stream) fail the inverse cleanly.
  IntSignalBlock c = IntSignalBlock::Constant(400, 3, std::numeric_limits<int32_t>::max());
  CHECK(InverseLiftingInt(c).code() == StatusCode::kCorruptStream);
}

TEST_CASE("lifting: synthesis energies approach DESIGN.md's interior values", "[residual]") {
  const int n = 4096;
  auto e = ComputeLiftingEnergies(n);
  REQUIRE(e.ok());
  const auto bands = LiftingSubbands(n);
  REQUIRE(e->per_coefficient.size() == static_cast<size_t>(n));
  REQUIRE(e->per_subband.size() == bands.size());
  const double expect[] = {0.6733, 0.9760, 1.8781, 3.7449, 7.4881, 14.976};
  for (const LiftingSubband& b : bands) {
    if (b.level < 1 || b.level > 6) continue;
    const double mid = e->per_coefficient[b.offset + b.length / 2];
    INFO("H" << b.level << " interior energy " << mid);
    CHECK(mid == Approx(expect[b.level - 1]).epsilon(2e-4));
  }
  // Coarser details keep doubling; every band's mean includes its borders.
  for (size_t b = 1; b + 1 < bands.size(); ++b) {
    const double coarse = e->per_coefficient[bands[b].offset + bands[b].length / 2];
    const double finer = e->per_coefficient[bands[b + 1].offset + bands[b + 1].length / 2];
    if (bands[b].level >= 5 && bands[b].length >= 64) CHECK(coarse / finer == Approx(2.0).epsilon(1e-3));
    double sum = 0;
    for (int i = 0; i < bands[b].length; ++i) sum += e->per_coefficient[bands[b].offset + i];
    CHECK(e->per_subband[b] == Approx(sum / bands[b].length));
  }
  // Border coefficients differ from the interior (why they are computed).
  CHECK(e->per_coefficient[bands[1].offset] != Approx(e->per_coefficient[bands[1].offset + 4]).epsilon(0.05));
  CHECK_FALSE(ComputeLiftingEnergies(0).ok());
  CHECK_FALSE(ComputeLiftingEnergies(kMaxEnergyLength + 1).ok());
}

TEST_CASE("lifting: the weights of a long signal match DESIGN.md 5.1 in the interior", "[residual]") {
  const int n = 1024;  // long enough: H4 has 64 coefficients, its middle is far from both borders
  auto e = ComputeLiftingEnergies(n);
  REQUIRE(e.ok());
  const std::vector<LiftingSubband> bands = LiftingSubbands(n);
  const double expected[] = {0.6733, 0.9760, 1.8781, 3.7449};  // H1..H4
  for (int j = 1; j <= 4; ++j) {
    const LiftingSubband& b = bands[bands.size() - static_cast<size_t>(j)];  // H1 is last
    REQUIRE(b.level == j);
    const double interior = e->per_coefficient[static_cast<size_t>(b.offset + b.length / 2)];
    INFO("H" << j);
    CHECK(std::abs(interior - expected[j - 1]) < 1e-3);
  }
}

TEST_CASE("lifting: interior low-band energy after J levels is about 1.6406 * 2^(J-1)", "[residual]") {
  // The full transform always ends with a 4..6-sample low band (all border),
  // so this checks DESIGN.md's value on the oracle stopped after J levels:
  // an impulse in the middle of the low band of a long signal. J = 1 is
  // exactly 1 + 2·(9/16)² + 2·(1/16)² = 1.640625. For J >= 2 the overlap of
  // neighbouring level-1 basis functions makes it 3.2098, 6.4086, 12.816,
  // ... ≈ 1.602·2^(J-1): DESIGN.md's formula is 2.4 % high, hence the 3 %.
  const int n = 4096;
  double previous = 0;
  for (int levels = 1; levels <= 6; ++levels) {
    std::vector<size_t> lengths;  // L_0 .. L_{J-1}
    for (size_t len = n; lengths.size() < static_cast<size_t>(levels); len = (len + 1) / 2) lengths.push_back(len);
    std::vector<double> cur((lengths.back() + 1) / 2, 0.0);
    cur[cur.size() / 2] = 1.0;
    for (auto it = lengths.rbegin(); it != lengths.rend(); ++it) {
      cur = testing::SlowSynthesis(cur, std::vector<double>(*it / 2, 0.0), false);
    }
    double energy = 0;
    for (double v : cur) energy += v * v;
    INFO("J = " << levels << ": " << energy);
    if (levels == 1) CHECK(energy == Approx(1.640625).epsilon(1e-12));
    CHECK(energy == Approx(1.6406 * std::pow(2.0, levels - 1)).epsilon(0.03));
    if (levels >= 4) CHECK(energy / previous == Approx(2.0).epsilon(1e-3));
    previous = energy;
  }
}
