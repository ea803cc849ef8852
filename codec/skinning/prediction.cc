#include "codec/skinning/prediction.h"

#include <string>

namespace famc {

StatusOr<PositionMatrix> PredictPositions(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                          const SkinningWeights& weights) {
  RETURN_IF_ERROR(motion.Validate("prediction"));
  RETURN_IF_ERROR(weights.Validate("prediction", motion.num_clusters));
  const int nv = static_cast<int>(frame0.rows());
  const int nf = motion.num_frames;
  if (weights.num_vertices() != nv) {
    return InvalidArgumentError("prediction: weights of " + std::to_string(weights.num_vertices()) +
                                " vertices for a frame 0 of " + std::to_string(nv));
  }
  PositionMatrix out(nf, 3 * static_cast<Eigen::Index>(nv));
  // Vertex-parallel: each output coordinate is written by exactly one thread.
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d p0 = frame0.row(v).transpose();
    const auto clusters = weights.clusters_of(v);
    const auto w = weights.weights_of(v);
    // Fixed order of the weighted sum: encoder and decoder get the same bits.
    for (int t = 0; t < nf; ++t) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (size_t j = 0; j < clusters.size(); ++j) {
        const auto a = motion.transform(clusters[j], t);
        sum += w[j] * (a.leftCols<3>() * p0 + a.col(3));
      }
      out.block<1, 3>(t, 3 * static_cast<Eigen::Index>(v)) = sum.transpose();
    }
  }
  return out;
}

BarycenterTrajectory FrameBarycenters(const Animation& animation) {
  const int nf = animation.num_frames();
  const int nv = animation.num_vertices();
  BarycenterTrajectory b(nf, 3);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v = 0; v < nv; ++v) sum += animation.vertex(t, v);
    b.row(t) = (nv > 0 ? sum / nv : sum).transpose();
  }
  return b;
}

namespace {
// One routine for both directions, so subtract and add use the same loop.
Status ShiftFrames(const BarycenterTrajectory& barycenters, double sign, Animation* animation) {
  const int nf = animation->num_frames();
  if (barycenters.rows() != nf) {
    return InvalidArgumentError("global motion: " + std::to_string(barycenters.rows()) + " barycenters for " +
                                std::to_string(nf) + " frames");
  }
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nf; ++t) {
    animation->frame(t).rowwise() += sign * barycenters.row(t);
  }
  return Status::Ok();
}
}  // namespace

Status SubtractGlobalMotion(const BarycenterTrajectory& barycenters, Animation* animation) {
  return ShiftFrames(barycenters, -1.0, animation);
}

Status AddGlobalMotion(const BarycenterTrajectory& barycenters, Animation* animation) {
  return ShiftFrames(barycenters, 1.0, animation);
}

}  // namespace famc
