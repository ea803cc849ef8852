// Per-cluster affine motion (paper eq. 2; DESIGN.md §4.3) and the reference
// software's control-point representation of it.
//
// Transforms: for cluster k and frame t, the 3x4 matrix
//   A_t^k = argmin_A sum_{p in k} ||A chi_1^p - chi_t^p||^2   (+ ridge, affine_fit.h)
// which maps homogeneous frame-0 positions to frame-t positions. Frame 0's
// transform is (up to the ridge) the identity.
//
// Control points *(ref)*: cluster k's motion is sent as the trajectories of 4
// points, fixed by the cluster's frame-0 geometry:
//   q0 = c,  q1 = c + (dx,0,0),  q2 = c + (0,dy,0),  q3 = c + (0,0,dz)
// with c the frame-0 barycenter of the cluster and d_axis the largest absolute
// extent |p_axis - c_axis| over the cluster's frame-0 points. Frame t's points
// are A_t^k q_i. The decoder rebuilds
//   L = [ (Q1 - Q0)/dx, (Q2 - Q0)/dy, (Q3 - Q0)/dz ],  translation = Q0 - L c
// which inverts the forward map exactly (to rounding) whenever d > 0. Guard:
// an extent below the floor (ControlFrameOptions) is raised to it, so a flat,
// collinear or single-vertex cluster still has 4 distinct points and a finite
// inverse. Encoder and decoder must compute the ControlFrames from the same
// (decoded) frame 0 and partition.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/mesh/partition.h"
#include "codec/segmentation/affine_fit.h"

namespace famc {

// V x 3 row-major positions (row v = vertex v), e.g. Animation::frame(0).
using VertexPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using ConstVertexPositionsRef = Eigen::Ref<const VertexPositions>;

// K clusters x F frames of 3x4 transforms. Storage is cluster-major:
// transform (k, t) is the 12 doubles at 12 * (k * F + t), row-major 3x4
// (row r = output coordinate r; columns x, y, z, translation), so a cluster's
// trajectory of any coefficient has stride 12.
struct AffineMotion {
  int num_clusters = 0;
  int num_frames = 0;
  std::vector<double> coefficients;  // K * F * 12

  using Map3x4 = Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>;
  using ConstMap3x4 = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>;
  ConstMap3x4 transform(int k, int t) const { return ConstMap3x4(coefficients.data() + Offset(k, t)); }
  Map3x4 transform(int k, int t) { return Map3x4(coefficients.data() + Offset(k, t)); }

  // Identity transforms for K x F.
  static AffineMotion Identity(int num_clusters, int num_frames);
  // Sizes consistent and every coefficient finite; `what` names it.
  Status Validate(const std::string& what) const;

 private:
  size_t Offset(int k, int t) const {
    return 12 * (static_cast<size_t>(k) * static_cast<size_t>(num_frames) + static_cast<size_t>(t));
  }
};

// Fits A_t^k for every cluster and frame (paper eq. 2) with the ridge of
// `options` (lambda = ridge * diag0^2 of `animation`). Parallel over frames and
// clusters, deterministic. Fails if the partition does not match V.
StatusOr<AffineMotion> FitAffineMotion(const Animation& animation, const Partition& partition,
                                       const AffineFitOptions& options = {});

struct ControlFrameOptions {
  // An extent d_axis below this fraction of the cluster's largest extent is
  // raised to it (dimensionless, in [0, 1)).
  double relative_floor = 1e-3;
  // ... and never below this fraction of the whole frame 0's bounding-box
  // diagonal, which also serves single-vertex clusters (dimensionless, > 0).
  double absolute_floor = 1e-4;
  Status Validate() const;
};

// A cluster's control-point frame: barycenter c and the guarded extents d
// (input units, every d > 0).
struct ControlFrame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent = Eigen::Vector3d::Ones();
};

// One ControlFrame per cluster from frame-0 positions (V x 3) and a partition.
StatusOr<std::vector<ControlFrame>> ComputeControlFrames(ConstVertexPositionsRef frame0, const Partition& partition,
                                                         const ControlFrameOptions& options = {});

// K x F x 4 control points. Storage cluster-major like AffineMotion: the 4
// points of (k, t) are the 12 doubles at 12 * (k * F + t) as q0 q1 q2 q3, each
// x y z. Trajectory of one coordinate of one point: stride 12.
struct ControlPointTrajectories {
  int num_clusters = 0;
  int num_frames = 0;
  std::vector<double> coordinates;  // K * F * 12

  // Point i (0..3) of cluster k at frame t.
  Eigen::Map<const Eigen::Vector3d> point(int k, int t, int i) const {
    return Eigen::Map<const Eigen::Vector3d>(coordinates.data() + Offset(k, t) + 3 * i);
  }
  Eigen::Map<Eigen::Vector3d> point(int k, int t, int i) {
    return Eigen::Map<Eigen::Vector3d>(coordinates.data() + Offset(k, t) + 3 * i);
  }

 private:
  size_t Offset(int k, int t) const {
    return 12 * (static_cast<size_t>(k) * static_cast<size_t>(num_frames) + static_cast<size_t>(t));
  }
};

// Q_i(k, t) = A_t^k q_i(k). Fails if frames.size() != K.
StatusOr<ControlPointTrajectories> AffineToControlPoints(const AffineMotion& motion,
                                                         const std::vector<ControlFrame>& frames);
// The exact inverse (see the header comment). Fails if frames.size() != K.
StatusOr<AffineMotion> ControlPointsToAffine(const ControlPointTrajectories& points,
                                             const std::vector<ControlFrame>& frames);

}  // namespace famc
