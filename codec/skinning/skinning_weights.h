// Skinning weights (paper eq. 1; DESIGN.md §4.4) and their quantization.
//
// For vertex v of cluster k the candidate clusters are k itself and the
// clusters adjacent to k on the mesh (BuildClusterAdjacency). The weights are
// the unconstrained least-squares solution over all F frames of
//   chi_t^v  ~  sum_j w_j A_t^j chi_1^v          (3F equations, |J| unknowns)
// computed from the transforms the DECODER will have (closed loop) and from
// the frame-0 positions the decoder will have. A tiny Tikhonov term pulls w
// towards the hard assignment (w_k = 1, others 0) so that nearly identical
// candidate transforms cannot produce huge opposite weights.
//
// Pruning *(ref: ratioWeights)*: gain_v = error with weight 1 on k minus
// error with the blended weights (>= 0). A vertex is blended only if
// gain_v > ratio_weights * max_v gain_v; every other vertex keeps the single
// entry (k, 1.0). So the stream needs one flag per vertex plus the weights of
// blended vertices; the candidate list follows from partition and cluster
// adjacency (MakeWeightLayout), identically on both sides.
//
// Quantization: the weights of blended vertices are quantized uniformly to
// `bits` (default 16) over their range [min, max]; min and max are rounded
// outwards to float32 values so a coder can store them in 4 bytes each and the
// decoder's dequantized weights are bit-identical to the encoder's.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/mesh/animation.h"
#include "codec/mesh/partition.h"
#include "codec/skinning/affine_motion.h"

namespace famc {

struct SkinningWeightOptions {
  // Pruning ratio (dimensionless, [0, 1]): blend only vertices whose gain
  // exceeds this fraction of the largest gain (the reference's ratioWeights).
  double ratio_weights = 0.05;
  // Tikhonov weight towards the hard assignment, as a fraction of the mean
  // diagonal of the vertex's normal matrix (dimensionless, [0, 1)).
  double weight_ridge = 1e-8;
  Status Validate() const;
};

// Sparse weights, CSR over vertices: vertex v's entries are
// [offsets[v], offsets[v+1]); the first entry is always v's own cluster, the
// others (blended vertices only) its cluster's neighbours in ascending order.
struct SkinningWeights {
  std::vector<int32_t> offsets;   // V + 1
  std::vector<int32_t> clusters;  // offsets[V]
  std::vector<double> weights;    // offsets[V]

  int num_vertices() const { return offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1; }
  int count(int v) const { return offsets[v + 1] - offsets[v]; }
  bool blended(int v) const { return count(v) > 1; }
  std::span<const int32_t> clusters_of(int v) const {
    return {clusters.data() + offsets[v], static_cast<size_t>(count(v))};
  }
  std::span<const double> weights_of(int v) const {
    return {weights.data() + offsets[v], static_cast<size_t>(count(v))};
  }
  // Shapes consistent, every vertex >= 1 entry, clusters in [0, K), weights finite.
  Status Validate(const std::string& what, int num_clusters) const;
};

// Weight 1 on each vertex's own cluster (no blending).
SkinningWeights HardAssignmentWeights(const Partition& partition);

// The layout both sides derive: vertex v with blended[v] != 0 gets its own
// cluster and the cluster's neighbours (weights 0, to be filled), others the
// single entry (own, 1.0). blended has V entries.
StatusOr<SkinningWeights> MakeWeightLayout(const Partition& partition, const CsrAdjacency& cluster_adjacency,
                                           const std::vector<uint8_t>& blended);

// Solves the weights (see the header comment). frame0: V x 3 reference
// positions as the decoder has them; target: the F frames to predict (the
// input animation, global motion removed if the caller predicts without it);
// motion: the decoded transforms (K x F). Parallel over vertices,
// deterministic. Cost O(V F J^2), J = candidates per vertex.
StatusOr<SkinningWeights> ComputeSkinningWeights(ConstVertexPositionsRef frame0, const Animation& target,
                                                 const Partition& partition, const CsrAdjacency& cluster_adjacency,
                                                 const AffineMotion& motion, const SkinningWeightOptions& options = {});

// Quantized weights of the blended vertices, in CSR order of their entries.
struct QuantizedWeights {
  int bits = 16;                // bits per weight, [1, 31]
  double min_weight = 0.0;      // range low end (a float32 value)
  double max_weight = 0.0;      // range high end (a float32 value), >= min_weight
  std::vector<uint32_t> codes;  // each < 2^bits

  // Width of one step: (max - min) / (2^bits - 1); 0 for an empty range.
  double step() const;
  double Dequantize(uint32_t code) const { return min_weight + code * step(); }
  Status Validate(const std::string& what) const;
};

// Quantizes every weight of the blended vertices (single-entry vertices keep
// 1.0 exactly and have no code). bits in [1, 31].
StatusOr<QuantizedWeights> QuantizeWeights(const SkinningWeights& weights, int bits = 16);
// Fills the blended vertices' weights of `layout` from the codes (as many
// codes as blended entries, else an error).
StatusOr<SkinningWeights> DequantizeWeights(const SkinningWeights& layout, const QuantizedWeights& quantized);

}  // namespace famc
