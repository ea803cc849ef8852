#include "codec/linalg/pca_decomposition.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace famc {

StatusOr<GramEigen> SolveGram(const Eigen::MatrixXd& lower_gram) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(lower_gram, Eigen::ComputeEigenvectors);
  if (eig.info() != Eigen::Success) return InternalError("pca decomposition: eigen solver did not converge");
  const Eigen::Index m = lower_gram.rows();
  GramEigen out;
  out.eigenvalues.resize(m);
  out.vectors.resize(m, m);
  // The solver sorts ascending; the coders want the most significant first.
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index src = m - 1 - i;
    out.eigenvalues(i) = std::max(0.0, eig.eigenvalues()(src));
    out.vectors.col(i) = eig.eigenvectors().col(src);
  }
  const double tol = kPcaRankTolerance * std::sqrt(out.eigenvalues(0));
  for (Eigen::Index i = 0; i < m; ++i) {
    const double s = std::sqrt(out.eigenvalues(i));
    if (s > tol && s > 0) ++out.rank;
  }
  return out;
}

StatusOr<PcaDecomposition> DecomposePca(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  const Eigen::Index n = x.rows(), d = x.cols();
  if (n < 1 || d < 1) return InvalidArgumentError("pca decomposition: empty matrix");
  if (!x.allFinite()) return InvalidArgumentError("pca decomposition: matrix has non-finite values");
  const bool spatial_gram = d <= n;  // Gram matrix on the spatial side
  const Eigen::Index m = spatial_gram ? d : n;
  // rankUpdate forms only the lower triangle (half the flops of a product);
  // it is a serial kernel, so the result does not depend on the thread count.
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(m, m);
  if (spatial_gram)
    gram.selfadjointView<Eigen::Lower>().rankUpdate(x.transpose());
  else
    gram.selfadjointView<Eigen::Lower>().rankUpdate(x);
  ASSIGN_OR_RETURN(GramEigen eig, SolveGram(gram));

  PcaDecomposition out;
  out.singular_values.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) out.singular_values(i) = std::sqrt(eig.eigenvalues(i));
  out.rank = eig.rank;
  Eigen::MatrixXd gram_side = std::move(eig.vectors);
  // Recovered side: X·S_i/s_i (or Xᵀ·T_i/s_i); below the tolerance there is
  // no stable direction, and the coder never keeps such a component.
  Eigen::MatrixXd other = spatial_gram ? Eigen::MatrixXd(x * gram_side) : Eigen::MatrixXd(x.transpose() * gram_side);
  for (Eigen::Index i = 0; i < m; ++i) {
    if (i < out.rank)
      other.col(i) /= out.singular_values(i);
    else
      other.col(i).setZero();
  }
  out.spatial = spatial_gram ? std::move(gram_side) : std::move(other);
  out.temporal = spatial_gram ? std::move(other) : std::move(gram_side);
  for (Eigen::Index i = 0; i < m; ++i) {
    if (NeedsSignFlip(out.spatial.col(i))) {
      out.spatial.col(i) *= -1.0;
      out.temporal.col(i) *= -1.0;
    }
  }
  return out;
}

}  // namespace famc
