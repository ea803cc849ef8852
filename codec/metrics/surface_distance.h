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
// exact pruning (a box or triangle is skipped only when a lower bound of its
// distance is at least the best distance found); on a shared topology each
// triangle's samples scan a candidate list proven to hold the nearest
// triangle (see SampledDistanceToSurface). Either way the result is the
// brute-force minimum over all triangles, up to rounding (tested to 1e-12).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// V x 3 vertex positions of one frame (row v = vertex v), e.g.
// Animation::frame(f) of a const or non-const Animation (binds without a copy
// to any row-major V x 3 block).
using ConstVertexMap =
    Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;

// A triangle prepared for repeated point-distance queries: unit normal and
// unit in-plane edge normals (pointing inward), computed once.
//
// Distance rule (plain double arithmetic): with h the signed distance of p to
// the triangle's plane and σ_k the signed in-plane distances to the three edge
// lines, the squared distance is h² when every σ_k >= 0 (p's projection is
// inside), else the smallest squared distance to the three edges (segments).
// Triangles with a corner angle of sin < 1e-12 (zero area: a segment or a
// point) are treated as their three edges.
class PreparedTriangle {
 public:
  PreparedTriangle() = default;
  PreparedTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

  // Squared distance from p to the closed triangle, input units².
  double DistanceSquared(const Eigen::Vector3d& p) const;
  // The same when it is < `bound`; otherwise some value >= bound (a cheap
  // lower bound, h² + (largest edge-line violation)², is used to skip the
  // exact computation). The search loops prune with it.
  double DistanceSquaredIfBelow(const Eigen::Vector3d& p, double bound) const;

  const Eigen::Vector3d& corner(int k) const { return corner_[k]; }
  // True for a zero-area triangle (then normal() and edge_normal() are unset).
  bool degenerate() const { return degenerate_; }
  // Unit normal of (b − a) x (c − a).
  const Eigen::Vector3d& normal() const { return normal_; }
  // Unit in-plane normal of edge k (corner k to corner k + 1 mod 3), pointing inward.
  const Eigen::Vector3d& edge_normal(int k) const { return edge_normal_[k]; }

 private:
  double EdgesDistanceSquared(const Eigen::Vector3d& p) const;

  Eigen::Vector3d corner_[3];
  Eigen::Vector3d normal_;        // unit normal of (b − a) x (c − a)
  Eigen::Vector3d edge_normal_[3];  // unit, in-plane, inward, of edges ab, bc, ca
  bool degenerate_ = true;
};

// Squared Euclidean distance from p to the nearest point of the closed
// triangle (a, b, c): PreparedTriangle(a, b, c).DistanceSquared(p).
double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// A bounding-volume hierarchy over the triangles of one mesh frame, for
// nearest-point and box-proximity queries. Built by median splits along the
// longest axis of the triangle centroids, at most 4 triangles per leaf;
// axis-aligned boxes in double precision. Copies what it needs: the inputs
// may go away.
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

  // Appends to `out` (input triangle indices, any order) every triangle whose
  // bounding box is within `radius` (input units) of the box [lo, hi]
  // (box-to-box distance <= radius). A superset of the triangles that come
  // within `radius` of any point of the box.
  void CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius,
                      std::vector<int32_t>* out) const;

  // Squared distance between triangle t's bounding box and the box [lo, hi].
  double BoxDistanceSquaredToTriangleBox(int t, const Eigen::Vector3d& lo,
                                         const Eigen::Vector3d& hi) const {
    const Box& b = box_[position_of_[t]];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double gap = std::max({b.lo[k] - hi[k], lo[k] - b.hi[k], 0.0});
      d2 += gap * gap;
    }
    return d2;
  }
  // Input triangle indices in leaf order: runs of consecutive entries are
  // spatially compact.
  const std::vector<int32_t>& triangles_in_leaf_order() const { return triangle_of_; }

  // Triangle t (input index), prepared.
  const PreparedTriangle& triangle(int t) const { return tri_[position_of_[t]]; }
  int num_triangles() const { return static_cast<int>(position_of_.size()); }

 private:
  struct Node {
    double lo[3], hi[3];  // box
    int32_t first;        // leaf: first slot in tri_; inner: index of the right child
    int32_t count;        // leaf: number of triangles (> 0); inner: 0 (left child = this + 1)
  };

  std::vector<Node> nodes_;
  struct Box { double lo[3], hi[3]; };
  std::vector<PreparedTriangle> tri_;  // by slot (leaf order)
  std::vector<Box> box_;               // by slot: each triangle's own box
  std::vector<int32_t> triangle_of_;   // slot -> input triangle index
  std::vector<int32_t> position_of_;   // input triangle index -> slot
};

