// Spatial layers of the FAMC `ld` coder (DESIGN.md §5 "ld" row; Stefanoski
// et al., "Scalable linear predictive coding of time-consistent 3D mesh
// sequences", 3DTV-CON 2007: patch-based decimation).
//
// Built from the connectivity alone, so the decoder derives exactly the same
// layers with no side information. One round of decimation:
//   1. visit the vertices in index order; a vertex v is removable when it is
//      not a neighbour of a vertex already removed in this round, it is an
//      interior manifold vertex (its triangles form one closed, consistently
//      oriented fan; boundary, non-manifold and degenerate-triangle vertices
//      are never removed) and its valence k is 3..6;
//   2. its patch (v and its 1-ring r_0..r_{k-1}) is retriangulated: among all
//      triangulations of the k-gon (1, 2, 5, 14 for k = 3..6), the one whose
//      ring valences afterwards are closest to 6 (sum of (valence - 6)^2,
//      ties: the first in a fixed enumeration), skipping any that would add an
//      edge the mesh already has (or, for k = 3, a triangle it already has);
//      if none is possible v stays. The new triangles keep the orientation of
//      the fan they replace;
//   3. v is removed at once (the next candidates see the updated mesh) and its
//      ring is marked, so every removed vertex's recorded ring consists of
//      vertices that survive the round.
// Rounds repeat until max_layers - 1 rounds ran or a round removes nothing.
// The vertices removed in round 1 form the finest layer L, those of round L
// layer 1; the remainder is the base layer 0.
//
// Every layer lists its vertices in coding order with, per vertex, the ring
// used for spatial prediction; every ring vertex precedes the vertex in the
// coding order (coarser layer, or earlier in the base layer):
//   - removed layers: the 1-ring in the mesh of that round, in its cyclic
//     (fan) order, so a local frame (normal, tangent) can be built from it;
//   - base layer: vertices in breadth-first order over the base mesh (start
//     at the lowest unvisited index, neighbours in ascending index order);
//     the ring of a base vertex is its base-mesh neighbours visited before it
//     (ascending coding position), empty for the first vertex of each
//     component and for vertices in no triangle.
// Properties (tested): every vertex in exactly one layer; the mesh of each
// round has no degenerate triangle and no triangle or edge that the previous
// one did not allow (no duplicates are created), and stays manifold where the
// input was.
#pragma once

#include <cstdint>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// Largest max_layers accepted (base + 15 removed layers).
inline constexpr int kMaxLdLayers = 16;

// One layer in coding order: vertex i of the layer is vertices[i], its ring
// ring[ring_offsets[i] .. ring_offsets[i+1]) (CSR, ring_offsets has
// vertices.size() + 1 entries).
struct LdLayer {
  std::vector<int32_t> vertices;
  std::vector<int32_t> ring_offsets{0};
  std::vector<int32_t> ring;

  int size() const { return static_cast<int>(vertices.size()); }
  int ring_begin(int i) const { return ring_offsets[static_cast<size_t>(i)]; }
  int ring_end(int i) const { return ring_offsets[static_cast<size_t>(i) + 1]; }
};

struct LdLayers {
  // V entries: 0 = base layer (coarsest remainder), 1..L = removed layers,
  // L = finest (removed first).
  std::vector<int> layer_of_vertex;
  // L + 1, including the base.
  int num_layers = 0;
  // num_layers entries, coarse to fine (coding order): layers[0] = base.
  std::vector<LdLayer> layers;
  // The mesh of layers 0..k for k = 0 .. num_layers - 2 (T_k x 3, indices
  // into the full vertex set; the mesh of all layers is the input).
  std::vector<TriangleMatrix> coarse_meshes;
};

// triangles: T x 3 in [0, num_vertices) (may be empty: then every vertex is a
// base vertex with an empty ring). max_layers in [1, kMaxLdLayers].
// InvalidArgument for a bad count or index (naming the triangle). Never fails
// on odd connectivity (non-manifold, degenerate or duplicate triangles):
// vertices that cannot be removed safely stay in coarser layers.
// O(rounds · T) time.
StatusOr<LdLayers> BuildLdLayers(const TriangleMatrix& triangles, int num_vertices, int max_layers);

}  // namespace famc
