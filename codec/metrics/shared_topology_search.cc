#include "codec/metrics/shared_topology_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// The AVX2 build of the kernels needs GCC's target pragma (x86-64 only);
// elsewhere only the baseline kernels exist.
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

}  // namespace

bool internal::SurfaceKernelAvailable(SurfaceKernel kernel) { return kernel != SurfaceKernel::kAvx2 || CpuHasAvx2(); }

void internal::SharedTopologySurfaceDistance(SurfaceKernel kernel, const ConstVertexMap& a, const ConstVertexMap& b,
                                             const TriangleMatrix& triangles, double step, OneSidedSurfaceDistance* ab,
                                             OneSidedSurfaceDistance* ba) {
  if (kernel == SurfaceKernel::kAuto) kernel = CpuHasAvx2() ? SurfaceKernel::kAvx2 : SurfaceKernel::kBaseline;
#if FAMC_SURFACE_HAS_AVX2
  if (kernel == SurfaceKernel::kAvx2) {
    avx2::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
    return;
  }
#endif
  baseline::SharedTopologySearch::ForThisThread().Run(a, b, triangles, step, ab, ba);
}

}  // namespace famc
