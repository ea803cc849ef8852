#include "codec/mesh/adjacency.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>

namespace famc {
namespace {

Status CheckTriangles(const TriangleMatrix& triangles, int num_vertices) {
  if (num_vertices <= 0) {
    return InvalidArgumentError("adjacency: num_vertices " + std::to_string(num_vertices) + " must be > 0");
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t v = triangles(t, c);
      if (v < 0 || v >= num_vertices) {
        return InvalidArgumentError("adjacency: triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                                    " out of range [0, " + std::to_string(num_vertices) + ")");
      }
    }
  }
  return Status::Ok();
}

// CSR from a list of directed pairs (i, j), i != j: counting sort by i, then
// sort and deduplicate each row.
CsrAdjacency FromPairs(const std::vector<std::pair<int32_t, int32_t>>& pairs, int n) {
  CsrAdjacency adj;
  adj.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& [i, j] : pairs) ++adj.offsets[static_cast<size_t>(i) + 1];
  for (int i = 0; i < n; ++i) adj.offsets[i + 1] += adj.offsets[i];
  std::vector<int32_t> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  std::vector<int32_t> raw(pairs.size());
  for (const auto& [i, j] : pairs) raw[static_cast<size_t>(fill[i]++)] = j;
  // Compact in place: row i's unique entries start at the new offset.
  adj.neighbours.clear();
  adj.neighbours.reserve(raw.size());
  int32_t begin = 0;
  for (int i = 0; i < n; ++i) {
    const int32_t end = adj.offsets[i + 1];
    std::sort(raw.begin() + begin, raw.begin() + end);
    const auto last = std::unique(raw.begin() + begin, raw.begin() + end);
    adj.offsets[i] = static_cast<int32_t>(adj.neighbours.size());
    adj.neighbours.insert(adj.neighbours.end(), raw.begin() + begin, last);
    begin = end;
  }
  adj.offsets[n] = static_cast<int32_t>(adj.neighbours.size());
  return adj;
}

}  // namespace

StatusOr<CsrAdjacency> BuildVertexAdjacency(const TriangleMatrix& triangles, int num_vertices) {
  RETURN_IF_ERROR(CheckTriangles(triangles, num_vertices));
  std::vector<std::pair<int32_t, int32_t>> pairs;
  // Each edge is emitted in both directions so rows need no symmetrization.
  pairs.reserve(static_cast<size_t>(triangles.rows()) * 6);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t a = triangles(t, c), b = triangles(t, (c + 1) % 3);
      if (a == b) continue;
      pairs.emplace_back(a, b);
      pairs.emplace_back(b, a);
    }
  }
  return FromPairs(pairs, num_vertices);
}

// Sorting the 3T edge records groups the triangles of each edge, which avoids
// a hash map and gives a deterministic order.
StatusOr<CsrAdjacency> BuildTriangleAdjacency(const TriangleMatrix& triangles, int num_vertices) {
  RETURN_IF_ERROR(CheckTriangles(triangles, num_vertices));
  struct Edge {
    int32_t lo, hi, tri;
  };
  std::vector<Edge> edges;
  edges.reserve(static_cast<size_t>(triangles.rows()) * 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t a = triangles(t, c), b = triangles(t, (c + 1) % 3);
      if (a == b) continue;
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int32_t>(t)});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return std::tie(x.lo, x.hi, x.tri) < std::tie(y.lo, y.hi, y.tri); });
  std::vector<std::pair<int32_t, int32_t>> pairs;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    // Every pair of distinct triangles on this edge (k is 2 on a manifold).
    for (size_t a = i; a < j; ++a) {
      for (size_t b = a + 1; b < j; ++b) {
        if (edges[a].tri == edges[b].tri) continue;
        pairs.emplace_back(edges[a].tri, edges[b].tri);
        pairs.emplace_back(edges[b].tri, edges[a].tri);
      }
    }
    i = j;
  }
  return FromPairs(pairs, static_cast<int>(triangles.rows()));
}

}  // namespace famc
