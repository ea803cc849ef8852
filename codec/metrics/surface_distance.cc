#include "codec/metrics/surface_distance.h"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
        for (int x = f[0]; x <= l[0]; ++x)
          ++cell_start_[(static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x + 1];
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

// An affine function f(u, v) = c0 + u·cu + v·cv of the barycentric
// coordinates of a triangle's samples (sample = p0 + u·e1 + v·e2).
// Samples are processed in runs of kBlock consecutive ones (generation order).
constexpr int kBlock = 8;

// Two doubles processed together: SSE2 where the target has it (every
// x86-64), else plain scalars with the same operations in the same order, so
// the results are the same bits either way. (Written out because GCC does
// not if-convert these min/max chains under its default -ftrapping-math.)
constexpr int kLanes = 2;
#if defined(__SSE2__)
struct Pack {
  __m128d x;
};
inline Pack Load(const double* p) { return {_mm_loadu_pd(p)}; }
inline void Store(double* p, Pack a) { _mm_storeu_pd(p, a.x); }
inline Pack Splat(double a) { return {_mm_set1_pd(a)}; }
inline Pack operator+(Pack a, Pack b) { return {_mm_add_pd(a.x, b.x)}; }
inline Pack operator-(Pack a, Pack b) { return {_mm_sub_pd(a.x, b.x)}; }
inline Pack operator*(Pack a, Pack b) { return {_mm_mul_pd(a.x, b.x)}; }
inline Pack Min(Pack a, Pack b) { return {_mm_min_pd(a.x, b.x)}; }  // a < b ? a : b
inline Pack Max(Pack a, Pack b) { return {_mm_max_pd(a.x, b.x)}; }  // a > b ? a : b
inline Pack Abs(Pack a) { return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.x)}; }
// 0 in the lanes where m >= 0, else q.
inline Pack ZeroWhereNonNegative(Pack m, Pack q) {
  return {_mm_andnot_pd(_mm_cmpge_pd(m.x, _mm_setzero_pd()), q.x)};
}
// a < b in some lane.
inline bool AnyLess(Pack a, Pack b) { return _mm_movemask_pd(_mm_cmplt_pd(a.x, b.x)) != 0; }
inline double Low(Pack a) { return _mm_cvtsd_f64(a.x); }
inline double High(Pack a) { return _mm_cvtsd_f64(_mm_unpackhi_pd(a.x, a.x)); }
#else
struct Pack {
  double x[kLanes];
};
template <typename Op>
inline Pack Lanewise(Pack a, Pack b, Op op) {
  return {{op(a.x[0], b.x[0]), op(a.x[1], b.x[1])}};
}
inline Pack Load(const double* p) { return {{p[0], p[1]}}; }
inline void Store(double* p, Pack a) { p[0] = a.x[0], p[1] = a.x[1]; }
inline Pack Splat(double a) { return {{a, a}}; }
inline Pack operator+(Pack a, Pack b) { return Lanewise(a, b, [](double x, double y) { return x + y; }); }
inline Pack operator-(Pack a, Pack b) { return Lanewise(a, b, [](double x, double y) { return x - y; }); }
inline Pack operator*(Pack a, Pack b) { return Lanewise(a, b, [](double x, double y) { return x * y; }); }
inline Pack Min(Pack a, Pack b) { return Lanewise(a, b, [](double x, double y) { return x < y ? x : y; }); }
inline Pack Max(Pack a, Pack b) { return Lanewise(a, b, [](double x, double y) { return x > y ? x : y; }); }
inline Pack Abs(Pack a) { return {{std::abs(a.x[0]), std::abs(a.x[1])}}; }
inline Pack ZeroWhereNonNegative(Pack m, Pack q) {
  return Lanewise(m, q, [](double x, double y) { return x >= 0 ? 0.0 : y; });
}
inline bool AnyLess(Pack a, Pack b) { return a.x[0] < b.x[0] || a.x[1] < b.x[1]; }
inline double Low(Pack a) { return a.x[0]; }
inline double High(Pack a) { return a.x[1]; }
#endif

struct Affine {
  double c0 = 0, cu = 0, cv = 0;
};

// A non-degenerate triangle c seen from the samples of another triangle, in
// c's orthonormal edge frames: h = signed distance to c's plane, s_k = signed
// in-plane distance to edge line k (inward > 0), t_k = position along edge k
// from corner k, all affine in (u, v). The exact squared distance is
//   h² + (min_k s_k >= 0 ? 0 : min_k (s_k² + e_k²)),  e_k = max(0, −t_k, t_k − len_k):
// the projection when it is inside, else the nearest of the three segments
// (offset s_k across the line, overshoot e_k past its ends).
struct TriangleFunctions {
  Affine h, s[3], t[3];
  double len[3] = {0, 0, 0};
};

