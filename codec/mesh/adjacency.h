// Mesh adjacency in CSR form from a TriangleMatrix (T x 3, 0-based), for
// motion segmentation (DESIGN.md §4.2), skinning (§4.4) and frame-0 coding (§4.7).
//
// CSR layout, for N elements (vertices or triangles):
//   offsets     N + 1 entries, offsets[0] = 0, non-decreasing,
//               offsets[N] = neighbours.size();
//   neighbours  the neighbours of element i are
//               neighbours[offsets[i] .. offsets[i+1]), sorted ascending,
//               unique, never i itself.
// Every relation is symmetric: j is a neighbour of i iff i is one of j.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

struct CsrAdjacency {
  std::vector<int32_t> offsets;     // N + 1
  std::vector<int32_t> neighbours;  // offsets[N], each row sorted and unique

  int size() const { return offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1; }
  int degree(int i) const { return offsets[i + 1] - offsets[i]; }
  // The neighbours of element i (a view into `neighbours`).
  std::span<const int32_t> of(int i) const {
    return std::span<const int32_t>(neighbours.data() + offsets[i], static_cast<size_t>(degree(i)));
  }
};

// Vertex adjacency: u and v are neighbours iff some triangle has both (an
// edge of the mesh). N = num_vertices; a vertex used by no triangle has no
// neighbours. Degenerate triangles (a repeated index) add only their real
// edges. Fails (InvalidArgument) if num_vertices <= 0 or an index is outside
// [0, num_vertices), naming the triangle. O(T log T) time, O(T) memory.
StatusOr<CsrAdjacency> BuildVertexAdjacency(const TriangleMatrix& triangles, int num_vertices);

// Triangle adjacency across edges: s and t are neighbours iff they share an
// edge {a, b} (a != b), in either orientation. N = T. A non-manifold edge
// shared by k triangles makes all k pairwise neighbours; two triangles with
// the same three vertices are neighbours. Same index checks as above.
// O(T log T) time.
StatusOr<CsrAdjacency> BuildTriangleAdjacency(const TriangleMatrix& triangles, int num_vertices);

}  // namespace famc
