#include "codec/skinning/affine_motion.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace famc {

AffineMotion AffineMotion::Identity(int num_clusters, int num_frames) {
  AffineMotion m;
  m.num_clusters = num_clusters;
  m.num_frames = num_frames;
  m.coefficients.assign(12 * static_cast<size_t>(num_clusters) * static_cast<size_t>(num_frames), 0.0);
  for (int k = 0; k < num_clusters; ++k) {
    for (int t = 0; t < num_frames; ++t) m.transform(k, t).leftCols<3>().setIdentity();
  }
  return m;
}

Status AffineMotion::Validate(const std::string& what) const {
  if (num_clusters < 1 || num_frames < 1 ||
      coefficients.size() != 12 * static_cast<size_t>(num_clusters) * static_cast<size_t>(num_frames)) {
    return InvalidArgumentError(what + ": affine motion of " + std::to_string(num_clusters) + " clusters x " +
                                std::to_string(num_frames) + " frames has " + std::to_string(coefficients.size()) +
                                " coefficients");
  }
  // Name the first bad (cluster, frame): a decoded stream is checked here.
  for (size_t i = 0; i < coefficients.size(); ++i) {
    if (!std::isfinite(coefficients[i])) {
      const size_t kt = i / 12;
      return InvalidArgumentError(what + ": cluster " + std::to_string(kt / num_frames) + ", frame " +
                                  std::to_string(kt % num_frames) + ": non-finite transform coefficient");
    }
  }
  return Status::Ok();
}

// The solve itself lives in segmentation/affine_fit so that segmentation's
// merge costs and the transforms sent in the stream minimise the same thing.
StatusOr<AffineMotion> FitAffineMotion(const Animation& animation, const Partition& partition,
                                       const AffineFitOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(partition.Validate("affine motion"));
  const double lambda = RidgeLambda(options, animation.Diagonal0());
  ASSIGN_OR_RETURN(const auto transforms,
                   FitClusterTransforms(animation, partition.cluster_of_vertex, partition.num_clusters, lambda));
  AffineMotion motion;
  motion.num_clusters = partition.num_clusters;
  motion.num_frames = animation.num_frames();
  motion.coefficients.resize(transforms.size() * 12);
  for (size_t i = 0; i < transforms.size(); ++i) {
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(motion.coefficients.data() + 12 * i) = transforms[i];
  }
  return motion;
}

Status ControlFrameOptions::Validate() const {
  if (!(relative_floor >= 0.0 && relative_floor < 1.0)) {
    return InvalidArgumentError("control points: relative_floor " + std::to_string(relative_floor) +
                                " must be in [0, 1)");
  }
  if (!(absolute_floor > 0.0 && absolute_floor < 1.0)) {
    return InvalidArgumentError("control points: absolute_floor " + std::to_string(absolute_floor) +
                                " must be in (0, 1) (fraction of the frame-0 diagonal)");
  }
  return Status::Ok();
}

StatusOr<std::vector<ControlFrame>> ComputeControlFrames(ConstVertexPositionsRef frame0, const Partition& partition,
                                                         const ControlFrameOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(partition.Validate("control points"));
  const int nv = static_cast<int>(frame0.rows());
  if (nv != partition.num_vertices()) {
    return InvalidArgumentError("control points: " + std::to_string(nv) + " frame-0 vertices, partition of " +
                                std::to_string(partition.num_vertices()));
  }
  const int kc = partition.num_clusters;
  std::vector<ControlFrame> frames(static_cast<size_t>(kc));
  std::vector<int> count(static_cast<size_t>(kc), 0);
  for (auto& f : frames) f.center.setZero();
  for (int v = 0; v < nv; ++v) {
    frames[partition.cluster_of_vertex[v]].center += frame0.row(v).transpose();
    ++count[partition.cluster_of_vertex[v]];
  }
  for (int k = 0; k < kc; ++k) frames[k].center /= count[k];
  std::vector<Eigen::Vector3d> extent(static_cast<size_t>(kc), Eigen::Vector3d::Zero());
  for (int v = 0; v < nv; ++v) {
    const int k = partition.cluster_of_vertex[v];
    extent[k] = extent[k].cwiseMax((frame0.row(v).transpose() - frames[k].center).cwiseAbs());
  }
  // Floors keep 1/d finite for flat, collinear and single-vertex clusters,
  // and bound how much a quantization error of Q_i is amplified by 1/d.
  const Eigen::Vector3d lo = frame0.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = frame0.colwise().maxCoeff().transpose();
  double diag = (hi - lo).norm();
  if (!(diag > 0.0)) diag = 1.0;  // a single point: unit extents
  for (int k = 0; k < kc; ++k) {
    const double floor = std::max(options.relative_floor * extent[k].maxCoeff(), options.absolute_floor * diag);
    frames[k].extent = extent[k].cwiseMax(floor);
  }
  return frames;
}

StatusOr<ControlPointTrajectories> AffineToControlPoints(const AffineMotion& motion,
                                                         const std::vector<ControlFrame>& frames) {
  if (static_cast<int>(frames.size()) != motion.num_clusters) {
    return InvalidArgumentError("control points: " + std::to_string(frames.size()) + " control frames for " +
                                std::to_string(motion.num_clusters) + " clusters");
  }
  ControlPointTrajectories out;
  out.num_clusters = motion.num_clusters;
  out.num_frames = motion.num_frames;
  out.coordinates.resize(motion.coefficients.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < motion.num_clusters; ++k) {
    const ControlFrame& f = frames[k];
    for (int t = 0; t < motion.num_frames; ++t) {
      const auto a = motion.transform(k, t);
      const Eigen::Vector3d q0 = a.leftCols<3>() * f.center + a.col(3);
      out.point(k, t, 0) = q0;
      for (int i = 0; i < 3; ++i) out.point(k, t, i + 1) = q0 + a.col(i) * f.extent[i];
    }
  }
  return out;
}

StatusOr<AffineMotion> ControlPointsToAffine(const ControlPointTrajectories& points,
                                             const std::vector<ControlFrame>& frames) {
  if (static_cast<int>(frames.size()) != points.num_clusters) {
    return InvalidArgumentError("control points: " + std::to_string(frames.size()) + " control frames for " +
                                std::to_string(points.num_clusters) + " clusters");
  }
  AffineMotion out;
  out.num_clusters = points.num_clusters;
  out.num_frames = points.num_frames;
  out.coefficients.resize(points.coordinates.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < points.num_clusters; ++k) {
    const ControlFrame& f = frames[k];
    for (int t = 0; t < points.num_frames; ++t) {
      auto a = out.transform(k, t);
      const Eigen::Vector3d q0 = points.point(k, t, 0);
      // Column i of L is (Q_i - Q_0) / d_i because q_i - q_0 = d_i e_i.
      for (int i = 0; i < 3; ++i) a.col(i) = (points.point(k, t, i + 1) - q0) / f.extent[i];
      a.col(3) = q0 - a.leftCols<3>() * f.center;
    }
  }
  return out;
}

}  // namespace famc