// What the shared-topology search needs of one triangle of one frame.
struct FrameTriangle {
  PreparedTriangle tri;
  double len[3] = {0, 0, 0};  // length of edge k, input units
  double lo[3], hi[3];        // bounding box
  // The functions g_j(x) = w_j·x − offset_j of TriangleFunctions (zero for a
  // degenerate triangle): j = 0 the normal (offset at corner 0), 1-3 the
  // inward edge normals, 4-6 the unit edge directions (offsets at corner k).
  // Stored component-major (w[a][j] = component a of w_j), padded to 8 with
  // a zero function, so pairs of functions load as packs.
  double w[3][8];
  double offset[8];
  double Along(int j, const Eigen::Vector3d& x) const { return w[0][j] * x[0] + w[1][j] * x[1] + w[2][j] * x[2]; }
  // False only if no point of the triangle (a, b, c) is within `radius` of
  // this one: PreparedTriangle::MayComeWithin with the offsets precomputed
  // (their rounding, ~1e-16 of the coordinates, is far inside the search's
  // slack).
  bool MayComeWithin(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     double radius) const {
    if (tri.degenerate()) return true;
    const double h0 = Along(0, a) - offset[0], h1 = Along(0, b) - offset[0], h2 = Along(0, c) - offset[0];
    if (std::min({h0, h1, h2}) > radius || std::max({h0, h1, h2}) < -radius) return false;
    for (int j = 1; j <= 3; ++j) {
      if (Along(j, a) - offset[j] < -radius && Along(j, b) - offset[j] < -radius &&
          Along(j, c) - offset[j] < -radius) {
        return false;
      }
    }
    return true;
  }
};

// Fills *out_frame (its storage is reused).
void PrepareFrame(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                  std::vector<FrameTriangle>* out_frame) {
  std::vector<FrameTriangle>& out = *out_frame;
  out.resize(triangles.rows());
  for (int t = 0; t < static_cast<int>(out.size()); ++t) {
    FrameTriangle& f = out[t];
    f.tri = PreparedTriangle(vertices.row(triangles(t, 0)).transpose(),
                             vertices.row(triangles(t, 1)).transpose(),
                             vertices.row(triangles(t, 2)).transpose());
    const bool flat = f.tri.degenerate();
    auto set = [&f](int j, const Eigen::Vector3d& w, const Eigen::Vector3d& origin) {
      for (int a = 0; a < 3; ++a) f.w[a][j] = w[a];
      f.offset[j] = w.dot(origin);
    };
    set(7, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    set(0, flat ? Eigen::Vector3d::Zero() : f.tri.normal(), f.tri.corner(0));
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d edge = f.tri.corner((k + 1) % 3) - f.tri.corner(k);
      f.len[k] = edge.norm();
      set(1 + k, flat ? Eigen::Vector3d::Zero() : f.tri.edge_normal(k), f.tri.corner(k));
      set(4 + k, f.len[k] > 0 ? Eigen::Vector3d(edge / f.len[k]) : Eigen::Vector3d::Zero(), f.tri.corner(k));
      f.lo[k] = std::min({f.tri.corner(0)[k], f.tri.corner(1)[k], f.tri.corner(2)[k]});
      f.hi[k] = std::max({f.tri.corner(0)[k], f.tri.corner(1)[k], f.tri.corner(2)[k]});
    }
  }
}

// p0, e1 and e2 of the samples of one triangle, each coordinate in every lane.
struct SampleFrame {
  Pack p0[3], e1[3], e2[3];
  SampleFrame(const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) {
      p0[a] = Splat(p[a]);
      e1[a] = Splat(u[a]);
      e2[a] = Splat(v[a]);
    }
  }
};

// g_j and g_{j+1} of c as affine functions of the (u, v) of the samples
// p0 + u·e1 + v·e2: (w·p0 − offset, w·e1, w·e2), two functions per pack.
inline void AffinePair(const FrameTriangle& c, const SampleFrame& x, int j, Affine* first, Affine* second) {
  const Pack w0 = Load(&c.w[0][j]), w1 = Load(&c.w[1][j]), w2 = Load(&c.w[2][j]);
  const Pack c0 = (w0 * x.p0[0] + w1 * x.p0[1] + w2 * x.p0[2]) - Load(&c.offset[j]);
  const Pack cu = w0 * x.e1[0] + w1 * x.e1[1] + w2 * x.e1[2];
  const Pack cv = w0 * x.e2[0] + w1 * x.e2[1] + w2 * x.e2[2];
  *first = {Low(c0), Low(cu), Low(cv)};
  *second = {High(c0), High(cu), High(cv)};
}