// A uniform grid over the bounding boxes of one mesh frame's triangles, for
// box-proximity queries (the candidate lists of the shared-topology path:
// cheaper than a BVH traversal for the many small queries of one frame). The
// cell edge is the mean of the triangles' largest box extents, enlarged when
// needed so that there are at most 8·T + 64 cells. Each triangle is listed in
// every cell its box overlaps. Copies what it needs.
class TriangleGrid {
 public:
  // vertices: V x 3 (finite); triangles: T x 3 with indices in [0, V). T may be 0.
  TriangleGrid(const ConstVertexMap& vertices, const TriangleMatrix& triangles);
  // The same over two frames of one topology: triangle t's box is the union
  // of its boxes in frame_a and frame_b (both V x 3, finite), so one query
  // serves the candidate lists of both directions (A to B and B to A).
  TriangleGrid(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b,
               const TriangleMatrix& triangles);
  // An empty grid (no triangles), for Rebuild.
  TriangleGrid() = default;
  // Makes this the grid of the two-frame constructor, reusing the storage
  // (a grid per frame of an animation allocates once).
  void Rebuild(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b,
               const TriangleMatrix& triangles);

  // Appends to `out`, each once, every triangle whose bounding box is within
  // `radius` (input units) of the box [lo, hi] (box-to-box distance <=
  // radius): the same set as TriangleBvh::CollectNearBox, in another order
  // (deterministic: cell order, then insertion order).
  void CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius,
                      std::vector<int32_t>* out) const;

  int num_triangles() const { return static_cast<int>(box_.size()); }

 private:
  struct Box { double lo[3], hi[3]; };
  // Cell coordinate of x along axis k (clamped to the grid).
  int CellOf(int k, double x) const;

  double origin_[3] = {0, 0, 0};
  double inv_cell_ = 1;
  double magnitude_ = 0;  // largest |coordinate| of the triangles' boxes
  int dims_[3] = {0, 0, 0};
  std::vector<Box> box_;             // by triangle
  std::vector<int32_t> first_cell_;  // 3 per triangle: lowest cell coordinates of its box
  std::vector<int32_t> cell_start_;  // CSR: cell c holds entries [cell_start_[c], cell_start_[c + 1])
  std::vector<int32_t> entries_;     // triangle indices
  std::vector<int32_t> last_cell_, fill_;  // scratch of Rebuild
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

