#include "codec/metrics/surface_distance.h"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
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

PreparedTriangle::PreparedTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c)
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

double PreparedTriangle::DistanceSquared(const Eigen::Vector3d& p) const {
  return DistanceSquaredIfBelow(p, kInf);
}

bool PreparedTriangle::MayComeWithin(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c, double radius) const {
  if (degenerate_) return true;
  // Separating directions: the normal (both ways) and the three inward edge
  // normals. This triangle lies in each one's half-space, so if the other
  // triangle's corners are all farther than `radius` beyond it, so is every
  // point of the other triangle.
  const double h0 = normal_.dot(a - corner_[0]), h1 = normal_.dot(b - corner_[0]),
               h2 = normal_.dot(c - corner_[0]);
  if (std::min({h0, h1, h2}) > radius || std::max({h0, h1, h2}) < -radius) return false;
  for (int k = 0; k < 3; ++k) {
    if (edge_normal_[k].dot(a - corner_[k]) < -radius && edge_normal_[k].dot(b - corner_[k]) < -radius &&
        edge_normal_[k].dot(c - corner_[k]) < -radius) {
      return false;
    }
  }
  return true;
}

double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return PreparedTriangle(a, b, c).DistanceSquared(p);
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
  tri_.resize(num_tris);
  box_.resize(num_tris);
  for (int s = 0; s < num_tris; ++s) {
    const int t = order[s];
    position_of_[t] = s;
    tri_[s] = PreparedTriangle(vertices.row(triangles(t, 0)).transpose(),
                               vertices.row(triangles(t, 1)).transpose(),
                               vertices.row(triangles(t, 2)).transpose());
    for (int k = 0; k < 3; ++k) {
      box_[s].lo[k] = std::min({tri_[s].corner(0)[k], tri_[s].corner(1)[k], tri_[s].corner(2)[k]});
      box_[s].hi[k] = std::max({tri_[s].corner(0)[k], tri_[s].corner(1)[k], tri_[s].corner(2)[k]});
    }
  }
}

