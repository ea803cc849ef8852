#include "codec/ld/ld_layers.h"

#include <algorithm>
#include <array>
#include <string>

#include "codec/mesh/adjacency.h"

namespace famc {
namespace {

using Tri = std::array<int32_t, 3>;
// A triangulation of a k-gon: triangles as polygon positions (a < b < c, the
// polygon's orientation).
using PolygonTriangulation = std::vector<std::array<int, 3>>;

// All triangulations of the chain i..j closed by the edge (i, j).
std::vector<PolygonTriangulation> Triangulations(int i, int j) {
  if (j - i < 2) return {PolygonTriangulation{}};
  std::vector<PolygonTriangulation> out;
  for (int m = i + 1; m < j; ++m) {
    for (const PolygonTriangulation& left : Triangulations(i, m))
      for (const PolygonTriangulation& right : Triangulations(m, j)) {
        PolygonTriangulation t = left;
        t.insert(t.end(), right.begin(), right.end());
        t.push_back({i, m, j});
        out.push_back(std::move(t));
      }
  }
  return out;
}

// Triangulations of the k-gon for k = 3..6 (index k), built once.
const std::vector<PolygonTriangulation>& TriangulationsOf(int k) {
  static const std::array<std::vector<PolygonTriangulation>, 7> table = [] {
    std::array<std::vector<PolygonTriangulation>, 7> t;
    for (int n = 3; n <= 6; ++n) t[static_cast<size_t>(n)] = Triangulations(0, n - 1);
    return t;
  }();
  return table[static_cast<size_t>(k)];
}

class DecimationMesh {
 public:
  DecimationMesh(const TriangleMatrix& triangles, int num_vertices) : incident_(static_cast<size_t>(num_vertices)) {
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
      AddTriangle({triangles(t, 0), triangles(t, 1), triangles(t, 2)});
  }

  // The closed fan of v in cyclic order, or false when v is a boundary,
  // non-manifold or degenerate vertex (the only ones safe to remove are
  // interior manifold vertices).
  bool ClosedRing(int v, std::vector<int32_t>* ring) {
    const std::vector<int32_t>& inc = incident_[static_cast<size_t>(v)];
    const size_t k = inc.size();
    if (k < 3) return false;
    std::vector<std::pair<int32_t, int32_t>>& next = next_;  // (a, b) for triangle (v, a, b)
    next.clear();
    for (int32_t t : inc) {
      const Tri& tri = tris_[static_cast<size_t>(t)];
      const int at = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
      const int32_t a = tri[static_cast<size_t>((at + 1) % 3)], b = tri[static_cast<size_t>((at + 2) % 3)];
      if (a == v || b == v || a == b) return false;
      next.emplace_back(a, b);
    }
    std::sort(next.begin(), next.end());
    for (size_t i = 1; i < k; ++i)
      if (next[i].first == next[i - 1].first) return false;  // two triangles leave one edge
    ring->clear();
    int32_t cur = next[0].first;
    for (size_t step = 0; step < k; ++step) {
      ring->push_back(cur);
      auto it = std::lower_bound(next.begin(), next.end(), std::make_pair(cur, INT32_MIN));
      if (it == next.end() || it->first != cur) return false;  // open fan: boundary
      cur = it->second;
    }
    if (cur != (*ring)[0]) return false;  // several fans around v
    // The sources of `next` are unique, and the walk visited only sources:
    // the ring repeats a vertex iff the walk came back early.
    for (size_t i = 1; i < k; ++i)
      if ((*ring)[i] == (*ring)[0]) return false;
    return true;
  }

  bool HasEdge(int32_t a, int32_t b) const {
    for (int32_t t : incident_[static_cast<size_t>(a)]) {
      const Tri& tri = tris_[static_cast<size_t>(t)];
      if (tri[0] == b || tri[1] == b || tri[2] == b) return true;
    }
    return false;
  }

  bool HasTriangle(int32_t a, int32_t b, int32_t c) const {
    for (int32_t t : incident_[static_cast<size_t>(a)]) {
      const Tri& tri = tris_[static_cast<size_t>(t)];
      const auto has = [&](int32_t x) { return tri[0] == x || tri[1] == x || tri[2] == x; };
      if (has(b) && has(c)) return true;
    }
    return false;
  }

  int Valence(int32_t u) {
    std::vector<int32_t>& n = scratch_;
    n.clear();
    for (int32_t t : incident_[static_cast<size_t>(u)])
      for (int32_t x : tris_[static_cast<size_t>(t)])
        if (x != u) n.push_back(x);
    std::sort(n.begin(), n.end());
    return static_cast<int>(std::unique(n.begin(), n.end()) - n.begin());
  }

