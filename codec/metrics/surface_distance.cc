#include "codec/metrics/surface_distance.h"

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// The AVX2 build of the shared-topology kernels needs GCC's target pragma
// (x86-64 only); elsewhere only the baseline kernels exist.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FAMC_SURFACE_HAS_AVX2 1
#else
#define FAMC_SURFACE_HAS_AVX2 0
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

// A non-degenerate triangle c seen from the samples of another triangle, in
// c's orthonormal edge frames: h = signed distance to c's plane, s_k = signed
// in-plane distance to edge line k (inward > 0), t_k = position along edge k
// from corner k, all affine in (u, v). The exact squared distance is
//   h² + (min_k s_k >= 0 ? 0 : min_k (s_k² + e_k²)),  e_k = max(0, −t_k, t_k − len_k):
// the projection when it is inside, else the nearest of the three segments
// (offset s_k across the line, overshoot e_k past its ends).
// Stored flat, kNumCoefficients doubles: c0, cu, cv of h (0-2), of s_0..2
// (3-11) and of t_0..2 (12-20), then len_0..2 (21-23).
constexpr int kNumCoefficients = 24;

// What the shared-topology search needs of one triangle of one frame.
struct FrameTriangle {
  PreparedTriangle tri;
  double len[3] = {0, 0, 0};  // length of edge k, input units
  double lo[3], hi[3];        // bounding box
  // The functions g_j(x) = w_j·x − offset_j behind h, s_k, t_k (zero for a
  // degenerate triangle): j = 0 the normal (offset at corner 0), 1-3 the
  // inward edge normals, 4-6 the unit edge directions (offsets at corner k).
  // Stored component-major (w[a][j] = component a of w_j), padded to 8 with
  // a zero function, so runs of 2 or 4 functions load as packs.
  double w[3][8];
  double offset[8];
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

}  // namespace

// The kernels, once per instruction set (see shared_topology_search.inc).
namespace {
namespace baseline {
#include "codec/metrics/shared_topology_search.inc"
}  // namespace baseline
}  // namespace

#if FAMC_SURFACE_HAS_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
#define FAMC_SURFACE_AVX2
namespace {
namespace avx2 {
#include "codec/metrics/shared_topology_search.inc"
}  // namespace avx2
}  // namespace
#undef FAMC_SURFACE_AVX2
#pragma GCC pop_options
#endif

namespace {

bool CpuHasAvx2() {
#if FAMC_SURFACE_HAS_AVX2
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

// The shared-topology search of both frames with `kernel` (available;
// kAuto is resolved here).
void RunSharedTopology(internal::SurfaceKernel kernel, const ConstVertexMap& a, const ConstVertexMap& b,
                       const TriangleMatrix& triangles, double step, OneSidedSurfaceDistance* ab,
                       OneSidedSurfaceDistance* ba) {
  if (kernel == internal::SurfaceKernel::kAuto) {
    kernel = CpuHasAvx2() ? internal::SurfaceKernel::kAvx2 : internal::SurfaceKernel::kBaseline;
  }
#if FAMC_SURFACE_HAS_AVX2
  if (kernel == internal::SurfaceKernel::kAvx2) {
    avx2::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
    return;
  }
#endif
  baseline::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
}

}  // namespace

bool internal::SurfaceKernelAvailable(SurfaceKernel kernel) {
  return kernel != SurfaceKernel::kAvx2 || CpuHasAvx2();
}



OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology) {
  OneSidedSurfaceDistance out;
  if (same_topology) {
    RunSharedTopology(internal::SurfaceKernel::kAuto, from_vertices, to_vertices, from_triangles, step, &out,
                      nullptr);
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
  return internal::ComputeSurfaceDistanceWith(internal::SurfaceKernel::kAuto, a_vertices, a_triangles,
                                              b_vertices, b_triangles, step);
}

StatusOr<SurfaceDistance> internal::ComputeSurfaceDistanceWith(SurfaceKernel kernel,
                                                               const ConstVertexMap& a_vertices,
                                                               const TriangleMatrix& a_triangles,
                                                               const ConstVertexMap& b_vertices,
                                                               const TriangleMatrix& b_triangles,
                                                               double step) {
  if (!SurfaceKernelAvailable(kernel)) {
    return UnimplementedError("surface distance: the AVX2 kernels are not built for, or not run by, this CPU");
  }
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
    RunSharedTopology(kernel, a_vertices, b_vertices, a_triangles, step, &out.a_to_b, &out.b_to_a);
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
