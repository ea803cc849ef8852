#include "codec/segmentation/affine_fit.h"

#include <algorithm>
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

namespace {

Status CheckLabels(const std::vector<int32_t>& labels, int num_vertices, int num_clusters, int num_frames,
                   double lambda) {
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
  return Status::Ok();
}

// The fit from the per-frame centres and position(v, t) (a pointer to the 3
// coordinates of vertex v at frame t), whatever the layout behind it: the
// same sums in the same order (vertex order for every cluster and frame).
// kVertexMajor: the positions of a vertex are contiguous, so the moments
// are taken a block of frames at a time, vertex by vertex within it (the
// same order for each (cluster, frame) sum), instead of frame by frame.
template <bool kVertexMajor, typename Position>
std::vector<Affine3x4> FitFromCentres(int num_vertices, int num_frames, const std::vector<Eigen::Vector3d>& centre,
                                      Position position, const std::vector<int32_t>& labels, int num_clusters,
                                      double lambda) {
  std::vector<Eigen::Matrix4d> gram(static_cast<size_t>(num_clusters), Eigen::Matrix4d::Zero());
  std::vector<int> count(static_cast<size_t>(num_clusters), 0);
  for (int v = 0; v < num_vertices; ++v) {
    Eigen::Vector4d h;
    h << Eigen::Map<const Eigen::Vector3d>(position(v, 0)) - centre[0], 1.0;
    gram[labels[v]] += h * h.transpose();
    ++count[labels[v]];
  }
  // Parallel over frames: each (cluster, frame) moment is summed by one thread
  // in vertex order, so the result does not depend on the thread count.
  const size_t kf = static_cast<size_t>(num_clusters) * static_cast<size_t>(num_frames);
  std::vector<double> moment(kf * 12, 0.0);
  constexpr int kFrames = kVertexMajor ? 16 : 1;  // frames per block
  const int num_blocks = (num_frames + kFrames - 1) / kFrames;
#pragma omp parallel for schedule(static)
  for (int b = 0; b < num_blocks; ++b) {
    const int first = b * kFrames, last = std::min(num_frames, first + kFrames);
    for (int v = 0; v < num_vertices; ++v) {
      const double* p0 = position(v, 0);
      const double h[4] = {p0[0] - centre[0].x(), p0[1] - centre[0].y(), p0[2] - centre[0].z(), 1.0};
      for (int t = first; t < last; ++t) {
        const double* pt = position(v, t);
        double* m = moment.data() + (static_cast<size_t>(labels[v]) * num_frames + t) * 12;
        for (int r = 0; r < 3; ++r) {
          const double x = pt[r] - centre[t][r];
          for (int j = 0; j < 4; ++j) m[r * 4 + j] += x * h[j];
        }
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

}  // namespace

std::vector<Eigen::Vector3d> FrameCentres(const Animation& animation) {
  std::vector<Eigen::Vector3d> centre(static_cast<size_t>(animation.num_frames()));
  const int num_vertices = animation.num_vertices();
#pragma omp parallel for schedule(static)
  for (int t = 0; t < animation.num_frames(); ++t) {
    centre[t] = animation.frame(t).colwise().sum().transpose() / num_vertices;
  }
  return centre;
}

StatusOr<std::vector<Affine3x4>> FitClusterTransforms(const Animation& animation, const std::vector<int32_t>& labels,
                                                      int num_clusters, double lambda) {
  const int num_frames = animation.num_frames();
  const int num_vertices = animation.num_vertices();
  RETURN_IF_ERROR(CheckLabels(labels, num_vertices, num_clusters, num_frames, lambda));
  // Per-frame barycenters: centring keeps sum |x|^2 - tr(...) well conditioned.
  const std::vector<Eigen::Vector3d> centre = FrameCentres(animation);
  const double* data = animation.positions().data();
  const Eigen::Index stride = animation.positions().cols();
  return FitFromCentres<false>(
      num_vertices, num_frames, centre, [data, stride](int v, int t) { return data + t * stride + 3 * v; }, labels,
      num_clusters, lambda);
}

StatusOr<std::vector<Affine3x4>> FitClusterTransformsVertexMajor(const double* positions, int num_vertices,
                                                                 int num_frames,
                                                                 const std::vector<Eigen::Vector3d>& centre,
                                                                 const std::vector<int32_t>& labels, int num_clusters,
                                                                 double lambda) {
  RETURN_IF_ERROR(CheckLabels(labels, num_vertices, num_clusters, num_frames, lambda));
  if (static_cast<int>(centre.size()) != num_frames)
    return InvalidArgumentError("affine fit: " + std::to_string(centre.size()) + " centres for " +
                                std::to_string(num_frames) + " frames");
  const size_t per_vertex = static_cast<size_t>(num_frames) * 3;
  return FitFromCentres<true>(
      num_vertices, num_frames, centre,
      [positions, per_vertex](int v, int t) { return positions + static_cast<size_t>(v) * per_vertex + 3 * t; }, labels,
      num_clusters, lambda);
}

}  // namespace famc
