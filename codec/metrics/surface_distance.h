// Surface-to-surface distance between two triangle meshes (the da_surface
// figure of DESIGN.md §7, est.: MPEG's Da is defined in N8499, which we could
// not read; this follows the MESH tool's idea of sampling one surface and
// measuring the exact distance to the other, in both directions).
//
// Definitions used here (exact, so that results can be reproduced):
//
// Sampling. A triangle (p0, p1, p2) whose longest edge is L is cut into n²
// congruent sub-triangles by the barycentric grid of spacing 1/n, with
//   n = max(1, ceil(L / step)),
// and gets one sample at the centroid of each sub-triangle:
//   "upward"   sub-triangles (i, j), i + j <= n − 1: (u, v) = ((i + 1/3)/n, (j + 1/3)/n)
//   "downward" sub-triangles (i, j), i + j <= n − 2: (u, v) = ((i + 2/3)/n, (j + 2/3)/n)
//   sample = p0 + u·(p1 − p0) + v·(p2 − p0).
// So neighbouring samples are at most `step` apart along every edge direction,
// a triangle smaller than `step` gets exactly its centroid, every sample
// stands for the same area inside its triangle (midpoint quadrature), and no
// point of a shared edge is counted twice. Degenerate triangles are sampled
// the same way.
//
// Distance. For each sample s of mesh A, d_AB(s) = min over triangles t of B
// of the Euclidean distance from s to the nearest point of t (point to
// triangle, not point to samples); likewise d_BA for the samples of B.
//
// Symmetric RMS:  rms = sqrt((Σ_s∈A d_AB(s)² + Σ_s∈B d_BA(s)²) / (n_A + n_B)).
// It is symmetric in A and B by construction (swapping the meshes swaps the
// two sums and the two counts).
//
// The nearest triangle is found through a bounding-volume hierarchy
// (triangle_index.h) with exact pruning, or on a shared topology through the
// candidate search of shared_topology_search.h. Either way the result is the
// brute-force minimum over all triangles, up to rounding (tested to 1e-12).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/metrics/triangle_index.h"

namespace famc {

// Number of samples the rule above puts on the triangles at `step` (input
// units), as a double so that absurd inputs cannot overflow.
double CountSurfaceSamples(const ConstVertexMap& vertices, const TriangleMatrix& triangles, double step);

// Calls fn(sample, triangle_index) for every sample of the rule above, in
// triangle order, then grid order (upward sub-triangles row by row, then
// downward ones). Precondition: step > 0 and finite, finite coordinates.
template <typename Fn>
void ForEachSurfaceSample(const ConstVertexMap& vertices, const TriangleMatrix& triangles, double step, Fn&& fn);

// One direction of the distance: samples of one mesh against the other.
struct OneSidedSurfaceDistance {
  double sum_squared = 0;  // Σ d², input units²
  int64_t num_samples = 0;
  double max = 0;  // largest sampled distance (sampled one-sided Hausdorff), input units
};

// Both directions for one frame pair, as defined at the top of this file.
struct SurfaceDistance {
  OneSidedSurfaceDistance a_to_b;  // samples of A against surface B
  OneSidedSurfaceDistance b_to_a;  // samples of B against surface A
  double rms = 0;                  // symmetric RMS, input units
};

// Samples of `from` against the surface indexed by `to` (built from
// `to_vertices` and, when same_topology, from the same triangle list as
// `from`). General case: one BVH query per sample, seeded with the previous
// sample's nearest triangle. Shared topology (same_topology = true; `to` is
// then not used): the search of shared_topology_search.h. Either way the
// brute-force minimum up to rounding; the result does not depend on threads.
OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices, const TriangleBvh& to, double step,
                                                 bool same_topology);

// Symmetric RMS surface distance between mesh A and mesh B at sampling `step`
// (input units). Errors (InvalidArgument): a mesh without triangles, step not
// finite and > 0, or more than kMaxSurfaceSamples samples on either mesh.
// Single-threaded: callers parallelise over frames.
inline constexpr double kMaxSurfaceSamples = 1 << 26;  // per mesh per frame (~67 M)
StatusOr<SurfaceDistance> ComputeSurfaceDistance(const ConstVertexMap& a_vertices, const TriangleMatrix& a_triangles,
                                                 const ConstVertexMap& b_vertices, const TriangleMatrix& b_triangles,
                                                 double step);

namespace internal {
// The instruction sets the shared-topology kernels are built for. Every one
// does the same IEEE operations in each lane in the same order (packs of 2,
// 4 or 8 doubles, no fused multiply-add), so all give the same bits
// (tested). kAuto, what the functions above use, takes AVX-512 when the CPU
// has it, else AVX2 when it has that.
enum class SurfaceKernel { kAuto, kBaseline, kAvx2, kAvx512 };
// False only for kAvx2 or kAvx512 on a build (non-GCC or non-x86-64) or CPU
// without it.
bool SurfaceKernelAvailable(SurfaceKernel kernel);
// ComputeSurfaceDistance with the given kernels; Unimplemented when they are
// not available.
StatusOr<SurfaceDistance> ComputeSurfaceDistanceWith(SurfaceKernel kernel, const ConstVertexMap& a_vertices,
                                                     const TriangleMatrix& a_triangles,
                                                     const ConstVertexMap& b_vertices,
                                                     const TriangleMatrix& b_triangles, double step);
}  // namespace internal

// ---------------------------------------------------------------------------
// Implementation of the sampling template.

namespace internal {
// n of the sampling rule for a triangle with longest edge `longest`, as a double.
inline double SubdivisionCount(double longest, double step) {
  const double n = std::ceil(longest / step);
  return n < 1 ? 1 : n;
}

// n of the sampling rule for triangle t (corner p0, edges e1 = p1 − p0, e2 = p2 − p0).
inline int TriangleSubdivision(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double step) {
  const double longest = std::sqrt(std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()}));
  return static_cast<int>(SubdivisionCount(longest, step));
}

// fn(u, v) for the barycentric coordinates (along e1 and e2) of the n²
// samples of a triangle cut n times per side, in the order of the rule above.
template <typename Fn>
void ForEachTriangleUv(int n, Fn&& fn) {
  const double inv_n = 1.0 / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; i + j <= n - 1; ++j) fn((i + 1.0 / 3.0) * inv_n, (j + 1.0 / 3.0) * inv_n);
  }
  for (int i = 0; i < n - 1; ++i) {
    for (int j = 0; i + j <= n - 2; ++j) fn((i + 2.0 / 3.0) * inv_n, (j + 2.0 / 3.0) * inv_n);
  }
}

// fn(sample, u, v) for the n² samples of one triangle (corner p0, edges e1, e2).
template <typename Fn>
void ForEachTriangleSample(const Eigen::Vector3d& p0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, int n,
                           Fn&& fn) {
  ForEachTriangleUv(n, [&](double u, double v) { fn(Eigen::Vector3d(p0 + u * e1 + v * e2), u, v); });
}
}  // namespace internal

template <typename Fn>
void ForEachSurfaceSample(const ConstVertexMap& vertices, const TriangleMatrix& triangles, double step, Fn&& fn) {
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = vertices.row(triangles(t, 1)).transpose() - p0;
    const Eigen::Vector3d e2 = vertices.row(triangles(t, 2)).transpose() - p0;
    internal::ForEachTriangleSample(p0, e1, e2, internal::TriangleSubdivision(e1, e2, step),
                                    [&](const Eigen::Vector3d& s, double, double) { fn(s, t); });
  }
}

}  // namespace famc
