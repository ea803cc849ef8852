#include "codec/segmentation/affine_fit.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

namespace famc {

Status AffineFitOptions::Validate() const {
  if (!(ridge > 0.0 && ridge < 1.0)) {
    return InvalidArgumentError("affine fit: ridge " + std::to_string(ridge) +
                                " must be in (0, 1) (fraction of diag0^2)");
  }
  return Status::Ok();
}

double RidgeLambda(const AffineFitOptions& options, double diag0) {
  // A single point has diag0 = 0: fall back to unit scale, not to lambda = 0.
  const double scale = diag0 > 0.0 && std::isfinite(diag0) ? diag0 * diag0 : 1.0;
  return options.ridge * scale;
}

Eigen::Matrix4d RegularisedGram(const Eigen::Matrix4d& gram, double lambda) {
  Eigen::Matrix4d s = gram;
  for (int i = 0; i < 3; ++i) s(i, i) += lambda;
  return s;
}

Affine3x4 SolveAffine(const Eigen::Matrix4d& gram, const Affine3x4& moment, double lambda) {
  const Eigen::LLT<Eigen::Matrix4d> llt(RegularisedGram(gram, lambda));
  // A S = M  <=>  S A^T = M^T (S symmetric).
  return llt.solve(moment.transpose()).transpose();
}

StatusOr<std::vector<Affine3x4>> FitClusterTransforms(const Animation& animation, const std::vector<int32_t>& labels,
                                                      int num_clusters, double lambda) {
  const int num_frames = animation.num_frames();
  const int num_vertices = animation.num_vertices();
  if (static_cast<int>(labels.size()) != num_vertices) {
    return InvalidArgumentError("affine fit: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(num_vertices) + " vertices");
  }
  if (num_clusters < 1 || num_frames < 1 || !(lambda > 0.0)) {
    return InvalidArgumentError("affine fit: needs clusters >= 1, frames >= 1, lambda > 0");
  }
  for (int v = 0; v < num_vertices; ++v) {
    if (labels[v] < 0 || labels[v] >= num_clusters) {
      return InvalidArgumentError("affine fit: vertex " + std::to_string(v) + ": cluster " + std::to_string(labels[v]) +
                                  " out of range [0, " + std::to_string(num_clusters) + ")");
    }
  }
  // Per-frame barycenters: centring keeps sum |x|^2 - tr(...) well conditioned.
  std::vector<Eigen::Vector3d> centre(static_cast<size_t>(num_frames));
#pragma omp parallel for schedule(static)
  for (int t = 0; t < num_frames; ++t) {
    centre[t] = animation.frame(t).colwise().sum().transpose() / num_vertices;
  }
  const auto frame0 = animation.frame(0);
  std::vector<Eigen::Matrix4d> gram(static_cast<size_t>(num_clusters), Eigen::Matrix4d::Zero());
  std::vector<int> count(static_cast<size_t>(num_clusters), 0);
  for (int v = 0; v < num_vertices; ++v) {
    Eigen::Vector4d h;
    h << frame0.row(v).transpose() - centre[0], 1.0;
    gram[labels[v]] += h * h.transpose();
    ++count[labels[v]];
  }
  // Parallel over frames: each (cluster, frame) moment is summed by one thread
  // in vertex order, so the result does not depend on the thread count.
  const size_t kf = static_cast<size_t>(num_clusters) * static_cast<size_t>(num_frames);
  std::vector<double> moment(kf * 12, 0.0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < num_frames; ++t) {
    const auto frame = animation.frame(t);
    for (int v = 0; v < num_vertices; ++v) {
      const double h[4] = {frame0(v, 0) - centre[0].x(), frame0(v, 1) - centre[0].y(), frame0(v, 2) - centre[0].z(),
                           1.0};
      double* m = moment.data() + (static_cast<size_t>(labels[v]) * num_frames + t) * 12;
      for (int r = 0; r < 3; ++r) {
        const double x = frame(v, r) - centre[t][r];
        for (int j = 0; j < 4; ++j) m[r * 4 + j] += x * h[j];
      }
    }
  }
  // One Cholesky per cluster serves all of its frames (S does not depend on t).
  std::vector<Affine3x4> out(kf, Affine3x4::Identity());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < num_clusters; ++k) {
    if (count[k] == 0) continue;
    const Eigen::LLT<Eigen::Matrix4d> llt(RegularisedGram(gram[k], lambda));
    for (int t = 0; t < num_frames; ++t) {
      const size_t i = static_cast<size_t>(k) * num_frames + t;
      const Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> m(moment.data() + i * 12);
      Affine3x4 a = llt.solve(m.transpose()).transpose();
      // Back to the animation's coordinates: x = L (p0 - c0) + tau + c_t.
      a.col(3) += centre[t] - a.leftCols<3>() * centre[0];
      out[i] = a;
    }
  }
  return out;
}

}  // namespace famc