// The plane and edge-line functions h, s_0..2 of c (what the bounds need).
inline void PlaneFunctionsOf(const FrameTriangle& c, const SampleFrame& x, TriangleFunctions* f) {
  AffinePair(c, x, 0, &f->h, &f->s[0]);
  AffinePair(c, x, 2, &f->s[1], &f->s[2]);
}

// The rest: t_0..2 and the edge lengths.
inline void EdgeFunctionsOf(const FrameTriangle& c, const SampleFrame& x, TriangleFunctions* f) {
  Affine unused;
  AffinePair(c, x, 4, &f->t[0], &f->t[1]);
  AffinePair(c, x, 6, &f->t[2], &unused);
  for (int k = 0; k < 3; ++k) f->len[k] = c.len[k];
}

TriangleFunctions FunctionsOf(const FrameTriangle& c, const Eigen::Vector3d& p0,
                              const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const SampleFrame x(p0, e1, e2);
  TriangleFunctions f;
  PlaneFunctionsOf(c, x, &f);
  EdgeFunctionsOf(c, x, &f);
  return f;
}


// The coefficients of a TriangleFunctions as one flat array: c0, cu, cv of
// h, s_0..2 and t_0..2, then len_0..2.
constexpr int kNumCoefficients = 24;
void Flatten(const TriangleFunctions& f, double* c) {
  const Affine* g[7] = {&f.h, &f.s[0], &f.s[1], &f.s[2], &f.t[0], &f.t[1], &f.t[2]};
  for (int j = 0; j < 7; ++j) {
    c[3 * j] = g[j]->c0;
    c[3 * j + 1] = g[j]->cu;
    c[3 * j + 2] = g[j]->cv;
  }
  for (int k = 0; k < 3; ++k) c[21 + k] = f.len[k];
}

// The same, each in every lane.
struct SplatFunctions {
  Pack c[kNumCoefficients];
  SplatFunctions() = default;
  explicit SplatFunctions(const double* flat) {
    for (int i = 0; i < kNumCoefficients; ++i) c[i] = Splat(flat[i]);
  }
};

// False when no sample (u[i], v[i]) can come nearer to c than best[i]:
// per sample, h² + max(0, −s_edge)² (the bound of CandidateSet::LowerBounds
// at a point) already reaches best[i]. Lowered by `slack` for rounding.
// `flat`: Flatten's coefficients.
inline bool MayImprove(const double* flat, int edge, const double* u, const double* v,
                       const double* best, Pack slack) {
  const Pack zero = Splat(0.0);
  const int j = 3 + 3 * edge;
  const Pack h0 = Splat(flat[0]), hu = Splat(flat[1]), hv = Splat(flat[2]);
  const Pack s0 = Splat(flat[j]), su = Splat(flat[j + 1]), sv = Splat(flat[j + 2]);
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack pu = Load(u + i), pv = Load(v + i);
    const Pack h = Max(Abs(h0 + pu * hu + pv * hv) - slack, zero);
    const Pack o = Max(zero - (s0 + pu * su + pv * sv) - slack, zero);
    if (AnyLess(h * h + o * o, Load(best + i))) return true;
  }
  return false;
}

// best[i] = h(sample i)², the squared distance to c's plane: d² when the
// sample projects inside c.
inline void PlaneDistances(const SplatFunctions& f, const double* u, const double* v, double* best) {
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack h = f.c[0] + Load(u + i) * f.c[1] + Load(v + i) * f.c[2];
    Store(best + i, h * h);
  }
}

// best[i] = d²(sample i, c) when kSeed, else min(d², best[i]), for the kBlock
// samples (u[i], v[i]): the formula of TriangleFunctions, branch-free.
template <bool kSeed>
void ExactDistances(const SplatFunctions& f, const double* u, const double* v, double* best) {
  const Pack zero = Splat(0.0);
  for (int i = 0; i < kBlock; i += kLanes) {
    const Pack pu = Load(u + i), pv = Load(v + i);
    auto at = [&](int j) { return f.c[3 * j] + pu * f.c[3 * j + 1] + pv * f.c[3 * j + 2]; };
    const Pack h = at(0);
    Pack q = zero, m = zero;
    for (int k = 0; k < 3; ++k) {
      const Pack sk = at(1 + k), tk = at(4 + k);
      // max(0, −t_k, t_k − len_k) as a sum: len_k > 0, so at most one term
      // is positive and the sum is exact.
      const Pack xk = Max(zero - tk, zero) + Max(tk - f.c[21 + k], zero);
      const Pack qk = sk * sk + xk * xk;
      q = k == 0 ? qk : Min(q, qk);
      m = k == 0 ? sk : Min(m, sk);
    }
    const Pack d2 = h * h + ZeroWhereNonNegative(m, q);
    Store(best + i, kSeed ? d2 : Min(d2, Load(best + i)));
  }
}

