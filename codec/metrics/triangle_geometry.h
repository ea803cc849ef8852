// Point-to-triangle distance for the surface-distance metric
// (surface_distance.h): a triangle prepared once for many queries, and the
// one-off form of the same computation.
#pragma once

#include <algorithm>
#include <limits>

#include <Eigen/Core>

namespace famc {

// A triangle prepared for repeated point-distance queries: unit normal and
// unit in-plane edge normals (pointing inward), computed once.
//
// Distance rule (plain double arithmetic): with h the signed distance of p to
// the triangle's plane and σ_k the signed in-plane distances to the three edge
// lines, the squared distance is h² when every σ_k >= 0 (p's projection is
// inside), else the smallest squared distance to the three edges (segments).
// Triangles with a corner angle of sin < 1e-12 (zero area: a segment or a
// point) are treated as their three edges.
class PreparedTriangle {
 public:
  PreparedTriangle() = default;
  PreparedTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

  // Squared distance from p to the closed triangle, input units².
  double DistanceSquared(const Eigen::Vector3d& p) const {
    return DistanceSquaredIfBelow(p, std::numeric_limits<double>::infinity());
  }
  // The same when it is < `bound`; otherwise some value >= bound (a cheap
  // lower bound, h² + (largest edge-line violation)², is used to skip the
  // exact computation). The search loops prune with it.
  double DistanceSquaredIfBelow(const Eigen::Vector3d& p, double bound) const;

  const Eigen::Vector3d& corner(int k) const { return corner_[k]; }
  // True for a zero-area triangle (then normal() and edge_normal() are unset).
  bool degenerate() const { return degenerate_; }
  // Unit normal of (b − a) x (c − a).
  const Eigen::Vector3d& normal() const { return normal_; }
  // Unit in-plane normal of edge k (corner k to corner k + 1 mod 3), pointing inward.
  const Eigen::Vector3d& edge_normal(int k) const { return edge_normal_[k]; }

 private:
  double EdgesDistanceSquared(const Eigen::Vector3d& p) const;

  Eigen::Vector3d corner_[3];
  Eigen::Vector3d normal_;          // unit normal of (b − a) x (c − a)
  Eigen::Vector3d edge_normal_[3];  // unit, in-plane, inward, of edges ab, bc, ca
  bool degenerate_ = true;
};

// Squared Euclidean distance from p to the nearest point of the closed
// triangle (a, b, c): PreparedTriangle(a, b, c).DistanceSquared(p).
double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c);

// Inline: the search loops call it once per candidate triangle and sample.
inline double PreparedTriangle::DistanceSquaredIfBelow(const Eigen::Vector3d& p, double bound) const {
  if (degenerate_) return EdgesDistanceSquared(p);
  const double h = normal_.dot(p - corner_[0]);
  const double h2 = h * h;
  if (h2 >= bound) return h2;  // the plane is no farther than the triangle
  const double s0 = edge_normal_[0].dot(p - corner_[0]);
  const double s1 = edge_normal_[1].dot(p - corner_[1]);
  const double s2 = edge_normal_[2].dot(p - corner_[2]);
  if (s0 >= 0 && s1 >= 0 && s2 >= 0) return h2;
  // Outside an edge line by o, the in-plane distance is at least o.
  const double o = -std::min({s0, s1, s2});
  const double lower = h2 + o * o;
  if (lower >= bound) return lower;
  return EdgesDistanceSquared(p);
}

}  // namespace famc
