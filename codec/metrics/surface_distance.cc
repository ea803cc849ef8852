#include "codec/metrics/surface_distance.h"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace famc {

namespace {

constexpr int kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

double PointSegmentDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ap = p - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? ap.dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (ap - t * ab).squaredNorm();
}

double BoxDistanceSquared(const Eigen::Vector3d& p, const double* lo, const double* hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double below = lo[k] - p[k];
    const double above = p[k] - hi[k];
    const double d = below > 0 ? below : (above > 0 ? above : 0.0);
    d2 += d * d;
  }
  return d2;
}

}  // namespace

double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  // A triangle whose corner angle has sin < 1e-12 is a segment for all
  // practical purposes; its plane normal would be mostly rounding noise.
  if (n2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm()) {
    // The side tests ignore p's offset along n, so they locate p's projection.
    const Eigen::Vector3d ap = p - a;
    const bool inside = ab.cross(ap).dot(n) >= 0 && (c - b).cross(p - b).dot(n) >= 0 &&
                        (a - c).cross(p - c).dot(n) >= 0;
    if (inside) {
      const double h = ap.dot(n);
      return h * h / n2;
    }
  }
  // Outside the prism (or degenerate) the nearest point is on the boundary.
  return std::min({PointSegmentDistanceSquared(p, a, b), PointSegmentDistanceSquared(p, b, c),
                   PointSegmentDistanceSquared(p, c, a)});
}

TriangleBvh::TriangleBvh(const ConstVertexMap& vertices, const TriangleMatrix& triangles) {
  const int num_tris = static_cast<int>(triangles.rows());
  position_of_.assign(num_tris, -1);
  if (num_tris == 0) return;

  std::vector<Eigen::Vector3d> centroid(num_tris);
  for (int t = 0; t < num_tris; ++t) {
    centroid[t] = (vertices.row(triangles(t, 0)) + vertices.row(triangles(t, 1)) +
                   vertices.row(triangles(t, 2))).transpose() / 3.0;
  }
  std::vector<int32_t> order(num_tris);
  std::iota(order.begin(), order.end(), 0);
  nodes_.reserve(2 * (num_tris / kLeafSize + 1));

  // Median splits keep the depth at ~log2(T / kLeafSize), so recursion is safe.
  auto build = [&](auto&& self, int begin, int end) -> int {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{});
    Node node{};
    for (int k = 0; k < 3; ++k) { node.lo[k] = kInf; node.hi[k] = -kInf; }
    Eigen::Vector3d clo = Eigen::Vector3d::Constant(kInf);
    Eigen::Vector3d chi = Eigen::Vector3d::Constant(-kInf);
    for (int i = begin; i < end; ++i) {
      const int t = order[i];
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) {
          const double x = vertices(triangles(t, c), k);
          node.lo[k] = std::min(node.lo[k], x);
          node.hi[k] = std::max(node.hi[k], x);
        }
      }
      clo = clo.cwiseMin(centroid[t]);
      chi = chi.cwiseMax(centroid[t]);
    }
    const int count = end - begin;
    if (count <= kLeafSize) {
      node.first = begin;
      node.count = count;
      nodes_[id] = node;
      return id;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int mid = begin + count / 2;
    // Ties broken by index so the tree is the same with every std library.
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int32_t x, int32_t y) {
                       const double cx = centroid[x][axis], cy = centroid[y][axis];
                       return cx < cy || (cx == cy && x < y);
                     });
    self(self, begin, mid);  // left child lands at id + 1
    node.count = 0;
    node.first = self(self, mid, end);
    nodes_[id] = node;
    return id;
  };
  build(build, 0, num_tris);

  triangle_of_ = order;
  tri_.resize(9 * static_cast<size_t>(num_tris));
  for (int s = 0; s < num_tris; ++s) {
    const int t = order[s];
    position_of_[t] = s;
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) tri_[9 * s + 3 * c + k] = vertices(triangles(t, c), k);
    }
  }
}

double TriangleBvh::TriangleSlotDistanceSquared(const Eigen::Vector3d& p, int slot) const {
  const double* q = tri_.data() + 9 * static_cast<size_t>(slot);
  return PointTriangleDistanceSquared(p, Eigen::Vector3d(q[0], q[1], q[2]),
                                      Eigen::Vector3d(q[3], q[4], q[5]),
                                      Eigen::Vector3d(q[6], q[7], q[8]));
}

