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

TriangleGrid::TriangleGrid(const ConstVertexMap& vertices, const TriangleMatrix& triangles) {
  const int num_tris = static_cast<int>(triangles.rows());
  box_.resize(num_tris);
  first_cell_.assign(3 * static_cast<size_t>(num_tris), 0);
  cell_start_.assign(2, 0);
  if (num_tris == 0) return;
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  double mean_extent = 0;
  for (int t = 0; t < num_tris; ++t) {
    Box& b = box_[t];
    double extent = 0;
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min({vertices(triangles(t, 0), k), vertices(triangles(t, 1), k),
                          vertices(triangles(t, 2), k)});
      b.hi[k] = std::max({vertices(triangles(t, 0), k), vertices(triangles(t, 1), k),
                          vertices(triangles(t, 2), k)});
      lo[k] = std::min(lo[k], b.lo[k]);
      hi[k] = std::max(hi[k], b.hi[k]);
      extent = std::max(extent, b.hi[k] - b.lo[k]);
    }
    mean_extent += extent / num_tris;
  }
  double cell = 0.6 * mean_extent;
  if (!(cell > 0)) cell = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(cell > 0)) cell = 1.0;  // every triangle is the same point
  const double max_cells = 32.0 * num_tris + 64;
  auto count_cells = [&](double c) {
    double total = 1;
    for (int k = 0; k < 3; ++k) total *= std::floor((hi[k] - lo[k]) / c) + 1;
    return total;
  };
  while (count_cells(cell) > max_cells) cell *= 1.25;
  for (int k = 0; k < 3; ++k) {
    origin_[k] = lo[k];
    dims_[k] = static_cast<int>(std::floor((hi[k] - lo[k]) / cell)) + 1;
  }
  inv_cell_ = 1.0 / cell;
  for (int k = 0; k < 3; ++k) magnitude_ = std::max({magnitude_, std::abs(lo[k]), std::abs(hi[k])});
  const size_t num_cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  // Two passes (count, then fill) into one CSR array.
  std::vector<int32_t> last_cell(3 * static_cast<size_t>(num_tris));
  cell_start_.assign(num_cells + 1, 0);
  for (int t = 0; t < num_tris; ++t) {
    for (int k = 0; k < 3; ++k) {
      first_cell_[3 * t + k] = CellOf(k, box_[t].lo[k]);
      last_cell[3 * t + k] = CellOf(k, box_[t].hi[k]);
    }
    const int32_t* f = &first_cell_[3 * t];
    const int32_t* l = &last_cell[3 * t];
    for (int z = f[2]; z <= l[2]; ++z)
      for (int y = f[1]; y <= l[1]; ++y)
        for (int x = f[0]; x <= l[0]; ++x)
          ++cell_start_[(static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x + 1];
  }
  for (size_t c = 0; c < num_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  entries_.resize(cell_start_[num_cells]);
  std::vector<int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < num_tris; ++t) {
    const int32_t* f = &first_cell_[3 * t];
    const int32_t* l = &last_cell[3 * t];
    for (int z = f[2]; z <= l[2]; ++z)
      for (int y = f[1]; y <= l[1]; ++y)
        for (int x = f[0]; x <= l[0]; ++x)
          entries_[fill[(static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x]++] = t;
  }
}

int TriangleGrid::CellOf(int k, double x) const {
  // floor((x − origin) / cell) is monotone in x, so overlapping intervals map
  // to overlapping cell ranges.
  const double c = std::floor((x - origin_[k]) * inv_cell_);
  if (!(c > 0)) return 0;
  return c >= dims_[k] - 1 ? dims_[k] - 1 : static_cast<int>(c);
}

void TriangleGrid::CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                  double radius, std::vector<int32_t>* out) const {
  if (box_.empty()) return;
  const double r2 = radius * radius;
  // The cell range is widened (relative 1e-9, and 1e-12 x the coordinates'
  // magnitude) so that rounding in the
  // box-distance test below cannot admit a box outside it.
  double magnitude = magnitude_;
  for (int k = 0; k < 3; ++k) magnitude = std::max({magnitude, std::abs(lo[k]), std::abs(hi[k])});
  const double reach = radius * (1 + 1e-9) + 1e-12 * magnitude;
  int q0[3], q1[3];
  for (int k = 0; k < 3; ++k) {
    q0[k] = CellOf(k, lo[k] - reach);
    q1[k] = CellOf(k, hi[k] + reach);
  }
  for (int z = q0[2]; z <= q1[2]; ++z) {
    for (int y = q0[1]; y <= q1[1]; ++y) {
      for (int x = q0[0]; x <= q1[0]; ++x) {
        const size_t cell = (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x;
        for (int32_t e = cell_start_[cell]; e < cell_start_[cell + 1]; ++e) {
          const int32_t t = entries_[e];
          const int32_t* f = &first_cell_[3 * static_cast<size_t>(t)];
          // Reported once: in the first cell shared by its range and the query's.
          if (std::max(f[0], q0[0]) != x || std::max(f[1], q0[1]) != y ||
              std::max(f[2], q0[2]) != z) {
            continue;
          }
          const Box& b = box_[t];
          double d2 = 0;
          for (int k = 0; k < 3; ++k) {
            const double gap = std::max({b.lo[k] - hi[k], lo[k] - b.hi[k], 0.0});
            d2 += gap * gap;
          }
          if (d2 <= r2) out->push_back(t);
        }
      }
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

namespace {

// Triangle t of the mesh, prepared, by triangle index.
std::vector<PreparedTriangle> PrepareTriangles(const ConstVertexMap& vertices,
                                               const TriangleMatrix& triangles) {
  std::vector<PreparedTriangle> out(triangles.rows());
  for (int t = 0; t < static_cast<int>(out.size()); ++t) {
    out[t] = PreparedTriangle(vertices.row(triangles(t, 0)).transpose(),
                              vertices.row(triangles(t, 1)).transpose(),
                              vertices.row(triangles(t, 2)).transpose());
  }
  return out;
}

// The shared-topology path of SampledDistanceToSurface (see the header):
// `to_tris` (by triangle index) and `grid` describe the other mesh, on the
// same triangle list `from_triangles`.
OneSidedSurfaceDistance SameTopologyDistance(const ConstVertexMap& from_vertices,
                                             const TriangleMatrix& from_triangles,
                                             const ConstVertexMap& to_vertices,
                                             const std::vector<PreparedTriangle>& to_tris,
                                             const TriangleGrid& grid, double step) {
  OneSidedSurfaceDistance out;
  double max2 = 0;
  auto record = [&](double d2) {
    out.sum_squared += d2;
    max2 = std::max(max2, d2);
    ++out.num_samples;
  };
  // Slack for rounding (of the samples, which may leave t by
  // an ulp, of R_t and of the affine bounds): it only lengthens the lists.
  double extent = 0;
  for (Eigen::Index i = 0; i < from_vertices.rows(); ++i) {
    extent = std::max(extent, from_vertices.row(i).cwiseAbs().maxCoeff());
  }
  for (Eigen::Index i = 0; i < to_vertices.rows(); ++i) {
    extent = std::max(extent, to_vertices.row(i).cwiseAbs().maxCoeff());
  }
  const double slack = 1e-12 * extent;
  const int num_from = static_cast<int>(from_triangles.rows());
  // The candidates of t (structure of arrays, so the bound pass vectorises),
  // each with its affine lower bound f(u, v) = f0 + u·fu + v·fv of the
  // distance from the sample at barycentric (u, v) of t (slack included).
  std::vector<const PreparedTriangle*> cand_tri;
  std::vector<double> cand_f0, cand_fu, cand_fv;
  // The samples of t (structure of arrays) and their best squared distance.
  std::vector<double> su, sv, sx, sy, sz, sbest;
  struct Block { double umin, umax, vmin, vmax, best; };
  std::vector<Block> blocks;
  std::vector<int32_t> near;
  for (int t = 0; t < num_from; ++t) {
    Eigen::Vector3d a[3];
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
    double radius = 0;
    for (int c = 0; c < 3; ++c) {
      a[c] = from_vertices.row(from_triangles(t, c)).transpose();
      const Eigen::Vector3d b = to_vertices.row(from_triangles(t, c)).transpose();
      lo = lo.cwiseMin(a[c]);
      hi = hi.cwiseMax(a[c]);
      radius = std::max(radius, (a[c] - b).norm());
    }
    radius = radius * (1 + 1e-9) + slack;
    near.clear();
    grid.CollectNearBox(lo, hi, radius, &near);
    const PreparedTriangle from_tri(a[0], a[1], a[2]);
    cand_tri.clear();
    cand_f0.clear();
    cand_fu.clear();
    cand_fv.clear();
    for (int32_t c : near) {
      if (c == t) continue;
      const PreparedTriangle& tc = to_tris[c];
      // Separating directions w (unit): dist(s, c) >= min over c of w·x − w·s,
      // affine in s. g[k] is that bound at t's corner k; over t it is at
      // least the smallest g[k]. Keep the direction largest at the centroid.
      bool drop = false;
      double best_sum = -kInf, g_best[3] = {0, 0, 0};
      auto consider = [&](double g0, double g1, double g2) {
        if (std::min({g0, g1, g2}) - slack >= radius) drop = true;
        if (g0 + g1 + g2 > best_sum) {
          best_sum = g0 + g1 + g2;
          g_best[0] = g0;
          g_best[1] = g1;
          g_best[2] = g2;
        }
      };
      if (!tc.degenerate()) {
        const Eigen::Vector3d& nc = tc.normal();
        double h[3];
        for (int k = 0; k < 3; ++k) h[k] = nc.dot(a[k] - tc.corner(0));
        consider(h[0], h[1], h[2]);
        consider(-h[0], -h[1], -h[2]);
        for (int e = 0; e < 3 && !drop; ++e) {
          const Eigen::Vector3d& ge = tc.edge_normal(e);
          consider(-ge.dot(a[0] - tc.corner(e)), -ge.dot(a[1] - tc.corner(e)),
                   -ge.dot(a[2] - tc.corner(e)));
        }
      }
      if (!drop && !from_tri.degenerate()) {
        // t's own directions: its normal (constant over t) and its outward
        // edge normals.
        const Eigen::Vector3d& nt = from_tri.normal();
        double cmin = kInf, cmax = -kInf;
        for (int k = 0; k < 3; ++k) {
          const double x = nt.dot(tc.corner(k) - a[0]);
          cmin = std::min(cmin, x);
          cmax = std::max(cmax, x);
        }
        consider(cmin, cmin, cmin);
        consider(-cmax, -cmax, -cmax);
        for (int e = 0; e < 3 && !drop; ++e) {
          const Eigen::Vector3d& ge = from_tri.edge_normal(e);
          double m = -kInf;
          for (int k = 0; k < 3; ++k) m = std::max(m, ge.dot(tc.corner(k) - a[e]));
          double g[3];
          for (int k = 0; k < 3; ++k) g[k] = ge.dot(a[k] - a[e]) - m;
          consider(g[0], g[1], g[2]);
        }
      }
      if (drop) continue;
      cand_tri.push_back(&tc);
      cand_f0.push_back(g_best[0] - slack);
      cand_fu.push_back(g_best[1] - g_best[0]);
      cand_fv.push_back(g_best[2] - g_best[0]);
    }
    // Samples first, with the same-index triangle's distance as the seed;
    // then candidate by candidate, a vectorisable bound pass over all
    // samples and an exact test where the bound does not reach the best.
    const PreparedTriangle& own = to_tris[t];
    su.clear();
    sv.clear();
    sx.clear();
    sy.clear();
    sz.clear();
    sbest.clear();
    const Eigen::Vector3d e1 = a[1] - a[0], e2 = a[2] - a[0];
    internal::ForEachTriangleSample(a[0], e1, e2, internal::TriangleSubdivision(e1, e2, step),
                                    [&](const Eigen::Vector3d& p, double u, double v) {
                                      su.push_back(u);
                                      sv.push_back(v);
                                      sx.push_back(p.x());
                                      sy.push_back(p.y());
                                      sz.push_back(p.z());
                                      sbest.push_back(own.DistanceSquared(p));
                                    });
    // Blocks of kBlock consecutive samples with their (u, v) box and largest
    // seed: a candidate whose bound over the box reaches that seed is skipped
    // for the whole block.
    constexpr int kBlock = 8;
    const int num_samples = static_cast<int>(su.size());
    const int num_blocks = (num_samples + kBlock - 1) / kBlock;
    blocks.resize(num_blocks);
    for (int b = 0; b < num_blocks; ++b) {
      Block& bl = blocks[b];
      bl.umin = bl.vmin = kInf;
      bl.umax = bl.vmax = bl.best = -kInf;
      for (int i = b * kBlock; i < std::min(num_samples, (b + 1) * kBlock); ++i) {
        bl.umin = std::min(bl.umin, su[i]);
        bl.umax = std::max(bl.umax, su[i]);
        bl.vmin = std::min(bl.vmin, sv[i]);
        bl.vmax = std::max(bl.vmax, sv[i]);
        bl.best = std::max(bl.best, sbest[i]);
      }
    }
    for (size_t c = 0; c < cand_tri.size(); ++c) {
      const double f0 = cand_f0[c], fu = cand_fu[c], fv = cand_fv[c];
      const PreparedTriangle& tc = *cand_tri[c];
      for (int b = 0; b < num_blocks; ++b) {
        const Block& bl = blocks[b];
        const double fmin = f0 + std::min(fu * bl.umin, fu * bl.umax) +
                            std::min(fv * bl.vmin, fv * bl.vmax);
        if (fmin > 0 && fmin * fmin >= bl.best) continue;
        for (int i = b * kBlock; i < std::min(num_samples, (b + 1) * kBlock); ++i) {
          const double f = f0 + su[i] * fu + sv[i] * fv;
          if (f > 0 && f * f >= sbest[i]) continue;
          const Eigen::Vector3d p(sx[i], sy[i], sz[i]);
          sbest[i] = std::min(sbest[i], tc.DistanceSquaredIfBelow(p, sbest[i]));
        }
      }
    }
    for (int i = 0; i < num_samples; ++i) record(sbest[i]);
  }
  out.max = std::sqrt(max2);
  return out;
}

}  // namespace

OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology) {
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

  // Shared topology.
  std::vector<PreparedTriangle> to_tris(from_triangles.rows());
  for (int t = 0; t < static_cast<int>(to_tris.size()); ++t) to_tris[t] = to.triangle(t);
  return SameTopologyDistance(from_vertices, from_triangles, to_vertices, to_tris,
                              TriangleGrid(to_vertices, from_triangles), step);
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
  if (same_topology) {
    // No BVH needed: prepared triangles and a grid per mesh.
    const std::vector<PreparedTriangle> tris_a = PrepareTriangles(a_vertices, a_triangles);
    const std::vector<PreparedTriangle> tris_b = PrepareTriangles(b_vertices, b_triangles);
    out.a_to_b = SameTopologyDistance(a_vertices, a_triangles, b_vertices, tris_b,
                                      TriangleGrid(b_vertices, b_triangles), step);
    out.b_to_a = SameTopologyDistance(b_vertices, b_triangles, a_vertices, tris_a,
                                      TriangleGrid(a_vertices, a_triangles), step);
  } else {
    const TriangleBvh bvh_a(a_vertices, a_triangles);
    const TriangleBvh bvh_b(b_vertices, b_triangles);
    out.a_to_b = SampledDistanceToSurface(a_vertices, a_triangles, b_vertices, bvh_b, step, false);
    out.b_to_a = SampledDistanceToSurface(b_vertices, b_triangles, a_vertices, bvh_a, step, false);
  }
  out.rms = std::sqrt((out.a_to_b.sum_squared + out.b_to_a.sum_squared) /
                      static_cast<double>(out.a_to_b.num_samples + out.b_to_a.num_samples));
  return out;
}

}  // namespace famc
