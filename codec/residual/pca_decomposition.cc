#include "codec/residual/pca_decomposition.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace famc {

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
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram, Eigen::ComputeEigenvectors);
  if (eig.info() != Eigen::Success) return InternalError("pca decomposition: eigen solver did not converge");

  PcaDecomposition out;
  out.singular_values.resize(m);
  Eigen::MatrixXd gram_side(spatial_gram ? d : n, m);
  // The solver sorts ascending; the coder wants the most significant first.
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index src = m - 1 - i;
    out.singular_values(i) = std::sqrt(std::max(0.0, eig.eigenvalues()(src)));
    gram_side.col(i) = eig.eigenvectors().col(src);
  }
  const double tol = kPcaRankTolerance * out.singular_values(0);
  // Recovered side: X·S_i/s_i (or Xᵀ·T_i/s_i); below the tolerance there is
  // no stable direction, and the coder never keeps such a component.
  Eigen::MatrixXd other = spatial_gram ? Eigen::MatrixXd(x * gram_side) : Eigen::MatrixXd(x.transpose() * gram_side);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double s = out.singular_values(i);
    if (s > tol && s > 0) {
      other.col(i) /= s;
      ++out.rank;
    } else {
      other.col(i).setZero();
    }
  }
  out.spatial = spatial_gram ? std::move(gram_side) : std::move(other);
  out.temporal = spatial_gram ? std::move(other) : std::move(gram_side);
  // Eigen's sign of an eigenvector is arbitrary: fix it so streams are stable.
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::Index at = 0;
    out.spatial.col(i).cwiseAbs().maxCoeff(&at);
    if (out.spatial(at, i) < 0) {
      out.spatial.col(i) *= -1.0;
      out.temporal.col(i) *= -1.0;
    }
  }
  return out;
}

}  // namespace famc
