// A motion partition (DESIGN.md §4.2): one cluster id per vertex. The
// segmentation (codec/segmentation) makes one, the motion side information
// codes it, the skinning and the pca residual coder read it; its file format
// is codec/io/partition_file.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"

namespace famc {

// A cluster id per vertex. Invariant (Validate): num_clusters >= 1, every id
// in [0, num_clusters), every cluster has at least one vertex.
struct Partition {
  int num_clusters = 0;
  std::vector<int32_t> cluster_of_vertex;  // V entries

  int num_vertices() const { return static_cast<int>(cluster_of_vertex.size()); }
  // `what` names the partition in the message (a file, "segmentation").
  Status Validate(const std::string& what) const;
};

// Partition from arbitrary non-negative labels: ids renumbered compactly
// 0..K-1 in order of first occurrence (vertex order). Fails on an empty list
// or a negative label (naming the vertex).
StatusOr<Partition> MakePartition(const std::vector<int32_t>& labels);

// Cluster adjacency: clusters a != b are neighbours iff some mesh edge joins
// a vertex of a and a vertex of b. CSR over K clusters (adjacency.h layout).
// Fails if the sizes of partition and adjacency differ.
StatusOr<CsrAdjacency> BuildClusterAdjacency(const Partition& partition, const CsrAdjacency& vertex_adjacency);

}  // namespace famc