// Candidates of one triangle: their coefficients (flat, for MayImprove and
// ExactDistances) and, as columns for a vectorised lower-bound pass over all
// candidates of a block, the coefficients of h and of the edge function s_k
// that is most negative at the triangle's centroid (the edge line c lies
// across). Storage is kept between triangles (Clear keeps the capacity).
class CandidateSet {
 public:
  void Clear() { size_ = 0; }
  void Add(const TriangleFunctions& f) {
    if (size_ == capacity_) Grow();
    // Compared at 3x the centroid value (no division; the same order).
    auto at_centroid3 = [](const Affine& g) { return 3.0 * g.c0 + (g.cu + g.cv); };
    int k = 0;
    for (int j = 1; j < 3; ++j) {
      if (at_centroid3(f.s[j]) < at_centroid3(f.s[k])) k = j;
    }
    Flatten(f, flat_.data() + static_cast<size_t>(size_) * kNumCoefficients);
    edge_[size_] = k;
    const Affine* a[2] = {&f.h, &f.s[k]};
    for (int j = 0; j < 2; ++j) {
      column(5 * j)[size_] = a[j]->c0;
      column(5 * j + 1)[size_] = a[j]->cu;
      column(5 * j + 2)[size_] = a[j]->cv;
      column(5 * j + 3)[size_] = std::abs(a[j]->cu);
      column(5 * j + 4)[size_] = std::abs(a[j]->cv);
    }
    ++size_;
  }
  int size() const { return size_; }
  const double* flat(int k) const { return flat_.data() + static_cast<size_t>(k) * kNumCoefficients; }
  int edge(int k) const { return edge_[k]; }

  // lb[k] = a lower bound of d²(sample, candidate k) over the (u, v) box
  // [uc ± wu] x [vc ± wv] (lb has room for size() rounded up to whole
  // packs). Over the box an affine g spans g(centre) ± (|g_u|·wu + |g_v|·wv);
  // h² is at least the smallest |h|², and a point outside edge line k by o
  // is at least o from c in its plane, so
  //   lb = max(0, min |h|)² + max(0, −max s_k)²,
  // each term lowered by `slack` for rounding.
  void LowerBounds(double uc, double vc, double wu, double wv, double slack, double* lb) const {
    // The columns hold capacity_ (even) entries, so the last pack is whole;
    // its lanes past size_ hold stale or zero values and are never read back.
    const double* c[10];
    for (int i = 0; i < 10; ++i) c[i] = column(i);
    const Pack zero = Splat(0.0), pslack = Splat(slack);
    const Pack puc = Splat(uc), pvc = Splat(vc), pwu = Splat(wu), pwv = Splat(wv);
    for (int k = 0; k < size_; k += kLanes) {
      const Pack hc = Load(c[0] + k) + puc * Load(c[1] + k) + pvc * Load(c[2] + k);
      const Pack hlow =
          Max(Abs(hc) - (Load(c[3] + k) * pwu + Load(c[4] + k) * pwv) - pslack, zero);
      const Pack smax = Load(c[5] + k) + puc * Load(c[6] + k) + pvc * Load(c[7] + k) +
                        (Load(c[8] + k) * pwu + Load(c[9] + k) * pwv);
      const Pack o = Max(zero - smax - pslack, zero);
      Store(lb + k, hlow * hlow + o * o);
    }
  }

 private:
  double* column(int i) { return columns_.data() + static_cast<size_t>(i) * capacity_; }
  const double* column(int i) const { return columns_.data() + static_cast<size_t>(i) * capacity_; }
  void Grow() {
    const int capacity = std::max(32, 2 * capacity_);  // even
    std::vector<double> columns(10 * static_cast<size_t>(capacity), 0.0);
    for (int i = 0; i < 10; ++i) std::copy_n(column(i), size_, &columns[static_cast<size_t>(i) * capacity]);
    columns_.swap(columns);
    capacity_ = capacity;
    flat_.resize(static_cast<size_t>(capacity) * kNumCoefficients);
    edge_.resize(capacity);
  }

