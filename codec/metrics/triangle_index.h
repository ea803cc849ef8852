// Spatial indexes over the triangles of one mesh frame, for the
// surface-distance metric (surface_distance.h): a bounding-volume hierarchy
// for nearest-triangle queries and a uniform grid for box-proximity queries.
// Both copy what they need: their inputs may go away.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "codec/mesh/animation.h"
#include "codec/metrics/triangle_geometry.h"

namespace famc {

// V x 3 vertex positions of one frame (row v = vertex v), e.g.
// Animation::frame(f) of a const or non-const Animation (binds without a copy
// to any row-major V x 3 block).
using ConstVertexMap = Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;

// A bounding-volume hierarchy over the triangles of one mesh frame, for
// nearest-point and box-proximity queries. Built by median splits along the
// longest axis of the triangle centroids, at most 4 triangles per leaf;
// axis-aligned boxes in double precision.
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
  double BoxDistanceSquaredToTriangleBox(int t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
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
  struct Box {
    double lo[3], hi[3];
  };

  std::vector<Node> nodes_;
  std::vector<PreparedTriangle> tri_;  // by slot (leaf order)
  std::vector<Box> box_;               // by slot: each triangle's own box
  std::vector<int32_t> triangle_of_;   // slot -> input triangle index
  std::vector<int32_t> position_of_;   // input triangle index -> slot
};

// A uniform grid over the bounding boxes of one mesh frame's triangles, for
// box-proximity queries (the candidate lists of the shared-topology search:
// cheaper than a BVH traversal for the many small queries of one frame). The
// cell edge is the mean of the triangles' largest box extents, enlarged when
// needed so that there are at most 32·T + 64 cells. Each triangle is listed in
// every cell its box overlaps.
class TriangleGrid {
 public:
  // vertices: V x 3 (finite); triangles: T x 3 with indices in [0, V). T may be 0.
  TriangleGrid(const ConstVertexMap& vertices, const TriangleMatrix& triangles);
  // The same over two frames of one topology: triangle t's box is the union
  // of its boxes in frame_a and frame_b (both V x 3, finite), so one query
  // serves the candidate lists of both directions (A to B and B to A).
  TriangleGrid(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b, const TriangleMatrix& triangles);
  // An empty grid (no triangles), for Rebuild.
  TriangleGrid() = default;
  // Makes this the grid of the two-frame constructor, reusing the storage
  // (a grid per frame of an animation allocates once).
  void Rebuild(const ConstVertexMap& frame_a, const ConstVertexMap& frame_b, const TriangleMatrix& triangles);

  // Appends to `out`, each once, every triangle whose bounding box is within
  // `radius` (input units) of the box [lo, hi] (box-to-box distance <=
  // radius): the same set as TriangleBvh::CollectNearBox, in another order
  // (deterministic: cell order, then insertion order).
  void CollectNearBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius,
                      std::vector<int32_t>* out) const;

  int num_triangles() const { return static_cast<int>(box_.size()); }

 private:
  struct Box {
    double lo[3], hi[3];
  };
  // Cell coordinate of x along axis k (clamped to the grid).
  int CellOf(int k, double x) const;

  double origin_[3] = {0, 0, 0};
  double inv_cell_ = 1;
  double magnitude_ = 0;  // largest |coordinate| of the triangles' boxes
  int dims_[3] = {0, 0, 0};
  std::vector<Box> box_;                   // by triangle
  std::vector<int32_t> first_cell_;        // 3 per triangle: lowest cell coordinates of its box
  std::vector<int32_t> cell_start_;        // CSR: cell c holds entries [cell_start_[c], cell_start_[c + 1])
  std::vector<int32_t> entries_;           // triangle indices
  std::vector<int32_t> last_cell_, fill_;  // scratch of Rebuild
};

}  // namespace famc