TriangleBvh::Nearest TriangleBvh::Query(const Eigen::Vector3d& p, int hint) const {
  Nearest best{kInf, -1};
  if (nodes_.empty()) return best;
  int hint_slot = -1;
  if (hint >= 0 && hint < num_triangles()) {
    hint_slot = position_of_[hint];
    best = {TriangleSlotDistanceSquared(p, hint_slot), hint};
  }
  // Stack of (node, lower bound). Each pop pushes at most two entries and the
  // depth is ~log2(T), so 128 entries cover any mesh that fits in memory.
  struct Entry { int node; double bound; };
  std::array<Entry, 128> stack;
  int top = 0;
  stack[top++] = {0, BoxDistanceSquared(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    // Exact pruning: nothing in a box can be nearer than the box itself.
    if (e.bound >= best.distance_squared) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (int s = node.first; s < node.first + node.count; ++s) {
        if (s == hint_slot) continue;
        const double d2 = TriangleSlotDistanceSquared(p, s);
        if (d2 < best.distance_squared) best = {d2, triangle_of_[s]};
      }
      continue;
    }
    const int l = e.node + 1, r = node.first;
    const double dl = BoxDistanceSquared(p, nodes_[l].lo, nodes_[l].hi);
    const double dr = BoxDistanceSquared(p, nodes_[r].lo, nodes_[r].hi);
    // Push the farther child first so the nearer one is explored first.
    if (dl <= dr) {
      if (dr < best.distance_squared) stack[top++] = {r, dr};
      if (dl < best.distance_squared) stack[top++] = {l, dl};
    } else {
      if (dl < best.distance_squared) stack[top++] = {l, dl};
      if (dr < best.distance_squared) stack[top++] = {r, dr};
    }
  }
  return best;
}

double CountSurfaceSamples(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                           double step) {
  double total = 0;
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = vertices.row(triangles(t, 1)).transpose() - p0;
    const Eigen::Vector3d e2 = vertices.row(triangles(t, 2)).transpose() - p0;
    const double longest =
        std::sqrt(std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()}));
    const double n = internal::SubdivisionCount(longest, step);
    total += n * n;
  }
  return total;
}

OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology) {
  OneSidedSurfaceDistance out;
  double max2 = 0;
  int last_triangle = -1, last_nearest = -1;
  ForEachSurfaceSample(from_vertices, from_triangles, step,
                       [&](const Eigen::Vector3d& s, int t) {
                         // Consecutive samples are close to each other, so the
                         // previous answer is a tight seed; on a shared topology
                         // the same triangle of the other mesh is a better one.
                         int hint = last_nearest;
                         if (same_topology && t != last_triangle) hint = t;
                         last_triangle = t;
                         const TriangleBvh::Nearest nearest = to.Query(s, hint);
                         last_nearest = nearest.triangle;
                         out.sum_squared += nearest.distance_squared;
                         max2 = std::max(max2, nearest.distance_squared);
                         ++out.num_samples;
                       });
  out.max = std::sqrt(max2);
  return out;
}

StatusOr<SurfaceDistance> ComputeSurfaceDistance(const ConstVertexMap& a_vertices,
                                                 const TriangleMatrix& a_triangles,
                                                 const ConstVertexMap& b_vertices,
                                                 const TriangleMatrix& b_triangles,
                                                 double step) {
  if (!std::isfinite(step) || step <= 0) {
    return InvalidArgumentError("surface distance: sampling step " + std::to_string(step) +
                                " must be finite and > 0");
  }
  if (a_triangles.rows() == 0 || b_triangles.rows() == 0) {
    return InvalidArgumentError(std::string("surface distance: mesh ") +
                                (a_triangles.rows() == 0 ? "A" : "B") + " has no triangles");
  }
  const double na = CountSurfaceSamples(a_vertices, a_triangles, step);
  const double nb = CountSurfaceSamples(b_vertices, b_triangles, step);
  if (!(na <= kMaxSurfaceSamples) || !(nb <= kMaxSurfaceSamples)) {
    return InvalidArgumentError("surface distance: " + std::to_string(std::max(na, nb)) +
                                " samples on one mesh exceed the limit of " +
                                std::to_string(static_cast<int64_t>(kMaxSurfaceSamples)) +
                                " (raise the sampling step)");
  }
  const bool same_topology = a_triangles.rows() == b_triangles.rows() && a_triangles == b_triangles;
  SurfaceDistance out;
  {
    const TriangleBvh bvh_b(b_vertices, b_triangles);
    out.a_to_b = SampledDistanceToSurface(a_vertices, a_triangles, bvh_b, step, same_topology);
  }
  {
    const TriangleBvh bvh_a(a_vertices, a_triangles);
    out.b_to_a = SampledDistanceToSurface(b_vertices, b_triangles, bvh_a, step, same_topology);
  }
  out.rms = std::sqrt((out.a_to_b.sum_squared + out.b_to_a.sum_squared) /
                      static_cast<double>(out.a_to_b.num_samples + out.b_to_a.num_samples));
  return out;
}

}  // namespace famc