  int size_ = 0, capacity_ = 0;
  std::vector<double> flat_;  // kNumCoefficients per candidate
  std::vector<int> edge_;     // the s_k of the quick bound (MayImprove)
  // c0, cu, cv, |cu|, |cv| of h, then of the chosen s_k: 10 columns of capacity_.
  std::vector<double> columns_;
};

// The boxes of a list of triangles of one frame, as columns.
class BoxColumns {
 public:
  void Gather(const std::vector<FrameTriangle>& frame, const std::vector<int32_t>& ids) {
    // Padded to whole packs with empty boxes far away (never listed).
    for (auto& c : col_) c.assign((ids.size() + kLanes - 1) / kLanes * kLanes, 0.0);
    for (size_t i = 0; i < ids.size(); ++i) {
      const FrameTriangle& f = frame[ids[i]];
      for (int k = 0; k < 3; ++k) {
        col_[k][i] = f.lo[k];
        col_[3 + k][i] = f.hi[k];
      }
    }
  }
  // *out = the ids[i] != self whose box is within `radius` of t's box
  // (box-to-box distance), in list order; *d2 is scratch.
  void Near(const FrameTriangle& t, double radius, const std::vector<int32_t>& ids, int self,
            std::vector<double>* d2, std::vector<int32_t>* out) const {
    const int num = static_cast<int>(ids.size());
    d2->resize(col_[0].size());
    double* dist = d2->data();
    const Pack zero = Splat(0.0);
    for (int i = 0; i < num; i += kLanes) {
      Pack sum = zero;
      for (int k = 0; k < 3; ++k) {
        const Pack gap = Max(Max(Load(col_[k].data() + i) - Splat(t.hi[k]),
                                 Splat(t.lo[k]) - Load(col_[3 + k].data() + i)),
                             zero);
        sum = sum + gap * gap;
      }
      Store(dist + i, sum);
    }
    const double r2 = radius * radius;
    out->clear();
    for (int i = 0; i < num; ++i) {
      if (dist[i] <= r2 && ids[i] != self) out->push_back(ids[i]);
    }
  }

 private:
  std::array<std::vector<double>, 6> col_;  // lo x, y, z, hi x, y, z
};

// Bits of x (< 1024) spread to every third bit.
uint32_t SpreadBits(uint32_t x) {
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

// Triangle indices sorted by the Morton code of their centroids (10 bits
// per axis over the centroids' box), ties by index.
// *order_out gets them; *centroid_scratch and *keyed_scratch are scratch
// (their storage is reused).
void SpatialOrder(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                  std::vector<Eigen::Vector3d>* centroid_scratch,
                  std::vector<std::pair<uint32_t, int32_t>>* keyed_scratch, std::vector<int32_t>* order_out) {
  const int num_tris = static_cast<int>(triangles.rows());
  std::vector<Eigen::Vector3d>& centroid = *centroid_scratch;
  centroid.resize(num_tris);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (int t = 0; t < num_tris; ++t) {
    centroid[t] = (vertices.row(triangles(t, 0)) + vertices.row(triangles(t, 1)) +
                   vertices.row(triangles(t, 2))).transpose() / 3.0;
    lo = lo.cwiseMin(centroid[t]);
    hi = hi.cwiseMax(centroid[t]);
  }
  const double size = (hi - lo).maxCoeff();
  const double scale = size > 0 ? 1023.0 / size : 0.0;
  std::vector<std::pair<uint32_t, int32_t>>& keyed = *keyed_scratch;
  keyed.resize(num_tris);
  for (int t = 0; t < num_tris; ++t) {
    uint32_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const double q = std::clamp((centroid[t][k] - lo[k]) * scale, 0.0, 1023.0);
      key |= SpreadBits(static_cast<uint32_t>(q)) << k;
    }
    keyed[t] = {key, t};
  }
  std::sort(keyed.begin(), keyed.end());
  order_out->resize(num_tris);
  for (int t = 0; t < num_tris; ++t) (*order_out)[t] = keyed[t].second;
}

