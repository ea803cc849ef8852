#include "codec/metrics/triangle_geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>  // cross()

namespace famc {

namespace {

double PointSegmentDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ap = p - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? ap.dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (ap - t * ab).squaredNorm();
}

}  // namespace

PreparedTriangle::PreparedTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    : corner_{a, b, c} {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  // A corner angle with sin < 1e-12 makes the normal mostly rounding noise:
  // such a triangle is a segment for all practical purposes.
  degenerate_ = !(n2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm());
  if (degenerate_) return;
  normal_ = n / std::sqrt(n2);
  for (int k = 0; k < 3; ++k) {
    // normal x edge points into the triangle for a counter-clockwise edge.
    edge_normal_[k] = normal_.cross(corner_[(k + 1) % 3] - corner_[k]).normalized();
  }
}

double PreparedTriangle::EdgesDistanceSquared(const Eigen::Vector3d& p) const {
  return std::min({PointSegmentDistanceSquared(p, corner_[0], corner_[1]),
                   PointSegmentDistanceSquared(p, corner_[1], corner_[2]),
                   PointSegmentDistanceSquared(p, corner_[2], corner_[0])});
}

double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  return PreparedTriangle(a, b, c).DistanceSquared(p);
}

}  // namespace famc
