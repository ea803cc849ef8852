#include "codec/segmentation/motion_segmentation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <omp.h>

#include "codec/core/memory.h"
#include "codec/segmentation/affine_fit.h"
#include "codec/segmentation/component_links.h"
#include "codec/segmentation/transpose.h"

namespace famc {

Status SegmentationOptions::Validate() const {
  if (target_clusters < 0) {
    return InvalidArgumentError("segmentation: target_clusters " + std::to_string(target_clusters) +
                                " must be >= 0 (0 = use global_rmse)");
  }
  if (target_clusters == 0 && !(global_rmse > 0.0 && std::isfinite(global_rmse))) {
    return InvalidArgumentError("segmentation: global_rmse " + std::to_string(global_rmse) +
                                " must be > 0 (fraction of the frame-0 diagonal)");
  }
  RETURN_IF_ERROR(AffineFitOptions{ridge}.Validate().WithPrefix("segmentation"));
  if (refine_iterations < 0 || refine_iterations > 100) {
    return InvalidArgumentError("segmentation: refine_iterations " + std::to_string(refine_iterations) +
                                " must be in [0, 100]");
  }
  if (cross_component_candidates < 1 || cross_component_candidates > 64) {
    return InvalidArgumentError("segmentation: cross_component_candidates " +
                                std::to_string(cross_component_candidates) + " must be in [1, 64]");
  }
  if (eager_degree < 1) {
    return InvalidArgumentError("segmentation: eager_degree " + std::to_string(eager_degree) + " must be >= 1");
  }
  if (!(overshoot >= 1.0 && overshoot <= 8.0)) {
    return InvalidArgumentError("segmentation: overshoot " + std::to_string(overshoot) + " must be in [1, 8]");
  }
  return Status::Ok();
}

// Measured on the real residuals (no ridge term), so it is the error a coder
// would actually see from hard-assigned affine prediction.
StatusOr<double> PartitionFitRmse(const Animation& animation, const Partition& partition, double ridge) {
  RETURN_IF_ERROR(partition.Validate("fit rmse"));
  const AffineFitOptions fit{ridge};
  RETURN_IF_ERROR(fit.Validate());
  const double diag0 = animation.Diagonal0();
  ASSIGN_OR_RETURN(auto transforms, FitClusterTransforms(animation, partition.cluster_of_vertex, partition.num_clusters,
                                                         RidgeLambda(fit, diag0)));
  const int num_frames = animation.num_frames();
  const int num_vertices = animation.num_vertices();
  std::vector<double> per_frame(static_cast<size_t>(num_frames), 0.0);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < num_frames; ++t) {
    double sum = 0.0;
    for (int v = 0; v < num_vertices; ++v) {
      const Affine3x4& a = transforms[static_cast<size_t>(partition.cluster_of_vertex[v]) * num_frames + t];
      const Eigen::Vector3d p = a.leftCols<3>() * animation.vertex(0, v) + a.col(3);
      sum += (p - animation.vertex(t, v)).squaredNorm();
    }
    per_frame[t] = sum;
  }
  const double total = std::accumulate(per_frame.begin(), per_frame.end(), 0.0);
  const double rmse = std::sqrt(total / (static_cast<double>(num_vertices) * num_frames));
  return diag0 > 0.0 ? rmse / diag0 : rmse;
}

namespace {

// The trajectories, vertex-major: vertex v's frames are 3F contiguous
// doubles, so the cross terms of single vertices stream through memory.
// Held as they are (not centred), with the frames' barycenters beside them:
// the merging centres each value as it reads it (x - c, the same doubles a
// centred copy would hold), and the refinement reads them as they are, so
// this one copy serves the whole segmentation (SegmentMotionInPlace frees
// the animation's own while it runs).
struct Trajectories {
  int num_vertices = 0;
  int num_frames = 0;
  PositionMatrix x;                     // V x 3F (row v: vertex v's frames), as in the animation
  std::vector<double> c;                // F x 3: frame t's barycenter (FrameCentres), at [3t + r]
  std::vector<Eigen::Vector3d> centre;  // the same, as FitClusterTransformsVertexMajor takes them
  std::vector<double> h;                // V x 4: centred frame-0 position, 1
  double diag0 = 0;                     // the animation's Diagonal0
  const double* of(int v) const { return x.data() + static_cast<size_t>(v) * num_frames * 3; }
  const double* hom(int v) const { return h.data() + static_cast<size_t>(v) * 4; }
};

// h of every vertex: its centred frame-0 position, 1.
void SetHomogeneous(Trajectories* tr) {
  tr->h.resize(static_cast<size_t>(tr->num_vertices) * 4);
  for (int v = 0; v < tr->num_vertices; ++v) {
    const double* p = tr->of(v);
    for (int r = 0; r < 3; ++r) tr->h[4 * static_cast<size_t>(v) + r] = p[r] - tr->c[r];
    tr->h[4 * static_cast<size_t>(v) + 3] = 1.0;
  }
}

// Everything but the positions and h: sizes, diag0 and the barycenters.
Trajectories FrameFigures(const Animation& animation) {
  Trajectories tr;
  tr.num_vertices = animation.num_vertices();
  tr.num_frames = animation.num_frames();
  tr.diag0 = animation.Diagonal0();
  tr.centre = FrameCentres(animation);
  tr.c.resize(static_cast<size_t>(tr.num_frames) * 3);
  for (int t = 0; t < tr.num_frames; ++t)
    for (int r = 0; r < 3; ++r) tr.c[3 * static_cast<size_t>(t) + r] = tr.centre[t][r];
  return tr;
}

Trajectories MakeTrajectories(const Animation& animation) {
  Trajectories tr = FrameFigures(animation);
  const int nv = tr.num_vertices, nf = tr.num_frames;
  tr.x.resize(nv, 3 * static_cast<Eigen::Index>(nf));
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) {
    double* out = tr.x.data() + static_cast<size_t>(v) * nf * 3;
    for (int t = 0; t < nf; ++t) {
      const auto p = animation.vertex(t, v);
      for (int r = 0; r < 3; ++r) out[3 * t + r] = p[r];
    }
  }
  SetHomogeneous(&tr);
  return tr;
}