// The samples of internal::ForEachTriangleUv (the same (u, v), bit for bit)
// in an order that keeps runs of kBlock consecutive samples compact, so the
// box bounds of a run prune more: row i holds the upward samples (i, j) and
// the downward ones (i, j) between them, interleaved by j, and rows run
// back and forth (serpentine), so a run that crosses into the next row
// continues at the same end.
template <typename Fn>
void ForEachTriangleUvCompact(int n, Fn&& fn) {
  const double inv_n = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    const double up_u = (i + 1.0 / 3.0) * inv_n, down_u = (i + 2.0 / 3.0) * inv_n;
    const int last = n - 1 - i;  // upward j in [0, last], downward j in [0, last - 1]
    auto emit = [&](int j) {
      fn(up_u, (j + 1.0 / 3.0) * inv_n);
      if (j < last) fn(down_u, (j + 2.0 / 3.0) * inv_n);
    };
    if (i % 2 == 0) {
      for (int j = 0; j <= last; ++j) emit(j);
    } else {
      for (int j = last; j >= 0; --j) emit(j);
    }
  }
}

// Running sums of one direction, in sample order.
struct Accumulator {
  double sum = 0, max2 = 0;
  int64_t count = 0;
  // The sum of `parts`, in their order.
  static Accumulator Total(const std::vector<Accumulator>& parts) {
    Accumulator total;
    for (const Accumulator& p : parts) {
      total.sum += p.sum;
      total.max2 = std::max(total.max2, p.max2);
      total.count += p.count;
    }
    return total;
  }
  OneSidedSurfaceDistance Result() const {
    OneSidedSurfaceDistance out;
    out.sum_squared = sum;
    out.num_samples = count;
    out.max = std::sqrt(max2);
    return out;
  }
};

// The shared-topology search of the header (SampledDistanceToSurface), for
// both directions of a frame pair at once: one grid over the union of each
// triangle's boxes in the two frames, one query per triangle whose list
// serves both directions.
//
// One instance per thread (ForThisThread) keeps its buffers from one call to
// the next: the per-frame arrays are megabytes on real meshes, and fresh
// ones cost a page fault per 4 KiB page on every frame.
class SharedTopologySearch {
 public:
  static SharedTopologySearch& ForThisThread() {
    static thread_local SharedTopologySearch search;
    return search;
  }

