// Per-cluster PCA of residual vectors, step 1 of the `pca` coder (paper
// §3.1, DESIGN.md §5). X is N x D (row t = the cluster's residual at frame
// t, D = 3·V_k); the thin SVD X = T·diag(s)·Sᵀ is computed from the Gram
// matrix of the smaller side (XᵀX if D <= N, else XXᵀ) with
// Eigen::SelfAdjointEigenSolver, the other side recovered as X·S_i/s_i or
// Xᵀ·T_i/s_i: O(N·D·m + m³), m = min(N, D) (DESIGN.md §11).
// No mean is removed: the coder reconstructs X itself, the truncated SVD is
// its best rank-r approximation (Eckart–Young), and a mean would cost D more
// values, as much as one more eigenvector.
#pragma once

#include <Eigen/Core>

#include "codec/core/status.h"

namespace famc {

// Singular values at or below this fraction of s_0 count as zero: through
// the Gram matrix a zero comes out as up to sqrt(m·eps)·s_0 (3e-7 at m = 400).
inline constexpr double kPcaRankTolerance = 1e-6;

struct PcaDecomposition {
  Eigen::VectorXd singular_values;  // m = min(N, D) values s_i, descending, >= 0 [units of X]
  // Unit columns within the rank; beyond it, 0 on the recovered side.
  Eigen::MatrixXd spatial;   // D x m, column i = eigenvector S_i in R^D
  Eigen::MatrixXd temporal;  // N x m, column i = T_i in R^N
  int rank = 0;  // number of s_i > kPcaRankTolerance · s_0
};

// x: N x D, N, D >= 1, finite (else InvalidArgument). The coefficients of
// frame t on S_i are s_i·T_i(t). Signs: the largest |entry| of S_i is > 0.
StatusOr<PcaDecomposition> DecomposePca(const Eigen::Ref<const Eigen::MatrixXd>& x);

}  // namespace famc
