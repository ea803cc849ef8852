// Motion segmentation (DESIGN.md §4.2; paper §2 and its ref. [10]): a
// partition of the vertices into K clusters whose motion is each well
// described by one affine transform per frame (paper eq. 2).
//
// Algorithm (greedy hierarchical merging, our reconstruction):
//   1. Every vertex starts as its own cluster. Each cluster keeps the
//      normal-equation accumulators of affine_fit.h: S = sum h h^T (4x4), the
//      per-frame moments M_t = sum x_t h^T (F x 3x4; not stored for a single
//      vertex, where it is x_t h^T), G = sum_t M_t^T M_t (4x4) and sum |x_t|^2,
//      so its regularised fit error is E = sum |x_t|^2 - tr(S^-1 G) and the
//      error of a union needs only the cross term sum_t M_a,t^T M_b,t: O(F).
//   2. Candidate pairs are clusters adjacent on the mesh (vertex adjacency).
//      A priority queue holds the merge cost E(a u b) - E(a) - E(b) of every
//      candidate pair; the cheapest is merged, the costs of the merged
//      cluster's neighbours are recomputed, stale entries are skipped (lazy
//      invalidation by per-cluster version numbers). Ties go to the smaller
//      (a, b) ids, so the result is deterministic. A merged cluster with more
//      than eager_degree neighbours does not recompute them: each of its
//      pairs keeps its entry at the old cost and is costed again when that
//      entry reaches the top (lazy greedy). Recomputing them all is what
//      grows faster than V·F: on the twice-subdivided Chicken (46k vertices,
//      clusters of ~1,000 neighbours absorbing them one by one) it took 196 s
//      against 0.44 s for Chicken. Every real sequence here stays below the
//      default 512 neighbours (whole Chicken 155, its first 30 frames more
//      than 192, Dance 143) or ends in the same partition (Horse gallop,
//      853), so their streams are unchanged.
//   3. Stop at target_clusters, or (target_clusters = 0) before the merge that
//      would push the global RMSE sqrt(sum_k E_k / (V F)) / diag0 above
//      global_rmse.
//   4. Components of the mesh that are not connected (Chicken has 41): with
//      link_components (default) every vertex also gets its nearest frame-0
//      vertex in another component as a candidate, so merges across
//      components compete by cost with the others and rigidly co-moving
//      pieces end up together; a component that moves on its own keeps its
//      own cluster as long as that is cheaper. Without it, components are
//      merged only when no candidate is left and more than K clusters remain
//      (target mode; the nearest clusters by frame-0 barycenter become
//      candidates), and never in the threshold mode. Every vertex always ends
//      in exactly one cluster.
//   5. Boundary refinement (refine_iterations passes): every vertex moves to
//      the cluster, among its own and its mesh neighbours' clusters, whose
//      per-frame transforms predict it with the least error. Tiny clusters fit
//      anything, so early merges can glue vertices of two parts into a
//      cluster that straddles their boundary; therefore the target mode first
//      merges to overshoot x K clusters, refines with clusters allowed to
//      dissolve, merges on to K from the refined clusters, and refines again
//      (now a move that would empty a cluster is dropped). The threshold mode
//      does the same with the threshold as both stopping rules.
//   6. Cluster ids are renumbered 0..K-1 in order of their first vertex.
//
// The fit error is measured on frames with the per-frame barycenter removed
// (an affine fit is invariant to that; it only helps the numerics), over all
// F frames including frame 0.
//
// Parallel parts (initial costs, the neighbours' costs after a merge,
// accumulators, refinement) write per-item results combined in a fixed order,
// so the partition is identical for any OpenMP thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/mesh/animation.h"
#include "codec/mesh/partition.h"

namespace famc {

struct SegmentationOptions {
  // Stop when this many clusters remain (count, >= 1); 0 = stop by global_rmse.
  int target_clusters = 0;
  // Threshold mode: the largest global affine-fit RMSE allowed, as a fraction
  // of frame 0's bounding-box diagonal (dimensionless, > 0; the reference
  // software's example value of `globalRMSE` is 0.0025).
  double global_rmse = 0.0025;
  // Ridge of the 4x4 solves, fraction of diag0^2 (see affine_fit.h; (0, 1)).
  double ridge = 1e-6;
  // Passes of boundary refinement after merging (count, 0..100; 0 = none).
  int refine_iterations = 2;
  // Link disconnected mesh components from the start: every vertex also gets
  // its nearest frame-0 vertex in another component as a merge candidate, so
  // merges across components compete by cost (true), or happen only when the
  // target count cannot be reached otherwise (false; see step 4).
  bool link_components = true;
  // Fallback across components: nearest clusters added as candidates per
  // cluster when no candidate pair is left (count, 1..64).
  int cross_component_candidates = 4;
  // A merge whose cluster has at most this many candidate neighbours queues
  // every pair at its new cost (the exact greedy order); above it, the
  // pairs keep their old entries and are costed again only when one comes
  // to the top of the queue (step 2; count, >= 1).
  int eager_degree = 512;
  // Target mode with refinement: merge first to overshoot x target_clusters,
  // refine (clusters may dissolve), then merge on to the target (factor, 1..8).
  double overshoot = 2.0;
  Status Validate() const;
};

// Segments `animation` (F >= 1, V >= 1; triangles give the adjacency; none is
// allowed only with target_clusters > 0). Target K larger than V -> V clusters.
StatusOr<Partition> SegmentMotion(const Animation& animation, const SegmentationOptions& options);
// The same with a vertex adjacency the caller already has (size V).
StatusOr<Partition> SegmentMotion(const Animation& animation, const CsrAdjacency& vertex_adjacency,
                                  const SegmentationOptions& options);
// The same partition, holding one copy of the positions instead of two
// (the encoder's peak memory): the animation's own are freed while the
// segmentation runs on its vertex-major copy, and put back (the same
// doubles) before it returns, error or not.
StatusOr<Partition> SegmentMotionInPlace(Animation* animation, const CsrAdjacency& vertex_adjacency,
                                         const SegmentationOptions& options);

// The global affine-fit RMSE of a partition, relative to diag0 (the quantity
// global_rmse bounds), with the same ridge. For tests and reports.
StatusOr<double> PartitionFitRmse(const Animation& animation, const Partition& partition, double ridge = 1e-6);

}  // namespace famc