// The same from the animation's own positions, which it takes (transposed
// in place: one copy of the positions is ever held); PutBack returns them.
Trajectories TakeTrajectories(Animation* animation) {
  Trajectories tr = FrameFigures(*animation);
  tr.x = std::move(animation->mutable_positions());
  TransposeVectorsInPlace(tr.x.data(), tr.num_frames, tr.num_vertices);
  tr.x.resize(tr.num_vertices, 3 * static_cast<Eigen::Index>(tr.num_frames));  // the same storage, read vertex-major
  SetHomogeneous(&tr);
  return tr;
}

// The positions back into the animation TakeTrajectories took them from.
void PutBack(Trajectories* tr, Animation* animation) {
  TransposeVectorsInPlace(tr->x.data(), tr->num_vertices, tr->num_frames);
  tr->x.resize(tr->num_frames, 3 * static_cast<Eigen::Index>(tr->num_vertices));
  animation->mutable_positions() = std::move(tr->x);
}

// Two doubles (GCC's and Clang's vector extension): lane-wise the same IEEE
// operations as scalar code, so sums kept in pairs give the scalar sums' bits
// while the compiler keeps them in registers.
typedef double DoublePair __attribute__((vector_size(16)));

// A live or merged-away cluster. Single vertices keep no moments: with V
// clusters of F x 12 doubles each, Chicken would need 116 MB up front. Nor
// does a pair of single vertices merged with each other (a "lazy pair"):
// its moments are formed again where they are read (Merger::Moments), with
// the operations that would have stored them, so the same doubles. Most
// clusters early in the merging are such pairs: on Chicken's first 200
// frames refined four times (727k vertices) the stored moments peaked at
// 1.59 GB, 11 bytes per position, before.
struct Cluster {
  int32_t count = 1;
  int32_t vertex = -1;  // the vertex while count == 1; a lazy pair's first vertex
  int32_t second = -1;  // a lazy pair's second vertex (the one merged into the first), else -1
  uint32_t version = 0;
  // When it last changed (Merger's merge count, 0 = never) and whether that
  // merge queued all of its pairs (see MergeBest).
  int64_t stamp = 0;
  bool queued = true;
  bool alive = true;
  double sum_sq = 0.0;                          // sum over members and frames of |x|^2
  double error = 0.0;                           // regularised fit error E
  Eigen::Matrix4d s = Eigen::Matrix4d::Zero();  // sum h h^T
  Eigen::Matrix4d g = Eigen::Matrix4d::Zero();  // sum_t M_t^T M_t
  std::vector<double> m;                        // F x 12 (3x4 row-major); empty while count == 1 or a lazy pair
  std::vector<int32_t> neighbours;              // sorted candidate clusters
};

struct Candidate {
  double cost;
  int32_t a, b;  // a < b
  uint32_t va, vb;
};
// Min-heap order on (cost, a, b): the deterministic tie-break. The versions
// make an entry stale as soon as either cluster changed (lazy invalidation:
// cheaper than a decrease-key heap and just as exact).
struct CandidateAfter {
  bool operator()(const Candidate& x, const Candidate& y) const {
    if (x.cost != y.cost) return x.cost > y.cost;
    if (x.a != y.a) return x.a > y.a;
    return x.b > y.b;
  }
};

class Merger;