TriangleBvh::Nearest TriangleBvh::Query(const Eigen::Vector3d& p, int hint) const {
  Nearest best{kInf, -1};
  if (nodes_.empty()) return best;
  int hint_slot = -1;
  if (hint >= 0 && hint < num_triangles()) {
    hint_slot = position_of_[hint];
    best = {tri_[hint_slot].DistanceSquared(p), hint};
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
        const double d2 = tri_[s].DistanceSquaredIfBelow(p, best.distance_squared);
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

void TriangleBvh::CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 double radius, std::vector<int32_t>* out) const {
  if (nodes_.empty()) return;
  const double r2 = radius * radius;
  auto box_box = [&](const double* blo, const double* bhi) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double gap = std::max({blo[k] - hi[k], lo[k] - bhi[k], 0.0});
      d2 += gap * gap;
    }
    return d2;
  };
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_box(node.lo, node.hi) > r2) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      continue;
    }
    for (int s = node.first; s < node.first + node.count; ++s) {
      if (box_box(box_[s].lo, box_[s].hi) <= r2) out->push_back(triangle_of_[s]);
    }
  }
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
                                                 const ConstVertexMap& to_vertices,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology,
                                                 const TriangleBvh* from_index) {
  OneSidedSurfaceDistance out;
  double max2 = 0;
  auto record = [&](double d2) {
    out.sum_squared += d2;
    max2 = std::max(max2, d2);
    ++out.num_samples;
  };
  if (!same_topology) {
    // Consecutive samples are close to each other, so the previous answer is
    // a tight seed for the next search.
    int last_nearest = -1;
    ForEachSurfaceSample(from_vertices, from_triangles, step, [&](const Eigen::Vector3d& s, int) {
      const TriangleBvh::Nearest nearest = to.Query(s, last_nearest);
      last_nearest = nearest.triangle;
      record(nearest.distance_squared);
    });
    out.max = std::sqrt(max2);
    return out;
  }

  // Shared topology. A triangle with many samples is split at its edge
  // midpoints into 4 regions (corner 0, 1, 2, centre) with a candidate list
  // each, which drops the neighbours that only touch the far corners.
  // Triangles are visited in groups of kGroup consecutive ones in the order
  // of a BVH over `from` (so a group is compact), with one box query per
  // group; each triangle then keeps the group's triangles near its own box.
  constexpr int kGroup = 8;
  std::optional<TriangleBvh> own_index;
  if (from_index == nullptr) from_index = &own_index.emplace(from_vertices, from_triangles);
  const std::vector<int32_t>& order = from_index->triangles_in_leaf_order();
  const int num_from = static_cast<int>(order.size());
  std::vector<int32_t> group_near, near;
  std::array<std::vector<int32_t>, 4> lists;
  struct TriangleInfo { Eigen::Vector3d lo, hi; double radius; };
  std::array<TriangleInfo, kGroup> info;
  for (int g0 = 0; g0 < num_from; g0 += kGroup) {
  const int g1 = std::min(num_from, g0 + kGroup);
  Eigen::Vector3d glo = Eigen::Vector3d::Constant(kInf), ghi = -glo;
  double gradius = 0;
  for (int i = g0; i < g1; ++i) {
    const int t = order[i];
    TriangleInfo& ti = info[i - g0];
    ti.lo = Eigen::Vector3d::Constant(kInf);
    ti.hi = -ti.lo;
    double radius = 0, extent = 0;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = from_vertices.row(from_triangles(t, c)).transpose();
      const Eigen::Vector3d b = to_vertices.row(from_triangles(t, c)).transpose();
      ti.lo = ti.lo.cwiseMin(a);
      ti.hi = ti.hi.cwiseMax(a);
      radius = std::max(radius, (a - b).norm());
      extent = std::max(extent, a.cwiseAbs().maxCoeff());
    }
    // Slack for the rounding of the samples (which may leave the triangle by
    // an ulp) and of the bound itself: it only lengthens the lists.
    ti.radius = radius * (1 + 1e-9) + 1e-12 * extent;
    glo = glo.cwiseMin(ti.lo);
    ghi = ghi.cwiseMax(ti.hi);
    gradius = std::max(gradius, ti.radius);
  }
  group_near.clear();
  to.CollectNearBox(glo, ghi, gradius, &group_near);
  for (int i = g0; i < g1; ++i) {
    const int t = order[i];
    const TriangleInfo& ti = info[i - g0];
    const double radius = ti.radius;
    near.clear();
    for (int32_t c : group_near) {
      if (to.BoxDistanceSquaredToTriangleBox(c, ti.lo, ti.hi) <= radius * radius) near.push_back(c);
    }
    Eigen::Vector3d a[3];
    for (int c = 0; c < 3; ++c) a[c] = from_vertices.row(from_triangles(t, c)).transpose();

    const Eigen::Vector3d e1 = a[1] - a[0], e2 = a[2] - a[0];
    const int n = internal::TriangleSubdivision(e1, e2, step);
    // Only large triangles (>= 64 samples) repay the 4 extra list filters.
    const bool split = n >= 8;
    const Eigen::Vector3d m01 = 0.5 * (a[0] + a[1]), m12 = 0.5 * (a[1] + a[2]),
                          m20 = 0.5 * (a[2] + a[0]);
    const std::array<std::array<Eigen::Vector3d, 3>, 4> region = {{
        {a[0], m01, m20}, {m01, a[1], m12}, {m20, m12, a[2]}, {m01, m12, m20}}};
    // Whole-triangle list first, then (if split) each region's list from it,
    // with a box test before the separating-direction bounds.
    const PreparedTriangle from_tri(a[0], a[1], a[2]);
    std::vector<int32_t>& whole = lists[split ? 3 : 0];
    whole.clear();
    whole.push_back(t);  // the seed: first, so later ones are pruned early
    for (int32_t c : near) {
      if (c == t) continue;
      const PreparedTriangle& tc = to.triangle(c);
      if (tc.MayComeWithin(a[0], a[1], a[2], radius) &&
          from_tri.MayComeWithin(tc.corner(0), tc.corner(1), tc.corner(2), radius)) {
        whole.push_back(c);
      }
    }
    if (split) {
      // lists[3] (the centre) is last so the whole list survives until the
      // corner lists are made; the centre list is then filtered in place.
      for (int r = 0; r < 4; ++r) {
        const std::array<Eigen::Vector3d, 3>& q = region[r];
        const Eigen::Vector3d rlo = q[0].cwiseMin(q[1]).cwiseMin(q[2]).array() - radius;
        const Eigen::Vector3d rhi = q[0].cwiseMax(q[1]).cwiseMax(q[2]).array() + radius;
        const PreparedTriangle from_region(q[0], q[1], q[2]);
        std::vector<int32_t>& list = lists[r];
        size_t kept = 0;
        const size_t size = whole.size();
        if (r < 3) list.clear();
        for (size_t i = 0; i < size; ++i) {
          const int32_t c = whole[i];
          const PreparedTriangle& tc = to.triangle(c);
          bool keep = c == t;
          if (!keep) {
            const Eigen::Vector3d clo = tc.corner(0).cwiseMin(tc.corner(1)).cwiseMin(tc.corner(2));
            const Eigen::Vector3d chi = tc.corner(0).cwiseMax(tc.corner(1)).cwiseMax(tc.corner(2));
            keep = (clo.array() <= rhi.array()).all() && (chi.array() >= rlo.array()).all() &&
                   tc.MayComeWithin(q[0], q[1], q[2], radius) &&
                   from_region.MayComeWithin(tc.corner(0), tc.corner(1), tc.corner(2), radius);
          }
          if (!keep) continue;
          if (r < 3) {
            list.push_back(c);
          } else {
            whole[kept++] = c;  // in place: kept <= i
          }
        }
        if (r == 3) whole.resize(kept);
      }
    }
    internal::ForEachTriangleSample(a[0], e1, e2, n, [&](const Eigen::Vector3d& s, double u,
                                                         double v) {
      int r = 0;
      if (split) r = u + v <= 0.5 ? 0 : (u >= 0.5 ? 1 : (v >= 0.5 ? 2 : 3));
      double best = kInf;
      for (int32_t c : lists[r]) best = std::min(best, to.triangle(c).DistanceSquaredIfBelow(s, best));
      record(best);
    });
  }
  }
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
  const TriangleBvh bvh_a(a_vertices, a_triangles);
  const TriangleBvh bvh_b(b_vertices, b_triangles);
  out.a_to_b = SampledDistanceToSurface(a_vertices, a_triangles, b_vertices, bvh_b, step,
                                        same_topology, &bvh_a);
  out.b_to_a = SampledDistanceToSurface(b_vertices, b_triangles, a_vertices, bvh_a, step,
                                        same_topology, &bvh_b);
  out.rms = std::sqrt((out.a_to_b.sum_squared + out.b_to_a.sum_squared) /
                      static_cast<double>(out.a_to_b.num_samples + out.b_to_a.num_samples));
  return out;
}

}  // namespace famc