  // Replaces the fan of v (ring in cyclic order) by the valid triangulation
  // of the hole whose ring valences end closest to 6; false (mesh unchanged)
  // when every triangulation would duplicate an edge or a triangle.
  bool RemoveVertex(int32_t v, const std::vector<int32_t>& ring) {
    const int k = static_cast<int>(ring.size());
    std::array<int, 6> valence{};
    for (int i = 0; i < k; ++i) valence[static_cast<size_t>(i)] = Valence(ring[static_cast<size_t>(i)]) - 1;
    const PolygonTriangulation* best = nullptr;
    int best_cost = 0;
    for (const PolygonTriangulation& tr : TriangulationsOf(k)) {
      std::array<int, 6> val = valence;
      bool ok = true;
      for (const auto& t : tr) {
        for (int e = 0; e < 3 && ok; ++e) {
          const int a = t[static_cast<size_t>(e)], b = t[static_cast<size_t>((e + 1) % 3)];
          const int lo = std::min(a, b), hi = std::max(a, b);
          if (hi - lo == 1 || (lo == 0 && hi == k - 1)) continue;  // a ring edge
          // A diagonal appears in two triangles of the triangulation: count it once.
          if (a < b) continue;
          if (HasEdge(ring[static_cast<size_t>(lo)], ring[static_cast<size_t>(hi)])) ok = false;
          ++val[static_cast<size_t>(lo)];
          ++val[static_cast<size_t>(hi)];
        }
      }
      if (ok && k == 3) ok = !HasTriangle(ring[0], ring[1], ring[2]);
      if (!ok) continue;
      int cost = 0;
      for (int i = 0; i < k; ++i) cost += (val[static_cast<size_t>(i)] - 6) * (val[static_cast<size_t>(i)] - 6);
      if (best == nullptr || cost < best_cost) best = &tr, best_cost = cost;
    }
    if (best == nullptr) return false;
    for (int32_t t : std::vector<int32_t>(incident_[static_cast<size_t>(v)])) RemoveTriangle(t);
    for (const auto& t : *best)
      AddTriangle({ring[static_cast<size_t>(t[0])], ring[static_cast<size_t>(t[1])], ring[static_cast<size_t>(t[2])]});
    return true;
  }

  TriangleMatrix Triangles() const {
    std::vector<int32_t> alive;
    for (size_t t = 0; t < tris_.size(); ++t)
      if (alive_[t]) alive.push_back(static_cast<int32_t>(t));
    TriangleMatrix out(static_cast<Eigen::Index>(alive.size()), 3);
    for (size_t i = 0; i < alive.size(); ++i)
      for (int c = 0; c < 3; ++c)
        out(static_cast<Eigen::Index>(i), c) = tris_[static_cast<size_t>(alive[i])][static_cast<size_t>(c)];
    return out;
  }

 private:
  void AddTriangle(const Tri& t) {
    const int32_t id = static_cast<int32_t>(tris_.size());
    tris_.push_back(t);
    alive_.push_back(1);
    for (int c = 0; c < 3; ++c) {
      std::vector<int32_t>& inc = incident_[static_cast<size_t>(t[static_cast<size_t>(c)])];
      // A degenerate triangle is listed once per distinct vertex.
      if (inc.empty() || inc.back() != id) inc.push_back(id);
    }
  }
  void RemoveTriangle(int32_t id) {
    alive_[static_cast<size_t>(id)] = 0;
    for (int32_t x : tris_[static_cast<size_t>(id)]) {
      std::vector<int32_t>& inc = incident_[static_cast<size_t>(x)];
      inc.erase(std::remove(inc.begin(), inc.end(), id), inc.end());
    }
  }

