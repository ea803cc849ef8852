#include "codec/signal/dct_transform.h"

#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/codec/signal/dct_for_test.h"

using namespace famc;

namespace {

SignalBlock RandomBlock(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  SignalBlock b(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) b(r, c) = u(rng);
  return b;
}

std::vector<double> Column(const SignalBlock& b, int c) {
  std::vector<double> v(b.rows());
  for (int r = 0; r < b.rows(); ++r) v[r] = b(r, c);
  return v;
}

// max |a - b| / max |b|
double RelativeError(const std::vector<double>& a, const std::vector<double>& b) {
  double err = 0, scale = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    err = std::max(err, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return scale > 0 ? err / scale : err;
}

}  // namespace

TEST_CASE("dct: forward and inverse match the O(N^2) definition for N = 1..130 and 400", "[residual]") {
  std::vector<int> lengths;
  for (int n = 1; n <= 130; ++n) lengths.push_back(n);
  for (int n : {204, 201, 175, 400}) lengths.push_back(n);  // the sequences' lengths
  double worst_fwd = 0, worst_inv = 0;
  for (int n : lengths) {
    // 5 columns: two packed pairs and an odd one out.
    const SignalBlock x = RandomBlock(n, 5, static_cast<uint64_t>(n));
    auto plan = DctPlan::Create(n);
    REQUIRE(plan.ok());
    SignalBlock X = x;
    REQUIRE(plan->Forward(X).ok());
    SignalBlock y = x;  // reuse x as a coefficient block for the inverse
    REQUIRE(plan->Inverse(y).ok());
    for (int c = 0; c < 5; ++c) {
      worst_fwd = std::max(worst_fwd, RelativeError(Column(X, c), testing::SlowDct2(Column(x, c))));
      worst_inv = std::max(worst_inv, RelativeError(Column(y, c), testing::SlowDct3(Column(x, c))));
    }
    INFO("N = " << n);
    REQUIRE(worst_fwd <= 1e-12);
    REQUIRE(worst_inv <= 1e-12);
  }
  WARN("worst relative error: forward " << worst_fwd << ", inverse " << worst_inv);
}

TEST_CASE("dct: Parseval and inverse exactness on a wide block", "[residual]") {
  for (int n : {1, 2, 3, 7, 17, 48, 70, 97, 175, 201, 204, 400}) {
    INFO("N = " << n);
    // 77 columns: several column groups, an odd last group.
    const SignalBlock x = RandomBlock(n, 77, 1000 + n);
    auto plan = DctPlan::Create(n);
    REQUIRE(plan.ok());
    SignalBlock X = x;
    REQUIRE(plan->Forward(X).ok());
    for (int c = 0; c < x.cols(); ++c) {
      const double ex = x.col(c).squaredNorm(), eX = X.col(c).squaredNorm();
      REQUIRE(std::abs(ex - eX) <= 1e-12 * ex);
    }
    SignalBlock back = X;
    REQUIRE(plan->Inverse(back).ok());
    REQUIRE((back - x).cwiseAbs().maxCoeff() <= 1e-12 * x.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("dct: a row range of a bigger matrix is transformed in place", "[residual]") {
  SignalBlock m = RandomBlock(150, 9, 7);
  const SignalBlock before = m;
  auto plan = DctPlan::Create(70);
  REQUIRE(plan.ok());
  REQUIRE(plan->Forward(m.middleRows(70, 70)).ok());
  CHECK(m.topRows(70) == before.topRows(70));
  CHECK(m.bottomRows(10) == before.bottomRows(10));
  SignalBlock seg = before.middleRows(70, 70);
  REQUIRE(plan->Forward(seg).ok());
  CHECK((m.middleRows(70, 70) - seg).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("dct: a constant signal has only a DC coefficient", "[residual]") {
  SignalBlock x = SignalBlock::Constant(400, 3, 2.5);
  REQUIRE(ForwardDct(x).ok());
  CHECK(x(0, 0) == Approx(2.5 * std::sqrt(400.0)).epsilon(1e-14));
  CHECK(x.bottomRows(399).cwiseAbs().maxCoeff() <= 1e-12);
}

TEST_CASE("dct: wrong sizes are errors", "[residual]") {
  CHECK_FALSE(DctPlan::Create(0).ok());
  CHECK_FALSE(DctPlan::Create(-3).ok());
  auto plan = DctPlan::Create(10);
  REQUIRE(plan.ok());
  SignalBlock x(11, 4);
  x.setZero();
  const Status s = plan->Forward(x);
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(s.message().find("11 rows") != std::string::npos);
  CHECK_FALSE(plan->Inverse(x).ok());
  SignalBlock empty(0, 3);
  CHECK_FALSE(ForwardDct(empty).ok());
  SignalBlock no_cols(10, 0);
  CHECK(plan->Forward(no_cols).ok());
}
