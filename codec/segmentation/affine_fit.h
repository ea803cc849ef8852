// Regularised least-squares affine fit from normal-equation accumulators
// (paper eq. 2; DESIGN.md §4.2–4.3). Shared by motion segmentation (merge
// costs) and by the skinning stage (per-cluster transforms), so both solve
// exactly the same problem.
//
// For a cluster with frame-0 points h_p = (x, y, z, 1) and frame-t points x_p:
//   A_t = argmin_A  sum_p ||A h_p - x_p||^2 + lambda ||L(A)||_F^2
// where L(A) is the 3x3 linear part (the translation column is free, so the
// fit is invariant to translating either frame). With
//   S   = sum_p h_p h_p^T + lambda diag(1,1,1,0)   (4x4, positive definite for
//                                                    lambda > 0 and n >= 1)
//   M_t = sum_p x_p h_p^T                          (3x4)
// the solution is A_t = M_t S^-1 and the minimum is
//   sum_p |x_p|^2 - tr(M_t S^-1 M_t^T).
//
// Why a ridge: a single vertex (rank-1 S), a collinear or a flat cluster
// (rank 2 or 3) has directions no data constrains; the ridge fixes them to the
// smallest linear part, so the transform stays finite and the cluster's own
// points are still fitted (to within O(lambda / (n sigma^2))). lambda is one
// value for the whole animation (ridge x squared frame-0 bbox diagonal), so
// the regularised errors of clusters add up and merge costs compare fairly.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// One 3x4 affine transform: columns 0..2 the linear part, column 3 the
// translation; maps homogeneous frame-0 positions to frame-t positions.
using Affine3x4 = Eigen::Matrix<double, 3, 4>;

struct AffineFitOptions {
  // Ridge on the linear part, as a fraction of the squared frame-0 bounding-box
  // diagonal (dimensionless; lambda = ridge * diag0^2). Must be > 0 and < 1.
  double ridge = 1e-6;
  Status Validate() const;
};

// lambda for an animation whose frame-0 diagonal is `diag0` (input units);
// falls back to `ridge` itself when diag0 is 0 (a single point).
double RidgeLambda(const AffineFitOptions& options, double diag0);

// S with the ridge added: gram + lambda diag(1,1,1,0). `gram` = sum h h^T.
Eigen::Matrix4d RegularisedGram(const Eigen::Matrix4d& gram, double lambda);

// A = M S^-1 for the regularised S of `gram` (Cholesky of the 4x4).
// Precondition: gram is a sum of h h^T over >= 1 point, lambda > 0.
Affine3x4 SolveAffine(const Eigen::Matrix4d& gram, const Affine3x4& moment, double lambda);

// Fits every cluster's transform for every frame (paper eq. 2) directly from
// an animation and a label per vertex (labels in [0, num_clusters), V of
// them). Returns K x F transforms, cluster-major: entry k * F + t is A_t^k, in
// the animation's own coordinates (internally frames are centred on their
// barycenters for accuracy; the result is the same transform). A cluster
// without vertices gets the identity. Accumulation is parallel over frames,
// each (cluster, frame) summed over vertices in vertex order: deterministic.
// Fails on a size mismatch or a label out of range (naming the vertex).
StatusOr<std::vector<Affine3x4>> FitClusterTransforms(const Animation& animation, const std::vector<int32_t>& labels,
                                                      int num_clusters, double lambda);

// Frame t's barycenter, as FitClusterTransforms centres the frames (the
// same doubles).
std::vector<Eigen::Vector3d> FrameCentres(const Animation& animation);

// FitClusterTransforms of the same animation held vertex-major
// (positions[(v * F + t) * 3 + r]), given its FrameCentres: the same
// transforms, bit for bit (the same sums in the same order).
StatusOr<std::vector<Affine3x4>> FitClusterTransformsVertexMajor(const double* positions, int num_vertices,
                                                                 int num_frames,
                                                                 const std::vector<Eigen::Vector3d>& centre,
                                                                 const std::vector<int32_t>& labels, int num_clusters,
                                                                 double lambda);

}  // namespace famc
