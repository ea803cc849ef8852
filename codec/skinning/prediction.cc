#include "codec/skinning/prediction.h"

#include <string>

namespace famc {

namespace {

// The prediction of frames [first, F) of every vertex, handed to
// put(t, v, predicted) in parallel over vertices (each (t, v) once).
template <typename Put>
Status ForEachPrediction(ConstVertexPositionsRef frame0, const AffineMotion& motion, const SkinningWeights& weights,
                         int first, Put&& put) {
  RETURN_IF_ERROR(motion.Validate("prediction"));
  RETURN_IF_ERROR(weights.Validate("prediction", motion.num_clusters));
  const int nv = static_cast<int>(frame0.rows());
  const int nf = motion.num_frames;
  if (weights.num_vertices() != nv) {
    return InvalidArgumentError("prediction: weights of " + std::to_string(weights.num_vertices()) +
                                " vertices for a frame 0 of " + std::to_string(nv));
  }
  // Vertex-parallel: each output coordinate is written by exactly one thread.
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d p0 = frame0.row(v).transpose();
    const auto clusters = weights.clusters_of(v);
    const auto w = weights.weights_of(v);
    // Fixed order of the weighted sum: encoder and decoder get the same bits.
    for (int t = first; t < nf; ++t) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (size_t j = 0; j < clusters.size(); ++j) {
        const auto a = motion.transform(clusters[j], t);
        sum += w[j] * (a.leftCols<3>() * p0 + a.col(3));
      }
      put(t, v, sum);
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<PositionMatrix> PredictPositions(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                          const SkinningWeights& weights) {
  PositionMatrix out(motion.num_frames, 3 * static_cast<Eigen::Index>(frame0.rows()));
  RETURN_IF_ERROR(ForEachPrediction(frame0, motion, weights, 0, [&out](int t, int v, const Eigen::Vector3d& p) {
    out.block<1, 3>(t, 3 * static_cast<Eigen::Index>(v)) = p.transpose();
  }));
  return out;
}

StatusOr<PositionMatrix> PredictionResidual(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                            const SkinningWeights& weights, const PositionMatrix& target) {
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(frame0.rows());
  if (motion.num_frames < 2 || target.rows() != motion.num_frames || target.cols() != cols)
    return InvalidArgumentError("prediction residual: a target of " + std::to_string(target.rows()) + " x " +
                                std::to_string(target.cols()) + " for " + std::to_string(motion.num_frames) +
                                " frames of " + std::to_string(frame0.rows()) + " vertices (at least 2 frames)");
  PositionMatrix out(motion.num_frames - 1, cols);
  RETURN_IF_ERROR(ForEachPrediction(frame0, motion, weights, 1, [&](int t, int v, const Eigen::Vector3d& p) {
    const Eigen::Index c = 3 * static_cast<Eigen::Index>(v);
    out.block<1, 3>(t - 1, c) = target.block<1, 3>(t, c) - p.transpose();
  }));
  return out;
}

Status SubtractPredictionResidual(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                  const SkinningWeights& weights, const PositionMatrix& target, PositionMatrix* x) {
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(frame0.rows());
  if (motion.num_frames < 2 || target.rows() != motion.num_frames || target.cols() != cols ||
      x->rows() != motion.num_frames - 1 || x->cols() != cols)
    return InvalidArgumentError("prediction residual: a target of " + std::to_string(target.rows()) + " x " +
                                std::to_string(target.cols()) + " and a block of " + std::to_string(x->rows()) + " x " +
                                std::to_string(x->cols()) + " for " + std::to_string(motion.num_frames) +
                                " frames of " + std::to_string(frame0.rows()) + " vertices (at least 2 frames)");
  return ForEachPrediction(frame0, motion, weights, 1, [&](int t, int v, const Eigen::Vector3d& p) {
    const Eigen::Index c = 3 * static_cast<Eigen::Index>(v);
    const Eigen::RowVector3d residual = target.block<1, 3>(t, c) - p.transpose();
    x->block<1, 3>(t - 1, c) -= residual;
  });
}

StatusOr<PositionMatrix> PredictionResidualInPlace(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                                   const SkinningWeights& weights, PositionMatrix&& target) {
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(frame0.rows());
  if (motion.num_frames < 2 || target.rows() != motion.num_frames || target.cols() != cols)
    return InvalidArgumentError("prediction residual: a target of " + std::to_string(target.rows()) + " x " +
                                std::to_string(target.cols()) + " for " + std::to_string(motion.num_frames) +
                                " frames of " + std::to_string(frame0.rows()) + " vertices (at least 2 frames)");
  PositionMatrix out = std::move(target);
  // Each vertex's columns are one thread's, and its frames go in order:
  // row t - 1 of them is written after row t - 1 was read (the step before).
  RETURN_IF_ERROR(ForEachPrediction(frame0, motion, weights, 1, [&](int t, int v, const Eigen::Vector3d& p) {
    const Eigen::Index c = 3 * static_cast<Eigen::Index>(v);
    const Eigen::RowVector3d x = out.block<1, 3>(t, c);
    out.block<1, 3>(t - 1, c) = x - p.transpose();
  }));
  out.conservativeResize(motion.num_frames - 1, cols);  // drops the last row, in place (row-major)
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
