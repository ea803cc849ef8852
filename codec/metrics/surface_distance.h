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
// The nearest-triangle search goes through a bounding-volume hierarchy with
// exact pruning (a box is skipped only when its distance is at least the best
// distance found), so it returns what the brute-force minimum over all
// triangles returns, up to the rounding of the final comparison.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// V x 3 row-major vertex positions of one frame (row v = vertex v), e.g.
// Animation::frame(f).
using ConstVertexMap = Animation::ConstFrameMap;

// Squared Euclidean distance from p to the nearest point of the closed
// triangle (a, b, c). Exact in the sense of plain double arithmetic: inside
// the triangle's prism it is the squared plane distance, outside it the
// smallest squared distance to the three edges. Degenerate triangles (zero
// area: a segment or a point) are handled as their edges.
double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// A bounding-volume hierarchy over the triangles of one mesh frame, for
// nearest-point queries. Built by median splits along the longest axis of the
// triangle centroids, at most 4 triangles per leaf; axis-aligned boxes in
// double precision. Copies the coordinates it needs: the inputs may go away.
class TriangleBvh {
 public:
  // vertices: V x 3; triangles: T x 3 with indices in [0, V) (not checked
  // here: callers pass validated animations). T may be 0 (then every query
  // returns +inf).
  TriangleBvh(const ConstVertexMap& vertices, const TriangleMatrix& triangles);

  struct Nearest {
    double distance_squared;  // squared distance to the nearest triangle, input units²
    int triangle;             // its index in the input triangle list (-1 if T = 0)
  };
  // Nearest triangle to p. `hint` (a triangle index, or -1) is evaluated first
  // to seed the bound; it only changes the speed, never the result.
  Nearest Query(const Eigen::Vector3d& p, int hint = -1) const;

  int num_triangles() const { return static_cast<int>(position_of_.size()); }

 private:
  struct Node {
    double lo[3], hi[3];  // box
    int32_t first;        // leaf: first slot in tri_; inner: index of the right child
    int32_t count;        // leaf: number of triangles (> 0); inner: 0 (left child = this + 1)
  };
  double TriangleSlotDistanceSquared(const Eigen::Vector3d& p, int slot) const;

  std::vector<Node> nodes_;
  std::vector<double> tri_;            // 9 doubles per slot: the 3 corners, leaf order
  std::vector<int32_t> triangle_of_;   // slot -> input triangle index
  std::vector<int32_t> position_of_;   // input triangle index -> slot
};

// Number of samples the rule above puts on the triangles at `step` (input
// units), as a double so that absurd inputs cannot overflow.
double CountSurfaceSamples(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                           double step);

// Calls fn(sample, triangle_index) for every sample of the rule above, in
// triangle order, then grid order (upward sub-triangles row by row, then
// downward ones). Precondition: step > 0 and finite, finite coordinates.
template <typename Fn>
void ForEachSurfaceSample(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                          double step, Fn&& fn);

// One direction of the distance: samples of one mesh against the other.
struct OneSidedSurfaceDistance {
  double sum_squared = 0;  // Σ d², input units²
  int64_t num_samples = 0;
  double max = 0;          // largest sampled distance (sampled one-sided Hausdorff), input units
};

// Both directions for one frame pair, as defined at the top of this file.
struct SurfaceDistance {
  OneSidedSurfaceDistance a_to_b;  // samples of A against surface B
  OneSidedSurfaceDistance b_to_a;  // samples of B against surface A
  double rms = 0;                  // symmetric RMS, input units
};

// Samples of `from` against the surface indexed by `to`. When the two meshes
// share their triangle list, pass same_topology = true: sample i of triangle t
// then seeds the search with triangle t (speed only).
OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const TriangleBvh& to, double step,
                                                 bool same_topology);

// Symmetric RMS surface distance between mesh A and mesh B at sampling `step`
// (input units). Errors (InvalidArgument): a mesh without triangles, step not
// finite and > 0, or more than kMaxSurfaceSamples samples on either mesh.
// Single-threaded: callers parallelise over frames.
inline constexpr double kMaxSurfaceSamples = 1 << 26;  // per mesh per frame (~67 M)
StatusOr<SurfaceDistance> ComputeSurfaceDistance(const ConstVertexMap& a_vertices,
                                                 const TriangleMatrix& a_triangles,
                                                 const ConstVertexMap& b_vertices,
                                                 const TriangleMatrix& b_triangles,
                                                 double step);

// ---------------------------------------------------------------------------
// Implementation of the template.

namespace internal {
// n of the sampling rule for a triangle with longest edge `longest`, as a double.
inline double SubdivisionCount(double longest, double step) {
  const double n = std::ceil(longest / step);
  return n < 1 ? 1 : n;
}
}  // namespace internal

template <typename Fn>
void ForEachSurfaceSample(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                          double step, Fn&& fn) {
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = vertices.row(triangles(t, 1)).transpose() - p0;
    const Eigen::Vector3d e2 = vertices.row(triangles(t, 2)).transpose() - p0;
    const double longest =
        std::sqrt(std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()}));
    const int n = static_cast<int>(internal::SubdivisionCount(longest, step));
    const double inv_n = 1.0 / n;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j <= n - 1; ++j) {
        const double u = (i + 1.0 / 3.0) * inv_n, v = (j + 1.0 / 3.0) * inv_n;
        fn(Eigen::Vector3d(p0 + u * e1 + v * e2), t);
      }
    }
    for (int i = 0; i < n - 1; ++i) {
      for (int j = 0; i + j <= n - 2; ++j) {
        const double u = (i + 2.0 / 3.0) * inv_n, v = (j + 2.0 / 3.0) * inv_n;
        fn(Eigen::Vector3d(p0 + u * e1 + v * e2), t);
      }
    }
  }
}

}  // namespace famc