  // A to B in *ab, and B to A in *ba unless ba is null.
  void Run(const ConstVertexMap& a, const ConstVertexMap& b, const TriangleMatrix& triangles, double step,
           OneSidedSurfaceDistance* ab, OneSidedSurfaceDistance* ba) {
    step_ = step;
    const int num_tris = static_cast<int>(triangles.rows());
    // Work in a spatial order of the triangles (their neighbours are then
    // near in memory, and consecutive triangles share one grid query); the
    // sums are kept per input triangle and added in input order, so the
    // order changes only the speed.
    SpatialOrder(a, triangles, &centroid_, &keyed_, &order_);
    const std::vector<int32_t>& order = order_;
    TriangleMatrix& tris = tris_;
    tris.resize(num_tris, 3);
    for (int p = 0; p < num_tris; ++p) tris.row(p) = triangles.row(order[p]);
    PrepareFrame(a, tris, &frame_a_);
    PrepareFrame(b, tris, &frame_b_);
    const std::vector<FrameTriangle>& frame_a = frame_a_;
    const std::vector<FrameTriangle>& frame_b = frame_b_;
    grid_.Rebuild(a, b, tris);
    const TriangleGrid& grid = grid_;
    // Slack for rounding (of the samples' functions, of R_t and of the
    // bounds): it only lengthens the candidate lists.
    double extent = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      extent = std::max({extent, a.row(i).cwiseAbs().maxCoeff(), b.row(i).cwiseAbs().maxCoeff()});
    }
    slack_ = 1e-12 * extent;
    std::vector<Accumulator>& sums_ab = sums_ab_;
    std::vector<Accumulator>& sums_ba = sums_ba_;
    sums_ab.assign(num_tris, Accumulator{});
    sums_ba.assign(ba != nullptr ? num_tris : 0, Accumulator{});
    std::vector<int32_t>& near = near_;
    // Consecutive triangles (in the spatial order) per grid query.
    constexpr int kCluster = 4;
    Eigen::Vector3d ca[kCluster][3], cb[kCluster][3];
    double r_ab[kCluster], r_ba[kCluster];
    for (int first = 0; first < num_tris; first += kCluster) {
      const int size = std::min(kCluster, num_tris - first);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
      double reach = 0;
      for (int m = 0; m < size; ++m) {
        const int p = first + m;
        for (int c = 0; c < 3; ++c) {
          ca[m][c] = a.row(tris(p, c)).transpose();
          cb[m][c] = b.row(tris(p, c)).transpose();
          lo = lo.cwiseMin(ca[m][c]).cwiseMin(cb[m][c]);
          hi = hi.cwiseMax(ca[m][c]).cwiseMax(cb[m][c]);
        }
        // R_t of each direction: the distance from a sample to the
        // same-index triangle is convex in (u, v), so at most its largest
        // value at t's corners (at most the largest corner displacement).
        r_ab[m] = CornerRadius(ca[m], frame_b[p]);
        r_ba[m] = ba != nullptr ? CornerRadius(cb[m], frame_a[p]) : 0.0;
        reach = std::max({reach, r_ab[m], r_ba[m]});
      }
      near.clear();
      grid.CollectNearBox(lo, hi, reach, &near);
      boxes_a_.Gather(frame_a, near);
      boxes_b_.Gather(frame_b, near);
      for (int m = 0; m < size; ++m) {
        const int p = first + m;
        boxes_b_.Near(frame_a[p], r_ab[m], near, p, &d2_, &candidates_of_);
        Triangle(p, frame_a[p], ca[m], frame_b, candidates_of_, r_ab[m], &sums_ab[order[p]]);
        if (ba != nullptr) {
          boxes_a_.Near(frame_b[p], r_ba[m], near, p, &d2_, &candidates_of_);
          Triangle(p, frame_b[p], cb[m], frame_a, candidates_of_, r_ba[m], &sums_ba[order[p]]);
        }
      }
    }
    *ab = Accumulator::Total(sums_ab).Result();
    if (ba != nullptr) *ba = Accumulator::Total(sums_ba).Result();
  }

 private:
  // The samples of triangle t (corners `from`) against the triangles `to` of
  // the other frame: t's counterpart and the others listed in `near` (those
  // whose boxes come within `radius` of t's).
  void Triangle(int t, const FrameTriangle& self, const Eigen::Vector3d (&from)[3],
                const std::vector<FrameTriangle>& to,
                const std::vector<int32_t>& near, double radius, Accumulator* acc) {
    const Eigen::Vector3d p0 = from[0], e1 = from[1] - from[0], e2 = from[2] - from[0];
    const double r2 = radius * radius;
    candidates_.Clear();
    degenerate_.clear();
    const SampleFrame x(p0, e1, e2);
    TriangleFunctions f;  // each candidate's, filled before use
    for (int32_t c : near) {
      const FrameTriangle& fc = to[c];
      // t's own separating directions (its normal and edge normals).
      if (!self.MayComeWithin(fc.tri.corner(0), fc.tri.corner(1), fc.tri.corner(2), radius)) {
        continue;
      }
      if (fc.tri.degenerate()) {
        degenerate_.push_back(&fc.tri);
        continue;
      }
      PlaneFunctionsOf(fc, x, &f);
      // The bound of CandidateSet::LowerBounds over the whole triangle (an
      // affine function's extremes are at the corners (0,0), (1,0), (0,1)):
      // a candidate that stays R_t away cannot beat the same-index triangle.
      auto lowest = [](const Affine& g) { return std::min({g.c0, g.c0 + g.cu, g.c0 + g.cv}); };
      auto highest = [](const Affine& g) { return std::max({g.c0, g.c0 + g.cu, g.c0 + g.cv}); };
      const double hlow = std::max(std::max(lowest(f.h), -highest(f.h)) - slack_, 0.0);
      double o = 0;
      for (int k = 0; k < 3; ++k) o = std::max(o, -highest(f.s[k]) - slack_);
      if (hlow * hlow + o * o >= r2) continue;
      EdgeFunctionsOf(fc, x, &f);
      candidates_.Add(f);
    }
    const int num_candidates = candidates_.size();
    lb_.resize(num_candidates + kLanes);

    const FrameTriangle& own = to[t];
    const bool own_exact = !own.tri.degenerate();
    double own_flat[kNumCoefficients];
    Flatten(own_exact ? FunctionsOf(own, p0, e1, e2) : TriangleFunctions{}, own_flat);
    const SplatFunctions own_f(own_flat);
    double u[kBlock], v[kBlock], best[kBlock];
    int count = 0;
    const Pack slack = Splat(slack_);
    auto flush = [&] {
      // A short block is padded with copies of its last sample: they change
      // no box and no maximum, so every pass below runs on kBlock lanes.
      for (int i = count; i < kBlock; ++i) {
        u[i] = u[count - 1];
        v[i] = v[count - 1];
      }
      double umin = u[0], umax = u[0], vmin = v[0], vmax = v[0];
      for (int i = 1; i < kBlock; ++i) {
        umin = std::min(umin, u[i]);
        umax = std::max(umax, u[i]);
        vmin = std::min(vmin, v[i]);
        vmax = std::max(vmax, v[i]);
      }
      if (own_exact) {
        // Where every s_k of the own triangle is >= 0 over the block's box
        // (with the slack, so at every sample too), every sample projects
        // inside it and its distance is |h|: the exact formula's value, bit
        // for bit, without the edge terms. Most blocks are such.
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const double* g = own_flat + 3 * (1 + k);
          const double low = g[0] + std::min(g[1] * umin, g[1] * umax) + std::min(g[2] * vmin, g[2] * vmax);
          inside = low >= slack_;
        }
        if (inside) {
          PlaneDistances(own_f, u, v, best);
        } else {
          ExactDistances<true>(own_f, u, v, best);
        }
      } else {
        for (int i = 0; i < kBlock; ++i) best[i] = own.tri.DistanceSquared(p0 + u[i] * e1 + v[i] * e2);
      }
      for (const PreparedTriangle* d : degenerate_) {
        for (int i = 0; i < kBlock; ++i) {
          best[i] = std::min(best[i], d->DistanceSquaredIfBelow(p0 + u[i] * e1 + v[i] * e2, best[i]));
        }
      }
      if (num_candidates > 0) {
        double worst = *std::max_element(best, best + kBlock);
        candidates_.LowerBounds(0.5 * (umin + umax), 0.5 * (vmin + vmax), 0.5 * (umax - umin),
                                0.5 * (vmax - vmin), slack_, lb_.data());
        for (int k = 0; k < num_candidates; ++k) {
          // The block's worst distance only falls: a bound that reaches it
          // rules the candidate out for every sample of the block.
          if (lb_[k] >= worst) continue;
          if (!MayImprove(candidates_.flat(k), candidates_.edge(k), u, v, best, slack)) continue;
          ExactDistances<false>(SplatFunctions(candidates_.flat(k)), u, v, best);
          worst = *std::max_element(best, best + kBlock);
        }
      }
      for (int i = 0; i < count; ++i) {
        acc->sum += best[i];
        acc->max2 = std::max(acc->max2, best[i]);
      }
      acc->count += count;
      count = 0;
    };
    ForEachTriangleUvCompact(internal::TriangleSubdivision(e1, e2, step_), [&](double su, double sv) {
      u[count] = su;
      v[count] = sv;
      if (++count == kBlock) flush();
    });
    if (count > 0) flush();
  }

  // Largest distance from the corners `from` to the triangle `own`, padded.
  double CornerRadius(const Eigen::Vector3d (&from)[3], const FrameTriangle& own) const {
    double r2 = 0;
    for (int c = 0; c < 3; ++c) r2 = std::max(r2, own.tri.DistanceSquared(from[c]));
    return std::sqrt(r2) * (1 + 1e-9) + slack_;
  }

  SharedTopologySearch() = default;

  double step_ = 0;
  double slack_ = 0;
  // Buffers kept between calls.
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<std::pair<uint32_t, int32_t>> keyed_;
  std::vector<int32_t> order_, near_;
  TriangleMatrix tris_;
  std::vector<FrameTriangle> frame_a_, frame_b_;
  TriangleGrid grid_;
  std::vector<Accumulator> sums_ab_, sums_ba_;
  BoxColumns boxes_a_, boxes_b_;
  std::vector<double> d2_;
  std::vector<int32_t> candidates_of_;
  CandidateSet candidates_;
  std::vector<const PreparedTriangle*> degenerate_;
  std::vector<double> lb_;
};

}  // namespace

OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology) {
  OneSidedSurfaceDistance out;
  if (same_topology) {
    SharedTopologySearch::ForThisThread().Run(from_vertices, to_vertices, from_triangles, step, &out, nullptr);
    return out;
  }
  // Consecutive samples are close to each other, so the previous answer is
  // a tight seed for the next search.
  Accumulator acc;
  int last_nearest = -1;
  ForEachSurfaceSample(from_vertices, from_triangles, step, [&](const Eigen::Vector3d& s, int) {
    const TriangleBvh::Nearest nearest = to.Query(s, last_nearest);
    last_nearest = nearest.triangle;
    acc.sum += nearest.distance_squared;
    acc.max2 = std::max(acc.max2, nearest.distance_squared);
    ++acc.count;
  });
  return acc.Result();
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
    SharedTopologySearch::ForThisThread().Run(a_vertices, b_vertices, a_triangles, step, &out.a_to_b,
                                              &out.b_to_a);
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
