#include "codec/metrics/triangle_index.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace famc {

namespace {

constexpr int kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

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

// Squared distance between the boxes [blo, bhi] and [lo, hi].
double BoxBoxDistanceSquared(const double* blo, const double* bhi, const Eigen::Vector3d& lo,
                             const Eigen::Vector3d& hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({blo[k] - hi[k], lo[k] - bhi[k], 0.0});
    d2 += gap * gap;
  }
  return d2;
}

}  // namespace

TriangleBvh::TriangleBvh(const ConstVertexMap& vertices, const TriangleMatrix& triangles) {
  const int num_tris = static_cast<int>(triangles.rows());
  position_of_.assign(num_tris, -1);
  if (num_tris == 0) return;

  std::vector<Eigen::Vector3d> centroid(num_tris);
  for (int t = 0; t < num_tris; ++t) {
    centroid[t] =
        (vertices.row(triangles(t, 0)) + vertices.row(triangles(t, 1)) + vertices.row(triangles(t, 2))).transpose() /
        3.0;
  }
  std::vector<int32_t> order(num_tris);
  std::iota(order.begin(), order.end(), 0);
  nodes_.reserve(2 * (num_tris / kLeafSize + 1));

  // Median splits keep the depth at ~log2(T / kLeafSize), so recursion is safe.
  auto build = [&](auto&& self, int begin, int end) -> int {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{});
    Node node{};
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = kInf;
      node.hi[k] = -kInf;
    }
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
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int32_t x, int32_t y) {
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
    tri_[s] = PreparedTriangle(vertices.row(triangles(t, 0)).transpose(), vertices.row(triangles(t, 1)).transpose(),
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
  struct Entry {
    int node;
    double bound;
  };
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

double TriangleBvh::BoxDistanceSquaredToTriangleBox(int t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  const Box& b = box_[position_of_[t]];
  return BoxBoxDistanceSquared(b.lo, b.hi, lo, hi);
}

void TriangleBvh::CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius,
                                 std::vector<int32_t>* out) const {
  if (nodes_.empty()) return;
  const double r2 = radius * radius;
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxBoxDistanceSquared(node.lo, node.hi, lo, hi) > r2) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      continue;
    }
    for (int s = node.first; s < node.first + node.count; ++s) {
      if (BoxBoxDistanceSquared(box_[s].lo, box_[s].hi, lo, hi) <= r2) out->push_back(triangle_of_[s]);
    }
  }
}

TriangleGrid::TriangleGrid(const ConstVertexMap& vertices, const TriangleMatrix& triangles)
    : TriangleGrid(vertices, vertices, triangles) {}

TriangleGrid::TriangleGrid(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b,
                           const TriangleMatrix& triangles) {
  Rebuild(frame_a, frame_b, triangles);
}

void TriangleGrid::Rebuild(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b,
                           const TriangleMatrix& triangles) {
  const int num_tris = static_cast<int>(triangles.rows());
  magnitude_ = 0;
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
      b.lo[k] = kInf;
      b.hi[k] = -kInf;
      for (const ConstVertexMap* frame : {&frame_a, &frame_b}) {
        for (int c = 0; c < 3; ++c) {
          b.lo[k] = std::min(b.lo[k], (*frame)(triangles(t, c), k));
          b.hi[k] = std::max(b.hi[k], (*frame)(triangles(t, c), k));
        }
      }
      lo[k] = std::min(lo[k], b.lo[k]);
      hi[k] = std::max(hi[k], b.hi[k]);
      extent = std::max(extent, b.hi[k] - b.lo[k]);
    }
    mean_extent += extent / num_tris;
  }
  double cell = mean_extent;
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
  std::vector<int32_t>& last_cell = last_cell_;
  last_cell.resize(3 * static_cast<size_t>(num_tris));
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
        for (int x = f[0]; x <= l[0]; ++x) ++cell_start_[(static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x + 1];
  }
  for (size_t c = 0; c < num_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  entries_.resize(cell_start_[num_cells]);
  std::vector<int32_t>& fill = fill_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < num_tris; ++t) {
    const int32_t* f = &first_cell_[3 * t];
    const int32_t* l = &last_cell[3 * t];
    for (int z = f[2]; z <= l[2]; ++z)
      for (int y = f[1]; y <= l[1]; ++y)
        for (int x = f[0]; x <= l[0]; ++x) entries_[fill[(static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x]++] = t;
  }
}

int TriangleGrid::CellOf(int k, double x) const {
  // floor((x − origin) / cell) is monotone in x, so overlapping intervals map
  // to overlapping cell ranges.
  const double c = std::floor((x - origin_[k]) * inv_cell_);
  if (!(c > 0)) return 0;
  return c >= dims_[k] - 1 ? dims_[k] - 1 : static_cast<int>(c);
}

void TriangleGrid::CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius,
                                  std::vector<int32_t>* out) const {
  if (box_.empty()) return;
  const double r2 = radius * radius;
  // The cell range is widened (relative 1e-9, and 1e-12 x the coordinates'
  // magnitude) so that rounding in the box-distance test below cannot admit
  // a box outside it.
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
          if (std::max(f[0], q0[0]) != x || std::max(f[1], q0[1]) != y || std::max(f[2], q0[2]) != z) {
            continue;
          }
          if (BoxBoxDistanceSquared(box_[t].lo, box_[t].hi, lo, hi) <= r2) out->push_back(t);
        }
      }
    }
  }
}

}  // namespace famc
