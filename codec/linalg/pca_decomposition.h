// PCA through the Gram matrix of the smaller side, shared by the `pca`
// residual coder (per-cluster PCA of residual vectors, paper §3.1,
// DESIGN.md §5) and the `kg-pca` baseline (PCA of the centred trajectory
// matrix, Karni & Gotsman 2004).
//
// X is N x D (row t = frame t). Its thin SVD X = T·diag(s)·Sᵀ follows from
// the eigen-decomposition of the Gram matrix of the smaller side (XᵀX if
// D <= N, else XXᵀ), the other side recovered as X·S_i/s_i or Xᵀ·T_i/s_i:
// O(N·D·m + m³), m = min(N, D) (DESIGN.md §11). Both coders share the
// eigen-solve of the Gram matrix (SolveGram) and the sign convention
// (NeedsSignFlip). The Gram matrix and the recovered side stay with each
// caller, because each coder's bytes depend on how its sums are ordered:
// DecomposePca below (pca) uses Eigen's kernels, kg-pca its own fixed-order
// loops (kg_pca_encoder.cc), which round differently.
#pragma once

#include <Eigen/Core>

#include "codec/core/status.h"

namespace famc {

// Singular values at or below this fraction of s_0 count as zero: through
// the Gram matrix a zero comes out as up to sqrt(m·eps)·s_0 (3e-7 at m = 400).
inline constexpr double kPcaRankTolerance = 1e-6;

// The eigen-decomposition of an m x m Gram matrix G = AᵀA (or AAᵀ).
struct GramEigen {
  Eigen::VectorXd eigenvalues;  // m values s_i² of G, descending, clamped to >= 0 [units of A, squared]
  Eigen::MatrixXd vectors;      // m x m, column i = unit eigenvector of eigenvalues(i)
  // Number of s_i = sqrt(eigenvalues(i)) with s_i > kPcaRankTolerance·s_0 and
  // s_i > 0; being descending, they are the first `rank`.
  int rank = 0;
};

// lower_gram: m x m, m >= 1, symmetric G given by its lower triangle (the
// upper one is not read), finite. Eigen::SelfAdjointEigenSolver, reordered
// most significant first. InternalError if the solver does not converge.
StatusOr<GramEigen> SolveGram(const Eigen::MatrixXd& lower_gram);

// The sign convention of every principal direction (eigenvector signs are
// arbitrary; fixing them keeps streams stable): the entry of largest
// magnitude (the first of equal ones) is positive. True when `v` (a vector,
// finite) must be negated to meet it.
template <typename Derived>
bool NeedsSignFlip(const Eigen::MatrixBase<Derived>& v) {
  Eigen::Index at = 0;
  v.cwiseAbs().maxCoeff(&at);
  return v(at) < 0;
}

// The thin SVD of X, as the `pca` coder uses it. No mean is removed: the
// coder reconstructs X itself, the truncated SVD is its best rank-r
// approximation (Eckart–Young), and a mean would cost D more values, as
// much as one more eigenvector.
struct PcaDecomposition {
  Eigen::VectorXd singular_values;  // m = min(N, D) values s_i, descending, >= 0 [units of X]
  // Unit columns within the rank; beyond it, 0 on the recovered side.
  Eigen::MatrixXd spatial;   // D x m, column i = eigenvector S_i in R^D
  Eigen::MatrixXd temporal;  // N x m, column i = T_i in R^N
  int rank = 0;              // number of s_i > kPcaRankTolerance · s_0
};

// x: N x D, N, D >= 1, finite (else InvalidArgument). The coefficients of
// frame t on S_i are s_i·T_i(t). Signs: NeedsSignFlip(S_i) is false. The
// Gram matrix and the recovered side come from Eigen's serial kernels
// (rankUpdate, a matrix product), so the result does not depend on the
// thread count.
StatusOr<PcaDecomposition> DecomposePca(const Eigen::Ref<const Eigen::MatrixXd>& x);

}  // namespace famc
