// The PCA of pca and kg-pca (Gram matrix in the smaller dimension) against its
// slow oracle, Eigen::JacobiSVD (STYLE.md lesson 10).
#include "codec/linalg/pca_decomposition.h"

#include <cmath>
#include <random>

#include <Eigen/SVD>
#include <catch2/catch.hpp>

namespace famc {
namespace {

Eigen::MatrixXd RandomMatrix(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = g(rng);
  return m;
}

// rows x cols of rank r with singular values spread over 3 decades.
Eigen::MatrixXd LowRank(int rows, int cols, int r, uint64_t seed) {
  const Eigen::MatrixXd a = RandomMatrix(rows, r, seed), b = RandomMatrix(r, cols, seed + 1);
  Eigen::VectorXd scale(r);
  for (int i = 0; i < r; ++i) scale(i) = std::pow(10.0, -3.0 * i / std::max(1, r - 1));
  return a * scale.asDiagonal() * b;
}

// Checks singular values, the top-`check` subspaces (as projectors) and the
// reconstruction against JacobiSVD.
void CheckAgainstSvd(const Eigen::MatrixXd& x, int expected_rank, int check) {
  auto pca = DecomposePca(x);
  REQUIRE(pca.ok());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(x, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Index m = std::min(x.rows(), x.cols());
  REQUIRE(pca->singular_values.size() == m);
  REQUIRE(pca->spatial.rows() == x.cols());
  REQUIRE(pca->spatial.cols() == m);
  REQUIRE(pca->temporal.rows() == x.rows());
  CHECK(pca->rank == expected_rank);
  const double s0 = svd.singularValues()(0);
  for (Eigen::Index i = 0; i < m; ++i) {
    INFO("singular value " << i);
    // Through the Gram matrix: s_i² to ~m·eps·s0², so within the rank
    // s_i to ~m·eps·s0²/s_i; beyond it s_i is only known to be tiny.
    if (i < expected_rank)
      CHECK(std::abs(pca->singular_values(i) - svd.singularValues()(i)) <= 1e-9 * s0 + 1e-7 * svd.singularValues()(i));
    else
      CHECK(pca->singular_values(i) <= kPcaRankTolerance * s0);
    if (i > 0) CHECK(pca->singular_values(i) <= pca->singular_values(i - 1));
  }
  for (int r = 1; r <= check; ++r) {
    INFO("subspace of the first " << r << " components");
    const Eigen::MatrixXd p_ours = pca->spatial.leftCols(r) * pca->spatial.leftCols(r).transpose();
    const Eigen::MatrixXd p_svd = svd.matrixV().leftCols(r) * svd.matrixV().leftCols(r).transpose();
    CHECK((p_ours - p_svd).norm() < 1e-6);
    const Eigen::MatrixXd t_ours = pca->temporal.leftCols(r) * pca->temporal.leftCols(r).transpose();
    const Eigen::MatrixXd t_svd = svd.matrixU().leftCols(r) * svd.matrixU().leftCols(r).transpose();
    CHECK((t_ours - t_svd).norm() < 1e-6);
  }
  const Eigen::MatrixXd back = pca->temporal * pca->singular_values.asDiagonal() * pca->spatial.transpose();
  CHECK((back - x).norm() <= 1e-6 * x.norm());
  // Within the rank both sides are orthonormal.
  const int rk = pca->rank;
  CHECK((pca->spatial.leftCols(rk).transpose() * pca->spatial.leftCols(rk) - Eigen::MatrixXd::Identity(rk, rk)).norm() <
        1e-6);
  CHECK(
      (pca->temporal.leftCols(rk).transpose() * pca->temporal.leftCols(rk) - Eigen::MatrixXd::Identity(rk, rk)).norm() <
      1e-6);
}

TEST_CASE("pca decomposition: full-rank random matrices match JacobiSVD, tall and wide", "[linalg]") {
  SECTION("tall: N > D (Gram matrix of the spatial side)") { CheckAgainstSvd(RandomMatrix(60, 21, 1), 21, 21); }
  SECTION("wide: N < D (Gram matrix of the temporal side)") { CheckAgainstSvd(RandomMatrix(17, 90, 2), 17, 17); }
  SECTION("square") { CheckAgainstSvd(RandomMatrix(30, 30, 3), 30, 10); }
  SECTION("one row, one column") {
    CheckAgainstSvd(RandomMatrix(1, 12, 4), 1, 1);
    CheckAgainstSvd(RandomMatrix(9, 1, 5), 1, 1);
  }
}

TEST_CASE("pca decomposition: rank-deficient matrices give the rank and its subspace", "[linalg]") {
  SECTION("tall, rank 4") { CheckAgainstSvd(LowRank(80, 33, 4, 10), 4, 4); }
  SECTION("wide, rank 5") { CheckAgainstSvd(LowRank(25, 120, 5, 20), 5, 5); }
  SECTION("beyond the rank the recovered side is zero") {
    auto pca = DecomposePca(LowRank(40, 90, 3, 30));  // wide: spatial side recovered
    REQUIRE(pca.ok());
    CHECK(pca->spatial.rightCols(37).norm() == 0.0);
    CHECK(pca->singular_values.tail(37).maxCoeff() <= kPcaRankTolerance * pca->singular_values(0));
  }
  SECTION("zero matrix") {
    auto pca = DecomposePca(Eigen::MatrixXd::Zero(5, 6));
    REQUIRE(pca.ok());
    CHECK(pca->rank == 0);
    CHECK(pca->singular_values.norm() == 0.0);
  }
}

TEST_CASE("pca decomposition: signs are deterministic, bad input is an error", "[linalg]") {
  const Eigen::MatrixXd x = RandomMatrix(20, 12, 7);
  auto a = DecomposePca(x), b = DecomposePca(-x);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  for (int i = 0; i < 12; ++i) {
    Eigen::Index at = 0;
    a->spatial.col(i).cwiseAbs().maxCoeff(&at);
    CHECK(a->spatial(at, i) > 0);
  }
  // -X has the same spatial vectors (sign rule) and negated temporal ones.
  CHECK((a->spatial - b->spatial).norm() < 1e-9);
  CHECK((a->temporal + b->temporal).norm() < 1e-9);
  CHECK_FALSE(DecomposePca(Eigen::MatrixXd(0, 3)).ok());
  Eigen::MatrixXd bad = x;
  bad(3, 4) = NAN;
  CHECK(DecomposePca(bad).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("pca decomposition: the Gram solve orders, clamps and counts like DecomposePca", "[linalg]") {
  // The upper triangle is not read: only the lower one carries G.
  Eigen::MatrixXd g(3, 3);
  g << 1.0, 99.0, 99.0, 0.0, 4.0, 99.0, 0.0, 0.0, 0.0;
  auto eig = SolveGram(g);
  REQUIRE(eig.ok());
  CHECK(eig->eigenvalues(0) == Approx(4.0));
  CHECK(eig->eigenvalues(1) == Approx(1.0));
  CHECK(eig->eigenvalues(2) >= 0.0);  // clamped, a zero may come out slightly negative
  CHECK(eig->rank == 2);
  CHECK(std::abs(eig->vectors(1, 0)) == Approx(1.0));
  // What DecomposePca reports is the solve of its own Gram matrix.
  const Eigen::MatrixXd x = RandomMatrix(40, 9, 11);
  const Eigen::MatrixXd xtx = x.transpose() * x;
  auto solved = SolveGram(xtx);
  auto pca = DecomposePca(x);
  REQUIRE((solved.ok() && pca.ok()));
  CHECK(solved->rank == pca->rank);
  for (int i = 0; i < 9; ++i) CHECK(std::sqrt(solved->eigenvalues(i)) == Approx(pca->singular_values(i)).epsilon(1e-9));
  // The sign rule: the first entry of largest magnitude decides.
  CHECK(NeedsSignFlip(Eigen::Vector3d(0.5, -2.0, 2.0)));
  CHECK_FALSE(NeedsSignFlip(Eigen::Vector3d(0.5, 2.0, -2.0)));
  CHECK_FALSE(NeedsSignFlip(Eigen::RowVector2d(-1.0, 3.0)));
}

}  // namespace
}  // namespace famc