// Samples of `from` against the surface indexed by `to` (built from
// `to_vertices` and the same triangle list when same_topology).
//
// General case: one BVH query per sample, seeded with the previous sample's
// nearest triangle. Shared topology (same_topology = true; `to` is then not
// used): for a sample s of triangle t, the exact distance d_t(s) to the other
// mesh's triangle t is the seed. It is convex in s's barycentric coordinates,
// so it is at most R_t = the largest distance from t's corners to that
// triangle. Only triangles whose boxes come within R_t of t's box (one
// TriangleGrid query over the union of both frames' boxes, shared by the two
// directions and by 4 consecutive triangles of a spatial order) and that no
// separating direction (t's normal and edge normals, the candidate's plane
// and edge lines) keeps farther than R_t can hold a nearer point. For each
// candidate c the signed distance to c's plane, the signed distances to its
// edge lines and the positions along its edges are affine in (u, v): the
// exact distance follows from them in closed form (two or four doubles at a
// time: SurfaceKernel below),
// and so do lower bounds. Samples go in runs of 8, taken in a compact order
// (row by row, upward and downward samples of a row interleaved, rows back
// and forth, so a run covers a small (u, v) box); a run skips c when the
// bound over the run's box reaches the run's largest distance so far, or
// when every sample's own bound reaches its distance.
// Rounding is covered by a slack of 1e-12 x the largest coordinate magnitude
// (it only keeps more candidates), so both paths give the brute-force
// minimum up to rounding. Sums are formed per triangle, then added in
// triangle order: the result does not depend on threads.
OneSidedSurfaceDistance SampledDistanceToSurface(const ConstVertexMap& from_vertices,
                                                 const TriangleMatrix& from_triangles,
                                                 const ConstVertexMap& to_vertices,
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

namespace internal {
// The instruction sets the shared-topology kernels are built for. Every one
// does the same IEEE operations in each lane in the same order (packs of 2
// or 4 doubles, no fused multiply-add), so all give the same bits (tested).
// kAuto, what the functions above use, takes AVX2 when the CPU has it.
enum class SurfaceKernel { kAuto, kBaseline, kAvx2 };
// False only for kAvx2 on a build (non-GCC or non-x86-64) or CPU without it.
bool SurfaceKernelAvailable(SurfaceKernel kernel);
// ComputeSurfaceDistance with the given kernels; Unimplemented when they are
// not available.
StatusOr<SurfaceDistance> ComputeSurfaceDistanceWith(SurfaceKernel kernel,
                                                     const ConstVertexMap& a_vertices,
                                                     const TriangleMatrix& a_triangles,
                                                     const ConstVertexMap& b_vertices,
                                                     const TriangleMatrix& b_triangles, double step);
}  // namespace internal

// ---------------------------------------------------------------------------
// Implementation of the inline hot paths and the template.

inline double PreparedTriangle::DistanceSquaredIfBelow(const Eigen::Vector3d& p,
                                                       double bound) const {
  if (degenerate_) return EdgesDistanceSquared(p);
  const double h = normal_.dot(p - corner_[0]);
  const double h2 = h * h;
  if (h2 >= bound) return h2;  // the plane is no farther than the triangle
  const double s0 = edge_normal_[0].dot(p - corner_[0]);
  const double s1 = edge_normal_[1].dot(p - corner_[1]);
  const double s2 = edge_normal_[2].dot(p - corner_[2]);
  if (s0 >= 0 && s1 >= 0 && s2 >= 0) return h2;
  // Outside an edge line by o, the in-plane distance is at least o.
  const double o = -std::min({s0, s1, s2});
  const double lower = h2 + o * o;
  if (lower >= bound) return lower;
  return EdgesDistanceSquared(p);
}

namespace internal {
// n of the sampling rule for a triangle with longest edge `longest`, as a double.
inline double SubdivisionCount(double longest, double step) {
  const double n = std::ceil(longest / step);
  return n < 1 ? 1 : n;
}

// n of the sampling rule for triangle t (corner p0, edges e1 = p1 − p0, e2 = p2 − p0).
inline int TriangleSubdivision(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double step) {
  const double longest =
      std::sqrt(std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()}));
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
void ForEachTriangleSample(const Eigen::Vector3d& p0, const Eigen::Vector3d& e1,
                           const Eigen::Vector3d& e2, int n, Fn&& fn) {
  ForEachTriangleUv(n, [&](double u, double v) { fn(Eigen::Vector3d(p0 + u * e1 + v * e2), u, v); });
}
}  // namespace internal

template <typename Fn>
void ForEachSurfaceSample(const ConstVertexMap& vertices, const TriangleMatrix& triangles,
                          double step, Fn&& fn) {
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const Eigen::Vector3d p0 = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = vertices.row(triangles(t, 1)).transpose() - p0;
    const Eigen::Vector3d e2 = vertices.row(triangles(t, 2)).transpose() - p0;
    internal::ForEachTriangleSample(p0, e1, e2, internal::TriangleSubdivision(e1, e2, step),
                                    [&](const Eigen::Vector3d& s, double, double) { fn(s, t); });
  }
}

}  // namespace famc