  std::vector<Tri> tris_;
  std::vector<uint8_t> alive_;
  std::vector<std::vector<int32_t>> incident_;     // alive triangles of each vertex
  std::vector<std::pair<int32_t, int32_t>> next_;  // scratch of ClosedRing
  std::vector<int32_t> scratch_;                   // scratch of Valence
};

// The base layer: breadth-first order over the base mesh, ring = neighbours
// visited earlier (ld_layers.h).
LdLayer BaseLayer(const CsrAdjacency& adj, const std::vector<int>& layer_of_vertex) {
  const int n = static_cast<int>(layer_of_vertex.size());
  std::vector<int32_t> position(static_cast<size_t>(n), -1);
  LdLayer base;
  std::vector<int32_t> order;
  for (int start = 0; start < n; ++start) {
    if (layer_of_vertex[static_cast<size_t>(start)] != 0 || position[static_cast<size_t>(start)] >= 0) continue;
    size_t head = order.size();
    position[static_cast<size_t>(start)] = static_cast<int32_t>(order.size());
    order.push_back(start);
    while (head < order.size()) {
      const int32_t u = order[head++];
      for (int32_t w : adj.of(u))
        if (position[static_cast<size_t>(w)] < 0) {
          position[static_cast<size_t>(w)] = static_cast<int32_t>(order.size());
          order.push_back(w);
        }
    }
  }
  for (int32_t u : order) {
    std::vector<int32_t> earlier;
    for (int32_t w : adj.of(u))
      if (position[static_cast<size_t>(w)] < position[static_cast<size_t>(u)]) earlier.push_back(w);
    std::sort(earlier.begin(), earlier.end(), [&](int32_t a, int32_t b) {
      return position[static_cast<size_t>(a)] < position[static_cast<size_t>(b)];
    });
    base.vertices.push_back(u);
    base.ring.insert(base.ring.end(), earlier.begin(), earlier.end());
    base.ring_offsets.push_back(static_cast<int32_t>(base.ring.size()));
  }
  return base;
}

}  // namespace

StatusOr<LdLayers> BuildLdLayers(const TriangleMatrix& triangles, int num_vertices, int max_layers) {
  if (num_vertices < 1) return InvalidArgumentError("ld layers: num_vertices must be >= 1");
  if (max_layers < 1 || max_layers > kMaxLdLayers)
    return InvalidArgumentError("ld layers: max_layers " + std::to_string(max_layers) + " outside [1, " +
                                std::to_string(kMaxLdLayers) + "]");
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      if (triangles(t, c) < 0 || triangles(t, c) >= num_vertices)
        return InvalidArgumentError("ld layers: triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(triangles(t, c)) + " outside [0, " + std::to_string(num_vertices) +
                                    ")");
  DecimationMesh mesh(triangles, num_vertices);
  std::vector<int> round_of_vertex(static_cast<size_t>(num_vertices), 0);
  std::vector<LdLayer> rounds;  // finest first
  std::vector<TriangleMatrix> meshes_after;
  std::vector<int32_t> ring;
  for (int round = 1; round < max_layers; ++round) {
    std::vector<uint8_t> blocked(static_cast<size_t>(num_vertices), 0);
    LdLayer layer;
    for (int v = 0; v < num_vertices; ++v) {
      if (blocked[static_cast<size_t>(v)] || round_of_vertex[static_cast<size_t>(v)] != 0) continue;
      // Valence above 6 is left for later rounds: its hole would need a
      // triangulation far from valence 6, and the patch would block many neighbours.
      if (!mesh.ClosedRing(v, &ring) || ring.size() > 6) continue;
      if (!mesh.RemoveVertex(v, ring)) continue;
      round_of_vertex[static_cast<size_t>(v)] = round;
      for (int32_t u : ring) blocked[static_cast<size_t>(u)] = 1;
      layer.vertices.push_back(v);
      layer.ring.insert(layer.ring.end(), ring.begin(), ring.end());
      layer.ring_offsets.push_back(static_cast<int32_t>(layer.ring.size()));
    }
    if (layer.vertices.empty()) break;  // nothing removable: fewer layers than asked
    rounds.push_back(std::move(layer));
    meshes_after.push_back(mesh.Triangles());
  }
  LdLayers out;
  const int removed = static_cast<int>(rounds.size());
  out.num_layers = removed + 1;
  out.layer_of_vertex.resize(static_cast<size_t>(num_vertices));
  for (int v = 0; v < num_vertices; ++v) {
    const int r = round_of_vertex[static_cast<size_t>(v)];
    out.layer_of_vertex[static_cast<size_t>(v)] = r == 0 ? 0 : removed - r + 1;
  }
  const TriangleMatrix base_mesh = meshes_after.empty() ? triangles : meshes_after.back();
  ASSIGN_OR_RETURN(const CsrAdjacency adj, BuildVertexAdjacency(base_mesh, num_vertices));
  out.layers.push_back(BaseLayer(adj, out.layer_of_vertex));
  for (int l = 1; l <= removed; ++l) out.layers.push_back(std::move(rounds[static_cast<size_t>(removed - l)]));
  for (int k = 0; k < removed; ++k)
    out.coarse_meshes.push_back(std::move(meshes_after[static_cast<size_t>(removed - 1 - k)]));
  return out;
}

}  // namespace famc
