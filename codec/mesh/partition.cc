#include "codec/mesh/partition.h"

#include <algorithm>

namespace famc {

Status Partition::Validate(const std::string& what) const {
  if (num_clusters < 1) {
    return InvalidArgumentError(what + ": partition has " + std::to_string(num_clusters) + " clusters, needs >= 1");
  }
  std::vector<int> count(static_cast<size_t>(num_clusters), 0);
  for (int v = 0; v < num_vertices(); ++v) {
    const int32_t k = cluster_of_vertex[v];
    if (k < 0 || k >= num_clusters) {
      return InvalidArgumentError(what + ": vertex " + std::to_string(v) + ": cluster " + std::to_string(k) +
                                  " out of range [0, " + std::to_string(num_clusters) + ")");
    }
    ++count[k];
  }
  for (int k = 0; k < num_clusters; ++k) {
    if (count[k] == 0) {
      return InvalidArgumentError(what + ": cluster " + std::to_string(k) + " has no vertex");
    }
  }
  return Status::Ok();
}

// First-occurrence order makes the ids a function of the grouping alone, so
// two partitions that group alike compare equal element by element.
StatusOr<Partition> MakePartition(const std::vector<int32_t>& labels) {
  if (labels.empty()) return InvalidArgumentError("partition: no vertices");
  Partition p;
  p.cluster_of_vertex.resize(labels.size());
  std::vector<int32_t> map;
  for (size_t v = 0; v < labels.size(); ++v) {
    const int32_t l = labels[v];
    if (l < 0) {
      return InvalidArgumentError("partition: vertex " + std::to_string(v) + ": negative label " + std::to_string(l));
    }
    if (static_cast<size_t>(l) >= map.size()) map.resize(static_cast<size_t>(l) + 1, -1);
    if (map[l] < 0) map[l] = p.num_clusters++;
    p.cluster_of_vertex[v] = map[l];
  }
  return p;
}

StatusOr<CsrAdjacency> BuildClusterAdjacency(const Partition& partition, const CsrAdjacency& vertex_adjacency) {
  if (vertex_adjacency.size() != partition.num_vertices()) {
    return InvalidArgumentError("cluster adjacency: adjacency of " + std::to_string(vertex_adjacency.size()) +
                                " vertices, partition of " + std::to_string(partition.num_vertices()));
  }
  RETURN_IF_ERROR(partition.Validate("cluster adjacency"));
  const int k_count = partition.num_clusters;
  std::vector<std::vector<int32_t>> rows(static_cast<size_t>(k_count));
  for (int v = 0; v < partition.num_vertices(); ++v) {
    const int32_t a = partition.cluster_of_vertex[v];
    for (int32_t u : vertex_adjacency.of(v)) {
      const int32_t b = partition.cluster_of_vertex[u];
      if (a != b) rows[a].push_back(b);
    }
  }
  CsrAdjacency adj;
  adj.offsets.assign(static_cast<size_t>(k_count) + 1, 0);
  for (int k = 0; k < k_count; ++k) {
    std::sort(rows[k].begin(), rows[k].end());
    rows[k].erase(std::unique(rows[k].begin(), rows[k].end()), rows[k].end());
    adj.neighbours.insert(adj.neighbours.end(), rows[k].begin(), rows[k].end());
    adj.offsets[k + 1] = static_cast<int32_t>(adj.neighbours.size());
  }
  return adj;
}

}  // namespace famc
