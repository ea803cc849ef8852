#include "codec/metrics/shared_topology_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// The AVX2 and AVX-512 builds of the kernels need GCC's target pragma
// (x86-64 only); elsewhere only the baseline kernels exist.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FAMC_SURFACE_HAS_AVX2 1
#else
#define FAMC_SURFACE_HAS_AVX2 0
#endif

namespace famc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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
// Stored flat, kNumCoefficients doubles, function j (0: h, 1-3: s_0..2,
// 4-6: t_0..2, 7: zero padding) as c0 at [j], cu at [8 + j], cv at [16 + j],
// then len_0..2 at [24..26]: whole packs of functions load and store as they
// are.
constexpr int kNumCoefficients = 28;
constexpr int kCu = 8, kCv = 16, kLen = 24;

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
    f.tri = PreparedTriangle(vertices.row(triangles(t, 0)).transpose(), vertices.row(triangles(t, 1)).transpose(),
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
    centroid[t] =
        (vertices.row(triangles(t, 0)) + vertices.row(triangles(t, 1)) + vertices.row(triangles(t, 2))).transpose() /
        3.0;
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
// continues at the same end. Produced a chunk at a time (a huge triangle's
// samples are never all in memory).
class CompactUvCursor {
 public:
  explicit CompactUvCursor(int n) : n_(n), inv_n_(1.0 / n) {}
  // Writes the next samples (at most `max`) to u and v; returns how many.
  int Next(int max, double* u, double* v) {
    int count = 0;
    for (; count < max && i_ < n_; ++count) {
      const int last = n_ - 1 - i_;  // upward j in [0, last], downward j in [0, last - 1]
      int j;
      bool up;
      if (i_ % 2 == 0) {  // up(0), down(0), up(1), ..., up(last)
        j = q_ / 2;
        up = q_ % 2 == 0;
      } else {  // up(last), up(last - 1), down(last - 1), ..., up(0)
        j = last - (q_ + 1) / 2;
        up = q_ % 2 == 1 || q_ == 0;
      }
      u[count] = (i_ + (up ? 1.0 / 3.0 : 2.0 / 3.0)) * inv_n_;
      v[count] = (j + (up ? 1.0 / 3.0 : 2.0 / 3.0)) * inv_n_;
      if (++q_ == 2 * last + 1) q_ = 0, ++i_;
    }
    return count;
  }

 private:
  int n_, i_ = 0, q_ = 0;  // row i_, position q_ in it
  double inv_n_;
};

// Up to kChunkBlocks runs of kBlock samples of one triangle, with the (u, v)
// box of each run. The triangle's last run is padded with copies of its
// last sample: they change no box and no maximum, so every pass runs on
// whole runs. Per-run columns are padded to a multiple of 8 entries.
constexpr int kChunkBlocks = 64;
struct SampleChunk {
  int num_samples = 0, num_blocks = 0;
  double u[kChunkBlocks * kBlock], v[kChunkBlocks * kBlock];
  double umin[kChunkBlocks], umax[kChunkBlocks], vmin[kChunkBlocks], vmax[kChunkBlocks];
  // Centre and half-width of each run's box, for the bounds.
  double uc[kChunkBlocks], vc[kChunkBlocks], wu[kChunkBlocks], wv[kChunkBlocks];

  // Fills the chunk with the cursor's next samples; false when none is left.
  bool Fill(CompactUvCursor* cursor) {
    num_samples = cursor->Next(kChunkBlocks * kBlock, u, v);
    num_blocks = (num_samples + kBlock - 1) / kBlock;
    for (int i = num_samples; i < num_blocks * kBlock; ++i) {
      u[i] = u[num_samples - 1];
      v[i] = v[num_samples - 1];
    }
    for (int b = 0; b < num_blocks; ++b) {
      const double* bu = u + b * kBlock;
      const double* bv = v + b * kBlock;
      umin[b] = umax[b] = bu[0];
      vmin[b] = vmax[b] = bv[0];
      for (int i = 1; i < kBlock; ++i) {
        umin[b] = std::min(umin[b], bu[i]);
        umax[b] = std::max(umax[b], bu[i]);
        vmin[b] = std::min(vmin[b], bv[i]);
        vmax[b] = std::max(vmax[b], bv[i]);
      }
      uc[b] = 0.5 * (umin[b] + umax[b]);
      vc[b] = 0.5 * (vmin[b] + vmax[b]);
      wu[b] = 0.5 * (umax[b] - umin[b]);
      wv[b] = 0.5 * (vmax[b] - vmin[b]);
    }
    for (int b = num_blocks; b < (num_blocks + 7) / 8 * 8 && b < kChunkBlocks; ++b) {
      uc[b] = vc[b] = wu[b] = wv[b] = 0;
    }
    return num_samples > 0;
  }
};
static_assert(kChunkBlocks % 8 == 0, "per-run columns are whole packs");

// Triangles with n <= kTabledSubdivision (at most one chunk of samples) take
// their chunk from a table filled once per thread.
constexpr int kTabledSubdivision = 22;
static_assert(kTabledSubdivision * kTabledSubdivision <= kChunkBlocks * kBlock, "a tabled triangle is one chunk");

// The candidate lists of every triangle of a frame pair, both directions:
// list_ab(t) = the triangles c != t whose box in frame B comes within
// r_ab[t] of t's box in frame A (box-to-box distance), list_ba(t) likewise
// with the frames swapped. Two triangles can only be in each other's lists
// when their boxes over both frames, each widened by the triangle's radius,
// overlap; such pairs are found by a self-traversal of a tree over those
// boxes: leaves of kLeaf consecutive triangles of the (spatial) input
// order, each inner node the union of two consecutive nodes of the level
// below. Each pair of leaves is met once, so the lists cost about as much as
// they hold.
class NearLists {
 public:
  // r_ba is null for one direction only. Storage is reused between calls.
  void Build(const std::vector<FrameTriangle>& a, const std::vector<FrameTriangle>& b, const std::vector<double>& r_ab,
             const std::vector<double>* r_ba) {
    const int num_tris = static_cast<int>(a.size());
    box_.resize(num_tris);
    for (int t = 0; t < num_tris; ++t) {
      // The widening covers the radius with room for rounding (relative 1e-9;
      // the radii already include the search's absolute slack).
      const double r = std::max(r_ab[t], r_ba != nullptr ? (*r_ba)[t] : 0.0) * (1 + 1e-9);
      for (int k = 0; k < 3; ++k) {
        box_[t].lo[k] = std::min(a[t].lo[k], b[t].lo[k]) - r;
        box_[t].hi[k] = std::max(a[t].hi[k], b[t].hi[k]) + r;
      }
    }
    // levels_[0]: the leaves; levels_[l + 1][i] = levels_[l][2i] ∪ levels_[l][2i + 1].
    const int num_leaves = (num_tris + kLeaf - 1) / kLeaf;
    levels_.resize(1);
    levels_[0].resize(num_leaves);
    for (int i = 0; i < num_leaves; ++i) {
      Box& leaf = levels_[0][i];
      leaf = box_[i * kLeaf];
      for (int t = i * kLeaf + 1; t < std::min(num_tris, (i + 1) * kLeaf); ++t) leaf.Add(box_[t]);
    }
    for (size_t l = 0; levels_[l].size() > 1; ++l) {
      const size_t size = (levels_[l].size() + 1) / 2;
      levels_.resize(l + 2);
      std::vector<Box>& up = levels_[l + 1];
      const std::vector<Box>& down = levels_[l];
      up.resize(size);
      for (size_t i = 0; i < size; ++i) {
        up[i] = down[2 * i];
        if (2 * i + 1 < down.size()) up[i].Add(down[2 * i + 1]);
      }
    }
    // Squared distance between the boxes of x in frame A and y in frame B:
    // the test of A to B for x and of B to A for y.
    auto box_distance2 = [](const FrameTriangle& x, const FrameTriangle& y) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double gap = std::max(std::max(y.lo[k] - x.hi[k], x.lo[k] - y.hi[k]), 0.0);
        d2 += gap * gap;
      }
      return d2;
    };
    // The leaves' triangle boxes as columns (padding: empty boxes), so that a
    // triangle meets a leaf in one branch-free pass.
    leaf_box_.resize(num_leaves);
    for (int i = 0; i < num_leaves; ++i) {
      for (int l = 0; l < kLeaf; ++l) {
        const int t = i * kLeaf + l;
        for (int k = 0; k < 3; ++k) {
          leaf_box_[i].lo[k][l] = t < num_tris ? box_[t].lo[k] : kInf;
          leaf_box_[i].hi[k][l] = t < num_tris ? box_[t].hi[k] : -kInf;
        }
      }
    }
    // Every pair adds at most two entries to each direction; the entries are
    // written unconditionally and kept by advancing the count.
    size_t count_ab = 0, count_ba = 0;
    const bool both = r_ba != nullptr;
    const int top = static_cast<int>(levels_.size()) - 1;
    for (int i = 0; i < num_leaves; ++i) {
      const Box& leaf = levels_[0][i];
      // Nodes (level, index) that may hold leaves j >= i overlapping leaf i.
      int stack[2 * 64][2];
      int depth = 0;
      if (num_leaves > 0) stack[depth][0] = top, stack[depth][1] = 0, ++depth;
      while (depth > 0) {
        --depth;
        const int l = stack[depth][0], n = stack[depth][1];
        if (((n + 1) << l) - 1 < i || !leaf.Overlaps(levels_[l][n])) continue;
        if (l > 0) {
          for (int c = 2 * n; c <= 2 * n + 1; ++c) {
            if (c < static_cast<int>(levels_[l - 1].size())) stack[depth][0] = l - 1, stack[depth][1] = c, ++depth;
          }
          continue;
        }
        // Leaves i and n >= i: every pair of their triangles once.
        if (pairs_ab_.size() < count_ab + 2 * kLeaf * kLeaf) pairs_ab_.resize(2 * pairs_ab_.size() + 4 * kLeaf * kLeaf);
        if (pairs_ba_.size() < count_ba + 2 * kLeaf * kLeaf) pairs_ba_.resize(2 * pairs_ba_.size() + 4 * kLeaf * kLeaf);
        const LeafBoxes& other = leaf_box_[n];
        for (int t = i * kLeaf; t < std::min(num_tris, (i + 1) * kLeaf); ++t) {
          const Box& bt = box_[t];
          unsigned mask = 0;
          for (int m = 0; m < kLeaf; ++m) {
            bool overlap = true;
            for (int k = 0; k < 3; ++k) overlap &= (bt.lo[k] <= other.hi[k][m]) & (other.lo[k][m] <= bt.hi[k]);
            mask |= static_cast<unsigned>(overlap) << m;
          }
          if (n == i) mask &= ~0u << (t - i * kLeaf + 1);  // s > t
          for (; mask != 0; mask &= mask - 1) {
            const int s = n * kLeaf + __builtin_ctz(mask);
            const double ts = box_distance2(a[t], b[s]), st = box_distance2(a[s], b[t]);
            pairs_ab_[count_ab] = {t, s};
            count_ab += ts <= r_ab[t] * r_ab[t];
            pairs_ab_[count_ab] = {s, t};
            count_ab += st <= r_ab[s] * r_ab[s];
            if (!both) continue;
            pairs_ba_[count_ba] = {t, s};
            count_ba += st <= (*r_ba)[t] * (*r_ba)[t];
            pairs_ba_[count_ba] = {s, t};
            count_ba += ts <= (*r_ba)[s] * (*r_ba)[s];
          }
        }
      }
    }
    pairs_ab_.resize(count_ab);
    pairs_ba_.resize(count_ba);
    ToLists(num_tris, pairs_ab_, &start_ab_, &list_ab_, &fill_);
    ToLists(num_tris, pairs_ba_, &start_ba_, &list_ba_, &fill_);
  }

  // The lists of triangle t: [first, first + size).
  struct List {
    const int32_t* first;
    int size;
  };
  List ab(int t) const { return {list_ab_.data() + start_ab_[t], start_ab_[t + 1] - start_ab_[t]}; }
  List ba(int t) const { return {list_ba_.data() + start_ba_[t], start_ba_[t + 1] - start_ba_[t]}; }

 private:
  static constexpr int kLeaf = 4;
  struct Box {
    double lo[3], hi[3];
    void Add(const Box& o) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], o.lo[k]);
        hi[k] = std::max(hi[k], o.hi[k]);
      }
    }
    bool Overlaps(const Box& o) const {
      return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1] && lo[2] <= o.hi[2] &&
             o.lo[2] <= hi[2];
    }
  };
  // (owner, candidate) pairs to per-owner lists, in pair order.
  static void ToLists(int num_tris, const std::vector<std::pair<int32_t, int32_t>>& pairs, std::vector<int32_t>* start,
                      std::vector<int32_t>* list, std::vector<int32_t>* fill) {
    start->assign(num_tris + 1, 0);
    for (const auto& p : pairs) ++(*start)[p.first + 1];
    for (int t = 0; t < num_tris; ++t) (*start)[t + 1] += (*start)[t];
    list->resize(pairs.size());
    fill->assign(start->begin(), start->end() - 1);
    for (const auto& p : pairs) (*list)[(*fill)[p.first]++] = p.second;
  }

  struct LeafBoxes {
    double lo[3][kLeaf], hi[3][kLeaf];
  };
  std::vector<Box> box_;                  // widened boxes over both frames, by triangle
  std::vector<LeafBoxes> leaf_box_;       // the same by leaf, as columns
  std::vector<std::vector<Box>> levels_;  // the tree, leaves first
  std::vector<std::pair<int32_t, int32_t>> pairs_ab_, pairs_ba_;
  std::vector<int32_t> start_ab_, list_ab_, start_ba_, list_ba_, fill_;
};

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
#pragma GCC push_options
#pragma GCC target("avx512f")
// AVX-512F brings FMA: without this, GCC would fuse a·b + c, and the
// kernels would no longer give the bits of the others.
#pragma GCC optimize("fp-contract=off")
// GCC 12's _mm512_min_pd and _mm512_max_pd pass an undefined vector as the
// masked-off source, which -W(maybe-)uninitialized reports in callers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#define FAMC_SURFACE_AVX512
namespace {
namespace avx512 {
#include "codec/metrics/shared_topology_search.inc"
}  // namespace avx512
}  // namespace
#undef FAMC_SURFACE_AVX512
#pragma GCC diagnostic pop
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

