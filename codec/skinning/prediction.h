// Skinning prediction (paper eq. 1; DESIGN.md §4.5) and the global-motion
// helpers (DESIGN.md §4.1).
//
//   x_hat_t^v = sum_k w_v^k A_t^k chi_1^v        (paper eq. 1)
//   e_t^v     = chi_t^v - x_hat_t^v               (paper eq. 3; the caller subtracts)
//
// Closed loop: call with the decoded frame 0, the decoded transforms and the
// dequantized weights, exactly what the decoder has, so both sides compute
// bit-identical predictions (the loop over vertices is parallel, but every
// output value is computed by one thread in a fixed order of operations).
#pragma once

#include <Eigen/Core>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/skinning_weights.h"

namespace famc {

// F x 3 barycenter trajectory, row t = mean position of frame t (input units).
using BarycenterTrajectory = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Predicted positions, F x 3V in the Animation layout (row t = frame t as
// x0 y0 z0 x1 ...), F = motion.num_frames, V = frame0.rows(). Fails on size
// mismatches or a weight naming a cluster outside the motion.
StatusOr<PositionMatrix> PredictPositions(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                          const SkinningWeights& weights);

// The residual of frames 1..F-1 against that prediction, (F-1) x 3V:
// target.row(t) - PredictPositions(...).row(t) for t >= 1, the same doubles,
// without the F x 3V prediction ever being held (the encoder's peak memory
// when nothing else needs the prediction). `target` is F x 3V; F >= 2.
StatusOr<PositionMatrix> PredictionResidual(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                            const SkinningWeights& weights, const PositionMatrix& target);
// The same residual in the target's own storage (the target is consumed:
// row t - 1 is overwritten once row t is read, then the last row dropped),
// so that only one F x 3V matrix is ever held.
// *x -= PredictionResidual(frame0, motion, weights, target), value by value
// (the same doubles as subtracting the residual made whole), without making
// the residual; x is (F-1) x 3V.
Status SubtractPredictionResidual(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                  const SkinningWeights& weights, const PositionMatrix& target, PositionMatrix* x);
StatusOr<PositionMatrix> PredictionResidualInPlace(ConstVertexPositionsRef frame0, const AffineMotion& motion,
                                                   const SkinningWeights& weights, PositionMatrix&& target);

// Per-frame barycenters of an animation (the global motion the reference
// codes before everything else). Summed in vertex order: deterministic.
BarycenterTrajectory FrameBarycenters(const Animation& animation);

// Subtracts (Add: adds back) barycenters.row(t) from every vertex of frame t.
// Fails if barycenters has not F rows.
Status SubtractGlobalMotion(const BarycenterTrajectory& barycenters, Animation* animation);
Status AddGlobalMotion(const BarycenterTrajectory& barycenters, Animation* animation);

}  // namespace famc