// A second thread that takes a share of the pair costs each merge queues
// (Merger::QueuePairs), so that the merging, whose order is sequential,
// spends two cores on its O(F) work. Each cost is computed as it would be
// alone and stored at its pair's index, and the pairs are pushed in their
// order, so the merges do not depend on it.
//
// The calling thread never waits for the helper to start: both claim chunks
// of pairs from one counter, and the caller waits only for chunks the
// helper has claimed. So a descheduled helper (a loaded machine) costs at
// most the chunk it holds. Between batches the helper spins a while (the
// next merge is microseconds away), then sleeps until woken.
class PairCostHelper {
 public:
  explicit PairCostHelper(const Merger* merger) : merger_(merger), thread_([this] { Serve(); }) {}
  PairCostHelper(const PairCostHelper&) = delete;
  PairCostHelper& operator=(const PairCostHelper&) = delete;
  ~PairCostHelper() {
    {
      std::lock_guard<std::mutex> guard(lock_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

  // cost[i] = MergeCost(pairs[i]) for every i, on both threads.
  void Cost(const std::vector<std::pair<int32_t, int32_t>>& pairs, double* cost);

 private:
  static constexpr int kChunk = 8;  // pairs per claim
  static constexpr int kSpins = 1 << 14;

  void Serve();
  // Claims and costs chunks of batch `id` until none is left or another
  // batch has begun. Returns the exception one of them threw, if any (the
  // helper also leaves it in error_).
  std::exception_ptr Work(uint32_t id, const std::vector<std::pair<int32_t, int32_t>>* pairs, int n, double* cost,
                          int chunks, bool helper);

  const Merger* merger_;
  std::mutex lock_;
  std::condition_variable wake_;
  // The batch (guarded by lock_): published with `next_`'s batch id.
  const std::vector<std::pair<int32_t, int32_t>>* pairs_ = nullptr;
  double* cost_ = nullptr;
  int size_ = 0, chunks_ = 0;
  uint32_t batch_ = 0;
  bool sleeping_ = false, stop_ = false;
  // (batch id << 32) | next chunk to claim.
  std::atomic<uint64_t> next_{0};
  std::atomic<int> done_{0};  // chunks of the current batch costed
  std::exception_ptr error_;  // the helper's failure in the current batch (guarded by lock_)
  std::thread thread_;
};

class Merger {
  friend class PairCostHelper;  // CostPairs

 public:
  // Clusters from labels in [0, num_clusters) (every cluster non-empty); a
  // single-vertex cluster keeps the rank-1 shortcut (no stored moments).
  Merger(const Trajectories& tr, double lambda, const std::vector<int32_t>& labels, int num_clusters, int eager_degree)
      : tr_(tr), lambda_(lambda), eager_degree_(eager_degree) {
    const int nv = tr.num_vertices, nf = tr.num_frames;
    clusters_.resize(static_cast<size_t>(num_clusters));
    parent_.resize(static_cast<size_t>(num_clusters));
    std::iota(parent_.begin(), parent_.end(), 0);
    std::vector<std::vector<int32_t>> members(static_cast<size_t>(num_clusters));
    for (int v = 0; v < nv; ++v) members[labels[v]].push_back(v);
#pragma omp parallel for schedule(dynamic, 16)
    for (int k = 0; k < num_clusters; ++k) {
      Cluster& c = clusters_[k];
      c.count = static_cast<int32_t>(members[k].size());
      c.vertex = c.count == 1 ? members[k][0] : -1;
      if (c.count > 1) c.m.assign(static_cast<size_t>(nf) * 12, 0.0);
      for (int32_t v : members[k]) {
        const Eigen::Map<const Eigen::Vector4d> h(tr.hom(v));
        c.s += h * h.transpose();
        const double* x = tr.of(v);
        const double* centre = tr.c.data();
        for (int i = 0; i < 3 * nf; ++i) {
          const double xi = x[i] - centre[i];
          c.sum_sq += xi * xi;
        }
        if (c.count > 1) AddOuter(x, centre, tr.hom(v), nf, c.m.data());
      }
      if (c.count == 1) {
        c.g = c.s * c.sum_sq;
      } else {
        const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> m(c.m.data(), 3 * nf, 4);
        c.g = m.transpose() * m;
      }
      c.error = FitError(c.s, c.g, c.sum_sq);
    }
    for (const Cluster& c : clusters_) total_error_ += c.error;
    alive_ = num_clusters;
  }

  int alive() const { return alive_; }
  // The thread that shares QueuePairs' costs, or none (nullptr).
  void set_helper(PairCostHelper* helper) { helper_ = helper; }
  double total_error() const { return total_error_; }

  // Adds symmetric candidate links (pairs of cluster ids, any order,
  // duplicates allowed) and queues their merge costs.
  void Seed(std::vector<std::pair<int32_t, int32_t>> pairs) {
    for (auto& [a, b] : pairs) {
      if (a > b) std::swap(a, b);
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(), [](const auto& p) { return p.first == p.second; }),
                pairs.end());
    for (const auto& [a, b] : pairs) {
      clusters_[a].neighbours.push_back(b);
      clusters_[b].neighbours.push_back(a);
    }
    for (Cluster& c : clusters_) {
      std::sort(c.neighbours.begin(), c.neighbours.end());
      c.neighbours.erase(std::unique(c.neighbours.begin(), c.neighbours.end()), c.neighbours.end());
    }
    QueuePairs(pairs);
  }

  // Target mode, no adjacent pair left: links every live cluster to its
  // nearest live clusters by frame-0 barycenter, then queues those pairs.
  void SeedNearest(int per_cluster) {
    std::vector<int32_t> live;
    for (int i = 0; i < static_cast<int>(clusters_.size()); ++i) {
      if (clusters_[i].alive) live.push_back(i);
    }
    const int n = static_cast<int>(live.size());
    const int k = std::min(per_cluster, n - 1);
    std::vector<Eigen::Vector3d> centre(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Cluster& c = clusters_[live[i]];
      centre[i] = c.s.block<3, 1>(0, 3) / c.s(3, 3);
    }
    std::vector<std::vector<int32_t>> nearest(static_cast<size_t>(n));
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < n; ++i) {
      std::vector<std::pair<double, int32_t>> d;
      d.reserve(static_cast<size_t>(n));
      for (int j = 0; j < n; ++j) {
        if (j != i) d.emplace_back((centre[i] - centre[j]).squaredNorm(), live[j]);
      }
      std::partial_sort(d.begin(), d.begin() + k, d.end());
      for (int j = 0; j < k; ++j) nearest[i].push_back(d[j].second);
    }
    std::vector<std::pair<int32_t, int32_t>> pairs;
    for (int i = 0; i < n; ++i) {
      for (int32_t j : nearest[i]) {
        pairs.emplace_back(std::min(live[i], j), std::max(live[i], j));
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [a, b] : pairs) {
      InsertSorted(&clusters_[a].neighbours, b);
      InsertSorted(&clusters_[b].neighbours, a);
    }
    QueuePairs(pairs);
  }

  // Pops stale entries; returns false when no valid candidate is left. A
  // stale entry whose pair (by the clusters the two now belong to) has no
  // valid entry, because the cluster that changed last did not queue its
  // pairs (MergeBest, above eager_degree), is queued again at its cost now.
  bool PeekBest(Candidate* best) {
    while (!heap_.empty()) {
      const Candidate c = heap_.top();
      if (clusters_[c.a].alive && clusters_[c.b].alive && clusters_[c.a].version == c.va &&
          clusters_[c.b].version == c.vb) {
        *best = c;
        return true;
      }
      heap_.pop();
      int32_t a = Root(c.a), b = Root(c.b);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      const Cluster& ca = clusters_[a];
      const Cluster& cb = clusters_[b];
      const int64_t changed = std::max(ca.stamp, cb.stamp);
      if ((ca.stamp >= cb.stamp ? ca.queued : cb.queued)) continue;  // queued when it changed
      const uint64_t key = (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
      auto [it, inserted] = requeued_at_.try_emplace(key, changed);
      if (!inserted) {
        if (it->second == changed) continue;  // already queued again since that change
        it->second = changed;
      }
      if (!std::binary_search(ca.neighbours.begin(), ca.neighbours.end(), b)) continue;
      heap_.push({MergeCost(a, b), a, b, ca.version, cb.version});
    }
    return false;
  }

  // Merges the best pair and queues the merged cluster's pairs at their new
  // costs, or, above eager_degree_ neighbours, leaves them to PeekBest: each
  // pair then keeps its entry at the cost it had, and is costed again only
  // when that entry comes to the top. Queueing every pair is what makes the
  // merging superlinear on large meshes (a cluster of 1,000 neighbours that
  // absorbs them one by one costs 1,000 x 1,000 pair costs of O(F) each);
  // up to eager_degree_ the merges are exactly the greedy order.
  void MergeBest(const Candidate& best) {
    heap_.pop();
    Merge(best.a, best.b);
    Cluster& ca = clusters_[best.a];
    ca.stamp = ++merges_;
    ca.queued = static_cast<int>(ca.neighbours.size()) <= eager_degree_;
    if (!ca.queued) return;
    std::vector<std::pair<int32_t, int32_t>> pairs;
    pairs.reserve(ca.neighbours.size());
    for (int32_t c : ca.neighbours) pairs.emplace_back(std::min(best.a, c), std::max(best.a, c));
    QueuePairs(pairs);
  }

  // Merges b into a (both alive and linked): moments, error, links.
  void Merge(int32_t a, int32_t b) {
    Cluster& ca = clusters_[a];
    Cluster& cb = clusters_[b];
    // The cross term is recomputed rather than cached in the heap entry:
    // 16 doubles per entry for O(F) work once per merge is not worth it.
    const Eigen::Matrix4d cross = Cross(ca, cb);
    const int nf = tr_.num_frames;
    const bool lazy_pair = ca.count == 1 && cb.count == 1;
    if (lazy_pair) {
      ca.second = cb.vertex;  // the moments of Materialise(a), then AddOuter(b), formed when read
    } else {
      if (ca.count == 1) {
        Materialise(&ca);
      } else if (ca.m.empty()) {
        ca.m.resize(static_cast<size_t>(nf) * 12);
        PairMoments(ca, ca.m.data());
        ca.vertex = ca.second = -1;
      }
      if (cb.count == 1) {
        AddOuter(tr_.of(cb.vertex), tr_.c.data(), tr_.hom(cb.vertex), nf, ca.m.data());
      } else {
        const double* mb = Moments(cb, 0);
        for (size_t i = 0; i < ca.m.size(); ++i) ca.m[i] += mb[i];
      }
    }
    ca.g = ca.g + cb.g + cross + cross.transpose();
    ca.s += cb.s;
    ca.sum_sq += cb.sum_sq;
    const double merged = FitError(ca.s, ca.g, ca.sum_sq);
    total_error_ += merged - ca.error - cb.error;
    ca.error = merged;
    ca.count += cb.count;
    if (!lazy_pair) ca.vertex = -1;
    ++ca.version;
    ++cb.version;
    cb.alive = false;
    std::vector<double>().swap(cb.m);
    parent_[b] = a;
    --alive_;

    // Neighbour lists: a takes b's; every neighbour of b now points at a.
    std::vector<int32_t> merged_nb;
    std::set_union(ca.neighbours.begin(), ca.neighbours.end(), cb.neighbours.begin(), cb.neighbours.end(),
                   std::back_inserter(merged_nb));
    merged_nb.erase(std::remove_if(merged_nb.begin(), merged_nb.end(), [&](int32_t c) { return c == a || c == b; }),
                    merged_nb.end());
    for (int32_t c : cb.neighbours) {
      if (c == a) continue;
      auto& nb = clusters_[c].neighbours;
      nb.erase(std::lower_bound(nb.begin(), nb.end(), b));
      InsertSorted(&nb, a);
    }
    ca.neighbours = std::move(merged_nb);
    std::vector<int32_t>().swap(cb.neighbours);
  }

  // Root cluster of every vertex (union-find with path halving).
  std::vector<int32_t> Labels() {
    std::vector<int32_t> labels(parent_.size());
    for (size_t v = 0; v < parent_.size(); ++v) {
      int32_t r = static_cast<int32_t>(v);
      while (parent_[r] != r) {
        parent_[r] = parent_[parent_[r]];
        r = parent_[r];
      }
      labels[v] = r;
    }
    return labels;
  }

 private:
  static void InsertSorted(std::vector<int32_t>* v, int32_t x) {
    const auto it = std::lower_bound(v->begin(), v->end(), x);
    if (it == v->end() || *it != x) v->insert(it, x);
  }

  // m_t += x_t h^T for every frame.
  // m_t += (x_t - c_t) h^T for every frame (x as held, c the barycenters).
  static void AddOuter(const double* x, const double* c, const double* h, int nf, double* m) {
    for (int t = 0; t < nf; ++t) {
      for (int r = 0; r < 3; ++r) {
        const double xr = x[3 * t + r] - c[3 * t + r];
        for (int j = 0; j < 4; ++j) m[12 * t + 4 * r + j] += xr * h[j];
      }
    }
  }

  void Materialise(Cluster* c) const {
    c->m.assign(static_cast<size_t>(tr_.num_frames) * 12, 0.0);
    AddOuter(tr_.of(c->vertex), tr_.c.data(), tr_.hom(c->vertex), tr_.num_frames, c->m.data());
  }

  // The moments a lazy pair would have stored (Materialise of its first
  // vertex, then AddOuter of its second) into m (F x 12).
  void PairMoments(const Cluster& c, double* m) const {
    const int nf = tr_.num_frames;
    std::fill(m, m + static_cast<size_t>(nf) * 12, 0.0);
    AddOuter(tr_.of(c.vertex), tr_.c.data(), tr_.hom(c.vertex), nf, m);
    AddOuter(tr_.of(c.second), tr_.c.data(), tr_.hom(c.second), nf, m);
  }

  // The moments of a cluster of two or more vertices: its own, or a lazy
  // pair's formed in this thread's scratch buffer `slot` (0 or 1: a cross
  // term reads two at once), valid until the next call with that slot.
  const double* Moments(const Cluster& c, int slot) const {
    if (!c.m.empty()) return c.m.data();
    thread_local std::vector<double> buffers[2];
    std::vector<double>& scratch = buffers[slot];
    scratch.resize(static_cast<size_t>(tr_.num_frames) * 12);
    PairMoments(c, scratch.data());
    return scratch.data();
  }

  // E = sum |x|^2 - tr(S^-1 G) (affine_fit.h): one 4x4 Cholesky whatever F.
  double FitError(const Eigen::Matrix4d& s, const Eigen::Matrix4d& g, double sum_sq) const {
    const Eigen::LLT<Eigen::Matrix4d> llt(RegularisedGram(s, lambda_));
    return sum_sq - llt.solve(g).trace();
  }

  // sum_t M_a,t^T M_b,t (4x4): O(F), with the rank-1 shortcuts for single vertices.
  Eigen::Matrix4d Cross(const Cluster& a, const Cluster& b) const {
    const int nf = tr_.num_frames;
    if (a.count == 1 && b.count == 1) {
      const double* xa = tr_.of(a.vertex);
      const double* xb = tr_.of(b.vertex);
      const double* c = tr_.c.data();
      double dot = 0.0;
      for (int i = 0; i < 3 * nf; ++i) dot += (xa[i] - c[i]) * (xb[i] - c[i]);
      const Eigen::Map<const Eigen::Vector4d> ha(tr_.hom(a.vertex)), hb(tr_.hom(b.vertex));
      return ha * hb.transpose() * dot;
    }
    if (b.count == 1 || a.count == 1) {
      const Cluster& multi = a.count == 1 ? b : a;
      const Cluster& single = a.count == 1 ? a : b;
      const double* x = tr_.of(single.vertex);
      double w[1][4];
      SingleWeights<1>(multi, &x, w);
      return SingleCross(w[0], single.vertex, /*single_first=*/a.count == 1);
    }
    // c[4i + j] = sum over rows of a's moments times b's, in row order; the
    // 16 sums as 8 pairs, held in registers.
    const double* ma = Moments(a, 0);
    const double* mb = Moments(b, 1);
    DoublePair lo[4], hi[4];  // c[4i + 0..1], c[4i + 2..3]
    for (int i = 0; i < 4; ++i) lo[i] = hi[i] = DoublePair{0.0, 0.0};
    for (int row = 0; row < 3 * nf; ++row) {  // row = 3t + r
      const double* pa = ma + 4 * row;
      DoublePair blo, bhi;
      std::memcpy(&blo, mb + 4 * row, sizeof blo);
      std::memcpy(&bhi, mb + 4 * row + 2, sizeof bhi);
      for (int i = 0; i < 4; ++i) {
        const DoublePair ai = {pa[i], pa[i]};
        lo[i] += ai * blo;
        hi[i] += ai * bhi;
      }
    }
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> c;
    for (int i = 0; i < 4; ++i) c(i, 0) = lo[i][0], c(i, 1) = lo[i][1], c(i, 2) = hi[i][0], c(i, 3) = hi[i][1];
    return c;
  }

  // w_k = sum over frames t and rows r of M_t[r]^T (x_k,t[r] - c_t[r]) for
  // kGang single vertices k (trajectories x[k]) against one multi-vertex
  // cluster's moments m: the rank-1 cross term's weights, each summed in
  // (t, r) order exactly as one vertex alone would be. The gang's kGang
  // independent sums are what make it faster than kGang calls: each sum is a
  // chain of 3F dependent additions, so one alone leaves the adder idle.
  //
  // The cluster is `multi`: its stored moments, or a lazy pair's formed row
  // by row as they are read (PairMoments' operations, in registers).
  template <int kGang>
  void SingleWeights(const Cluster& multi, const double* const* x, double (*w)[4]) const {
    if (!multi.m.empty()) {
      SingleWeights<kGang, false>(multi.m.data(), multi, x, w);
    } else {
      SingleWeights<kGang, true>(nullptr, multi, x, w);
    }
  }
  template <int kGang, bool kPair>
  void SingleWeights(const double* m, const Cluster& multi, const double* const* x, double (*w)[4]) const {
    // The 2 x kGang sums as pairs, held in registers.
    const int nf = tr_.num_frames;
    const double* centre = tr_.c.data();
    DoublePair lo[kGang], hi[kGang];  // w_k[0..1], w_k[2..3]
    for (int k = 0; k < kGang; ++k) lo[k] = hi[k] = DoublePair{0.0, 0.0};
    const double* x1 = kPair ? tr_.of(multi.vertex) : nullptr;
    const double* x2 = kPair ? tr_.of(multi.second) : nullptr;
    DoublePair h1lo{}, h1hi{}, h2lo{}, h2hi{};
    if constexpr (kPair) {
      std::memcpy(&h1lo, tr_.hom(multi.vertex), sizeof h1lo);
      std::memcpy(&h1hi, tr_.hom(multi.vertex) + 2, sizeof h1hi);
      std::memcpy(&h2lo, tr_.hom(multi.second), sizeof h2lo);
      std::memcpy(&h2hi, tr_.hom(multi.second) + 2, sizeof h2hi);
    }
    for (int i = 0; i < 3 * nf; ++i) {  // i = 3t + r
      DoublePair mlo, mhi;
      const double ci = centre[i];
      if constexpr (kPair) {
        // AddOuter of the first vertex onto zeros, then of the second.
        const double xr1 = x1[i] - ci, xr2 = x2[i] - ci;
        const DoublePair xv1 = {xr1, xr1}, xv2 = {xr2, xr2}, zero = {0.0, 0.0};
        mlo = (zero + xv1 * h1lo) + xv2 * h2lo;
        mhi = (zero + xv1 * h1hi) + xv2 * h2hi;
      } else {
        std::memcpy(&mlo, m + 4 * i, sizeof mlo);
        std::memcpy(&mhi, m + 4 * i + 2, sizeof mhi);
      }
      for (int k = 0; k < kGang; ++k) {
        const double xr = x[k][i] - ci;
        const DoublePair xv = {xr, xr};
        lo[k] += mlo * xv;
        hi[k] += mhi * xv;
      }
    }
    for (int k = 0; k < kGang; ++k) {
      w[k][0] = lo[k][0], w[k][1] = lo[k][1], w[k][2] = hi[k][0], w[k][3] = hi[k][1];
    }
  }

  // The cross term from a single vertex's weights: sum M_multi^T M_single,
  // transposed when the single vertex is the pair's first cluster.
  Eigen::Matrix4d SingleCross(const double* w, int32_t vertex, bool single_first) const {
    const Eigen::Map<const Eigen::Vector4d> wv(w), h(tr_.hom(vertex));
    const Eigen::Matrix4d c = wv * h.transpose();
    return single_first ? Eigen::Matrix4d(c.transpose()) : c;
  }

  double MergeCost(int32_t a, int32_t b) const { return MergeCostWith(a, b, Cross(clusters_[a], clusters_[b])); }

  double MergeCostWith(int32_t a, int32_t b, const Eigen::Matrix4d& cross) const {
    const Cluster& ca = clusters_[a];
    const Cluster& cb = clusters_[b];
    const Eigen::Matrix4d g = ca.g + cb.g + cross + cross.transpose();
    return FitError(ca.s + cb.s, g, ca.sum_sq + cb.sum_sq) - ca.error - cb.error;
  }

  // cost[i] = MergeCost(pairs[i]) for i in [begin, end), the same doubles.
  // Pairs that join one multi-vertex cluster to single vertices (all of a
  // merged cluster's pairs, mostly) go kGang at a time through one pass over
  // its moments.
  void CostPairs(const std::vector<std::pair<int32_t, int32_t>>& pairs, int begin, int end, double* cost) const {
    constexpr int kGang = 4;
    // The multi-vertex cluster of a pair of one and a single vertex, else -1.
    auto multi_of = [&](const std::pair<int32_t, int32_t>& p) {
      const bool first_single = clusters_[p.first].count == 1, second_single = clusters_[p.second].count == 1;
      return first_single == second_single ? -1 : first_single ? p.second : p.first;
    };
    for (int i = begin; i < end;) {
      const int32_t multi = multi_of(pairs[i]);
      if (multi < 0) {
        cost[i] = MergeCost(pairs[i].first, pairs[i].second);
        ++i;
        continue;
      }
      // The pairs from i on with the same multi-vertex cluster, up to a gang.
      int n = 1;
      while (n < kGang && i + n < end && multi_of(pairs[i + n]) == multi) ++n;
      int32_t single[kGang];
      const double* x[kGang];
      for (int k = 0; k < n; ++k) {
        const auto [a, b] = pairs[i + k];
        single[k] = clusters_[a == multi ? b : a].vertex;
        x[k] = tr_.of(single[k]);
      }
      double w[kGang][4];
      if (n == kGang) {
        SingleWeights<kGang>(clusters_[multi], x, w);
      } else {
        for (int k = 0; k < n; ++k) SingleWeights<1>(clusters_[multi], &x[k], &w[k]);
      }
      for (int k = 0; k < n; ++k) {
        const auto [a, b] = pairs[i + k];
        cost[i + k] = MergeCostWith(a, b, SingleCross(w[k], single[k], /*single_first=*/a != multi));
      }
      i += n;
    }
  }

  // Costs in parallel into a fixed array, pushed in the given order. Only
  // large batches (the seeding) go parallel: a parallel region per merge
  // costs more than it saves, and on a loaded machine every region waits for
  // a descheduled thread (measured: 30x slower on the shared 2-core box).
  // Smaller batches (each merge's) go to the helper thread, when there is one.
  void QueuePairs(const std::vector<std::pair<int32_t, int32_t>>& pairs) {
    const int n = static_cast<int>(pairs.size());
    std::vector<double> cost(static_cast<size_t>(n));
    constexpr int kChunk = 64;
    if (helper_ && n < 1024) {
      helper_->Cost(pairs, cost.data());
    } else {
#pragma omp parallel for schedule(dynamic, 1) if (n >= 1024)
      for (int i = 0; i < n; i += kChunk) CostPairs(pairs, i, std::min(n, i + kChunk), cost.data());
    }
    for (int i = 0; i < n; ++i) {
      const auto [a, b] = pairs[i];
      heap_.push({cost[i], a, b, clusters_[a].version, clusters_[b].version});
    }
  }

  // The cluster a merged-away id now belongs to (union-find, path halving).
  int32_t Root(int32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  const Trajectories& tr_;
  double lambda_;
  int eager_degree_;
  int64_t merges_ = 0;
  // Pair (a << 32 | b) -> the change after which PeekBest queued it again.
  std::unordered_map<uint64_t, int64_t> requeued_at_;
  std::vector<Cluster> clusters_;
  std::vector<int32_t> parent_;
  std::priority_queue<Candidate, std::vector<Candidate>, CandidateAfter> heap_;
  PairCostHelper* helper_ = nullptr;
  double total_error_ = 0.0;
  int alive_ = 0;
};

void PairCostHelper::Cost(const std::vector<std::pair<int32_t, int32_t>>& pairs, double* cost) {
  const int n = static_cast<int>(pairs.size());
  const int chunks = (n + kChunk - 1) / kChunk;
  if (chunks < 2) {
    merger_->CostPairs(pairs, 0, n, cost);
    return;
  }
  uint32_t id = 0;
  bool wake = false;
  {
    std::lock_guard<std::mutex> guard(lock_);
    pairs_ = &pairs;
    cost_ = cost;
    size_ = n;
    chunks_ = chunks;
    id = ++batch_;
    error_ = nullptr;
    done_.store(0, std::memory_order_relaxed);
    next_.store(static_cast<uint64_t>(id) << 32, std::memory_order_release);
    wake = sleeping_;
  }
  if (wake) wake_.notify_one();
  const std::exception_ptr mine = Work(id, &pairs, n, cost, chunks, /*helper=*/false);
  while (done_.load(std::memory_order_acquire) < chunks) std::this_thread::yield();
  if (mine) std::rethrow_exception(mine);
  std::exception_ptr theirs;
  {
    std::lock_guard<std::mutex> guard(lock_);
    theirs = error_;
  }
  if (theirs) std::rethrow_exception(theirs);
}

std::exception_ptr PairCostHelper::Work(uint32_t id, const std::vector<std::pair<int32_t, int32_t>>* pairs, int n,
                                        double* cost, int chunks, bool helper) {
  // `pairs` is read only once a chunk is claimed: the batch may be over
  // (and its pairs gone) by the time the helper gets here.
  std::exception_ptr failure;
  uint64_t state = next_.load(std::memory_order_relaxed);
  while (static_cast<uint32_t>(state >> 32) == id && static_cast<int>(state & 0xffffffffu) < chunks) {
    if (!next_.compare_exchange_weak(state, state + 1, std::memory_order_acq_rel)) continue;
    const int begin = static_cast<int>(state & 0xffffffffu) * kChunk;
    if (!failure) {
      try {
        merger_->CostPairs(*pairs, begin, std::min(n, begin + kChunk), cost);
      } catch (...) {  // nothing may leave a thread (thread_exceptions.h): the caller rethrows it
        failure = std::current_exception();
        if (helper) {
          std::lock_guard<std::mutex> guard(lock_);
          error_ = failure;  // before this chunk counts as done: the caller reads it after
        }
      }
    }
    done_.fetch_add(1, std::memory_order_release);
    state = next_.load(std::memory_order_relaxed);
  }
  return failure;
}

void PairCostHelper::Serve() {
  uint32_t seen = 0;
  for (;;) {
    int spins = 0;
    while (static_cast<uint32_t>(next_.load(std::memory_order_acquire) >> 32) == seen && ++spins < kSpins) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    const std::vector<std::pair<int32_t, int32_t>>* pairs = nullptr;
    double* cost = nullptr;
    int n = 0, chunks = 0;
    uint32_t id = 0;
    {
      std::unique_lock<std::mutex> guard(lock_);
      if (batch_ == seen && !stop_) {
        sleeping_ = true;
        wake_.wait(guard, [&] { return batch_ != seen || stop_; });
        sleeping_ = false;
      }
      if (stop_) return;
      pairs = pairs_, cost = cost_, n = size_, chunks = chunks_, id = batch_;
    }
    seen = id;
    // A chunk is claimed only while `id` is the batch (the caller then
    // waits for it), so the batch read above stays valid for every claim.
    Work(id, pairs, n, cost, chunks, /*helper=*/true);
  }
}

// One refinement pass (see the header, step 5). Returns the number of moves.
// allow_empty: clusters every vertex leaves disappear (ids then compacted).
StatusOr<int> RefinePass(const Trajectories& tr, const CsrAdjacency& adj, double lambda, bool allow_empty,
                         Partition* partition) {
  const int nf = tr.num_frames;
  const int nv = tr.num_vertices;
  const int kc = partition->num_clusters;
  ASSIGN_OR_RETURN(auto transforms, FitClusterTransformsVertexMajor(tr.x.data(), nv, nf, tr.centre,
                                                                    partition->cluster_of_vertex, kc, lambda));
  const std::vector<int32_t>& label = partition->cluster_of_vertex;
  std::vector<int32_t> proposal(label);
#pragma omp parallel for schedule(dynamic, 64)
  for (int v = 0; v < nv; ++v) {
    const int32_t own = label[v];
    std::vector<int32_t> cand;
    for (int32_t u : adj.of(v)) {
      if (label[u] != own) cand.push_back(label[u]);
    }
    if (cand.empty()) continue;
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    const double* x = tr.of(v);
    const Eigen::Vector3d p0 = Eigen::Map<const Eigen::Vector3d>(x);
    auto error_of = [&](int32_t k) {
      double e = 0.0;
      const Affine3x4* a = transforms.data() + static_cast<size_t>(k) * nf;
      for (int t = 0; t < nf; ++t) {
        e += (a[t].leftCols<3>() * p0 + a[t].col(3) - Eigen::Map<const Eigen::Vector3d>(x + 3 * t)).squaredNorm();
      }
      return e;
    };
    double best = error_of(own);
    for (int32_t k : cand) {
      const double e = error_of(k);
      if (e < best) {
        best = e;
        proposal[v] = k;
      }
    }
  }
  // Jacobi-style: all proposals come from the same transforms, then apply,
  // so the result does not depend on the vertex order or the thread count.
  // A cluster that every vertex would leave keeps all of its vertices.
  std::vector<int> stays(static_cast<size_t>(kc), 0);
  for (int v = 0; v < nv; ++v) {
    if (proposal[v] == label[v]) ++stays[label[v]];
  }
  int moves = 0;
  for (int v = 0; v < nv; ++v) {
    if (proposal[v] != label[v] && (allow_empty || stays[label[v]] > 0)) {
      partition->cluster_of_vertex[v] = proposal[v];
      ++moves;
    }
  }
  if (allow_empty && moves > 0) {
    ASSIGN_OR_RETURN(*partition, MakePartition(partition->cluster_of_vertex));
  }
  return moves;
}

}  // namespace

StatusOr<Partition> SegmentMotion(const Animation& animation, const SegmentationOptions& options) {
  const int nv = animation.num_vertices();
  if (nv <= 0 || animation.num_frames() <= 0) {
    return InvalidArgumentError("segmentation: empty animation");
  }
  if (!animation.has_triangles()) {
    CsrAdjacency none;
    none.offsets.assign(static_cast<size_t>(nv) + 1, 0);
    return SegmentMotion(animation, none, options);
  }
  ASSIGN_OR_RETURN(auto adj, BuildVertexAdjacency(animation.triangles(), nv));
  return SegmentMotion(animation, adj, options);
}

namespace {

// Component id per vertex (union-find over the adjacency).
std::vector<int32_t> Components(const CsrAdjacency& adj, int* count) {
  const int nv = adj.size();
  std::vector<int32_t> root(static_cast<size_t>(nv));
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (int v = 0; v < nv; ++v) {
    for (int32_t u : adj.of(v)) {
      const int32_t a = find(v), b = find(u);
      if (a != b) root[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int32_t> comp(static_cast<size_t>(nv));
  std::vector<int32_t> id(static_cast<size_t>(nv), -1);
  *count = 0;
  for (int v = 0; v < nv; ++v) {
    const int32_t r = find(v);
    if (id[r] < 0) id[r] = (*count)++;
    comp[v] = id[r];
  }
  return comp;
}

// Every vertex linked to its nearest frame-0 vertex in another component
// (component_links.h: exact, O(V log V)). Linking every vertex (not just one
// pair per component) lets each part of a component merge with whatever
// piece it actually moves with.
std::vector<std::pair<int32_t, int32_t>> ProximityLinks(const Trajectories& tr, const std::vector<int32_t>& comp) {
  const std::vector<int32_t> nearest = NearestInOtherComponent(tr.h.data(), tr.num_vertices, 4, comp);
  std::vector<std::pair<int32_t, int32_t>> links;
  for (int v = 0; v < tr.num_vertices; ++v) {
    if (nearest[v] >= 0) links.emplace_back(v, nearest[v]);
  }
  return links;
}

struct MergeGoal {
  int target = 0;      // clusters to stop at (0: threshold)
  double limit = 0.0;  // threshold on the total regularised error
  bool nearest_fallback = false;
  int nearest_candidates = 4;
};

void RunMerges(const MergeGoal& goal, Merger* merger) {
  // The merging frees as it goes what it stored for the clusters merged
  // away (moments, neighbour lists: blocks from the C heap), so the heap's
  // free pages grow while it runs; on Chicken's first 200 frames refined 4
  // times (727k vertices) 1.1 GB of them stayed resident by the end, beside
  // 0.46 GB in use. Handed back every so many merges (docs/scaling.md).
  constexpr int64_t kReturnHeapEvery = 1 << 16;
  int64_t merges = 0;
  std::optional<PairCostHelper> helper;
  if (omp_get_max_threads() > 1) helper.emplace(merger);
  merger->set_helper(helper ? &*helper : nullptr);
  while (true) {
    if (goal.target > 0 && merger->alive() <= goal.target) break;
    Candidate best;
    if (!merger->PeekBest(&best)) {
      if (!goal.nearest_fallback || merger->alive() <= 1) break;
      merger->SeedNearest(goal.nearest_candidates);
      if (!merger->PeekBest(&best)) break;
    }
    if (goal.target == 0 && merger->total_error() + best.cost > goal.limit) break;
    merger->MergeBest(best);
    if (++merges % kReturnHeapEvery == 0) ReturnFreedHeap();
  }
  merger->set_helper(nullptr);
}

// Candidate pairs between the clusters of `labels` from vertex-level pairs.
std::vector<std::pair<int32_t, int32_t>> ClusterPairs(const std::vector<std::pair<int32_t, int32_t>>& vertex_pairs,
                                                      const std::vector<int32_t>& labels) {
  std::vector<std::pair<int32_t, int32_t>> out;
  out.reserve(vertex_pairs.size());
  for (const auto& [u, v] : vertex_pairs) {
    if (labels[u] != labels[v]) out.emplace_back(labels[u], labels[v]);
  }
  return out;
}

}  // namespace

namespace {

// What SegmentMotion checks before it makes the trajectories.
Status CheckSegmentationInput(const Animation& animation, const CsrAdjacency& vertex_adjacency,
                              const SegmentationOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  const int nv = animation.num_vertices();
  if (nv <= 0 || animation.num_frames() <= 0) return InvalidArgumentError("segmentation: empty animation");
  if (vertex_adjacency.size() != nv) {
    return InvalidArgumentError("segmentation: adjacency of " + std::to_string(vertex_adjacency.size()) +
                                " vertices for " + std::to_string(nv));
  }
  return Status::Ok();
}

// The segmentation itself, on checked input's trajectories.
StatusOr<Partition> SegmentTrajectories(const Trajectories& tr, const CsrAdjacency& vertex_adjacency,
                                        const SegmentationOptions& options) {
  const int nv = tr.num_vertices;
  const int nf = tr.num_frames;
  const bool by_count = options.target_clusters > 0;
  if (!by_count && !options.link_components && vertex_adjacency.neighbours.empty() && nv > 1) {
    return InvalidArgumentError(
        "segmentation: the mesh has no edges; without link_components the threshold mode merges "
        "only adjacent clusters, so set target_clusters");
  }
  const double diag0 = tr.diag0;
  const double lambda = RidgeLambda(AffineFitOptions{options.ridge}, diag0);

  // The candidate graph: mesh edges, plus proximity links between components.
  // Kept at vertex level so that phase 3 can map it onto any partition.
  std::vector<std::pair<int32_t, int32_t>> graph;
  for (int v = 0; v < nv; ++v) {
    for (int32_t u : vertex_adjacency.of(v)) {
      if (u > v) graph.emplace_back(v, u);
    }
  }
  int components = 0;
  const std::vector<int32_t> comp = Components(vertex_adjacency, &components);
  if (options.link_components && components > 1) {
    const auto links = ProximityLinks(tr, comp);
    graph.insert(graph.end(), links.begin(), links.end());
  }

  // The threshold bounds the regularised total error; the ridge part is
  // O(lambda) per cluster and frame, far below global_rmse^2 diag0^2 V F.
  const double scale = diag0 > 0.0 ? diag0 : 1.0;
  MergeGoal goal;
  goal.limit = options.global_rmse * options.global_rmse * scale * scale * static_cast<double>(nv) * nf;
  goal.nearest_fallback = by_count;
  goal.nearest_candidates = options.cross_component_candidates;

  // Phase 1: from single vertices, to overshoot x K clusters (or the threshold).
  std::vector<int32_t> singles(static_cast<size_t>(nv));
  std::iota(singles.begin(), singles.end(), 0);
  Partition partition;
  {
    Merger merger(tr, lambda, singles, nv, options.eager_degree);
    merger.Seed(graph);
    MergeGoal first = goal;
    if (by_count && options.refine_iterations > 0) {
      first.target = static_cast<int>(std::min<double>(nv, std::ceil(options.overshoot * options.target_clusters)));
    } else if (by_count) {
      first.target = options.target_clusters;
    }
    RunMerges(first, &merger);
    ASSIGN_OR_RETURN(partition, MakePartition(merger.Labels()));
  }
  // Phase 2: refinement may dissolve clusters that straddle part boundaries
  // (glued early, when tiny clusters fit anything); phase 3 merges on from there.
  if (options.refine_iterations > 0 && partition.num_clusters > 1) {
    for (int pass = 0; pass < options.refine_iterations; ++pass) {
      ASSIGN_OR_RETURN(const int moves, RefinePass(tr, vertex_adjacency, lambda, /*allow_empty=*/true, &partition));
      if (moves == 0) break;
    }
    Merger merger(tr, lambda, partition.cluster_of_vertex, partition.num_clusters, options.eager_degree);
    merger.Seed(ClusterPairs(graph, partition.cluster_of_vertex));
    MergeGoal second = goal;
    second.target = by_count ? options.target_clusters : 0;
    RunMerges(second, &merger);
    const std::vector<int32_t> roots = merger.Labels();
    std::vector<int32_t> labels(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) labels[v] = roots[partition.cluster_of_vertex[v]];
    ASSIGN_OR_RETURN(partition, MakePartition(labels));
  }
  // Phase 4: final refinement at the chosen cluster count.
  for (int pass = 0; pass < options.refine_iterations && partition.num_clusters > 1; ++pass) {
    ASSIGN_OR_RETURN(const int moves, RefinePass(tr, vertex_adjacency, lambda, /*allow_empty=*/false, &partition));
    if (moves == 0) break;
  }
  // Refinement keeps every cluster non-empty; renumber in order of first vertex.
  return MakePartition(partition.cluster_of_vertex);
}

}  // namespace

StatusOr<Partition> SegmentMotion(const Animation& animation, const CsrAdjacency& vertex_adjacency,
                                  const SegmentationOptions& options) {
  RETURN_IF_ERROR(CheckSegmentationInput(animation, vertex_adjacency, options));
  return SegmentTrajectories(MakeTrajectories(animation), vertex_adjacency, options);
}

StatusOr<Partition> SegmentMotionInPlace(Animation* animation, const CsrAdjacency& vertex_adjacency,
                                         const SegmentationOptions& options) {
  RETURN_IF_ERROR(CheckSegmentationInput(*animation, vertex_adjacency, options));
  Trajectories tr = TakeTrajectories(animation);
  StatusOr<Partition> partition = SegmentTrajectories(tr, vertex_adjacency, options);
  PutBack(&tr, animation);
  return partition;
}

}  // namespace famc