bool CpuHasAvx512() {
#if FAMC_SURFACE_HAS_AVX2
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
#else
  return false;
#endif
}

}  // namespace

bool internal::SurfaceKernelAvailable(SurfaceKernel kernel) {
  switch (kernel) {
    case SurfaceKernel::kAvx2:
      return CpuHasAvx2();
    case SurfaceKernel::kAvx512:
      return CpuHasAvx512();
    default:
      return true;
  }
}

void internal::SharedTopologySurfaceDistance(SurfaceKernel kernel, const ConstVertexMap& a, const ConstVertexMap& b,
                                             const TriangleMatrix& triangles, double step, OneSidedSurfaceDistance* ab,
                                             OneSidedSurfaceDistance* ba) {
  if (kernel == SurfaceKernel::kAuto) {
    kernel = CpuHasAvx512() ? SurfaceKernel::kAvx512 : CpuHasAvx2() ? SurfaceKernel::kAvx2 : SurfaceKernel::kBaseline;
  }
#if FAMC_SURFACE_HAS_AVX2
  if (kernel == SurfaceKernel::kAvx512) {
    avx512::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
    return;
  }
  if (kernel == SurfaceKernel::kAvx2) {
    avx2::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
    return;
  }
#endif
  baseline::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
}

}  // namespace famc
