#include "codec/pipeline/famc_encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_encoder.h"
#include "codec/mesh/adjacency.h"
#include "codec/segmentation/motion_segmentation.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/motion_coding.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"

namespace famc {
namespace {

// Adds the wall time since the last Lap (or construction) to the stage
// `name`: a stage that runs at several qATs (a rate-targeted encode) is
// reported once, with the time of all.
class StageClock {
 public:
  explicit StageClock(std::vector<StageTime>* stages) : stages_(stages) {}
  void Lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    for (StageTime& st : *stages_)
      if (st.name == name) {
        st.seconds += seconds;
        return;
      }
    stages_->push_back({name, seconds});
  }
  // Lists the stages in this order from the start (zero time), so that
  // laps in any order keep the report's order.
  void Reserve(std::initializer_list<const char*> names) {
    for (const char* name : names) {
      bool found = false;
      for (const StageTime& st : *stages_) found = found || st.name == name;
      if (!found) stages_->push_back({name, 0.0});
    }
  }

 private:
  std::vector<StageTime>* stages_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// motion=rdo's dead zone on the affine levels (AffineSteps::rounding): a
// level is kept only when |c| / step >= 1 - kRdoAffineRounding.
constexpr double kRdoAffineRounding = 0.35;

// What every pass shares: frame 0, global motion, the motion model's target
// and the partition (the segmentation runs once per encode).
struct FamcHead {
  std::vector<Chunk> chunks;  // connectivity, frame 0, global motion, partition
  TriangleMatrix triangles;
  VertexPositions frame0;            // decoded
  BarycenterTrajectory barycenters;  // decoded
  VertexPositions reference;
  Animation target;  // input minus decoded global motion, frame 0 = reference
  CsrAdjacency vertex_adjacency;
  Partition partition;
  // What the motion model needs before qAT: the fitted affine motion, the
  // control frames and the cluster adjacency (a rate-targeted encode runs
  // EncodeMotion twice).
  AffineMotion fitted;
  std::vector<ControlFrame> control;
  CsrAdjacency cluster_adjacency;
  // motion=rdo: the decoded frame 0's bounding-box diagonal and each
  // cluster's affine gain (RdoAffineGains).
  double diag0 = 0;
  std::vector<double> affine_gain;
};

// How much a unit error of one control-point coordinate of cluster k moves
// its vertices, in squared error summed over them: a vertex at reference
// position p follows Q0 + sum_a beta_a (Q_a - Q0), beta_a = (p_a - c_a) / d_a
// (affine_motion.h), so an error e_i on point i moves it by beta_i e_i,
// beta_0 = 1 - sum_a beta_a. The gain is the mean over the 4 points of
// sum_v beta_i(v)^2. Equal error per bit in the vertex domain (the
// Lagrangian optimum of independent uniform quantizers) takes the step of
// cluster k as delta / sqrt(gain_k) (docs/motion.md).
std::vector<double> RdoAffineGains(const VertexPositions& reference, const Partition& partition,
                                   const std::vector<ControlFrame>& frames) {
  std::vector<double> gain(static_cast<size_t>(partition.num_clusters), 0.0);
  for (int v = 0; v < partition.num_vertices(); ++v) {
    const int k = partition.cluster_of_vertex[static_cast<size_t>(v)];
    const ControlFrame& f = frames[static_cast<size_t>(k)];
    double b0 = 1, sum = 0;
    for (int a = 0; a < 3; ++a) {
      const double b = (reference(v, a) - f.center[a]) / f.extent[a];
      b0 -= b;
      sum += b * b;
    }
    gain[static_cast<size_t>(k)] += (sum + b0 * b0) / 4.0;
  }
  return gain;
}

// motion=rdo: the affine steps at ladder position `qat` (delta = diag0 / 2^qat).
AffineSteps RdoAffineSteps(const FamcHead& h, int qat) {
  AffineSteps s;
  s.rounding = kRdoAffineRounding;
  const double delta = std::ldexp(h.diag0 > 0 ? h.diag0 : 1.0, -qat);
  for (const double g : h.affine_gain) s.step.push_back(delta / std::sqrt(std::max(g, 1e-12)));
  s.cluster_adjacency = &h.cluster_adjacency;
  return s;
}

// The per-qAT part: affine motion, weights, prediction and the residual.
struct FamcMotion {
  std::vector<Chunk> chunks;  // affine, weights
  PositionMatrix prediction;
  SignalBlock residual;  // (F-1) x 3V; empty when F = 1
  // What the decoder rebuilds from the chunks, from which the residual
  // can be made again (FamcMotionCandidates::Restore).
  AffineMotion motion;
  SkinningWeights weights;
};

// Appends the connectivity and frame-0 chunks; returns decoded frame 0.
StatusOr<VertexPositions> EncodeKeyChunks(const Animation& animation, const FamcMotionOptions& options,
                                          std::vector<Chunk>* chunks) {
  chunks->push_back({ChunkType::kConnectivity, EncodeConnectivity(animation.triangles())});
  KeyframeOptions kf_options;
  kf_options.quant_bits = options.qFrame0;
  ASSIGN_OR_RETURN(EncodedKeyframe kf,
                   EncodeKeyframe(FramePositions(animation.frame(0)), animation.triangles(), kf_options));
  chunks->push_back({ChunkType::kFrame0, std::move(kf.bytes)});
  return std::move(kf.reconstruction);
}

Status SegmentHead(const FamcMotionOptions& options, const Partition* given_partition, StageClock* clock,
                   FamcHead* head);

// consumable: `animation` itself when its owner gave it up (it becomes the
// target instead of a copy; `animation` is not read after), else nullptr.
StatusOr<FamcHead> EncodeHead(const Animation& animation, const FamcMotionOptions& options,
                              const Partition* given_partition, Animation* consumable, StageClock* clock) {
  const int v_count = animation.num_vertices();
  FamcHead h;
  h.triangles = animation.triangles();
  // Frame 0 first: everything after predicts from its decoded version.
  ASSIGN_OR_RETURN(h.frame0, EncodeKeyChunks(animation, options, &h.chunks));
  clock->Lap("frame0");
  ASSIGN_OR_RETURN(EncodedGlobalMotion gm, EncodeGlobalMotion(FrameBarycenters(animation), options.qGlobal));
  h.chunks.push_back({ChunkType::kGlobalMotion, std::move(gm.bytes)});
  h.barycenters = std::move(gm.decoded);
  h.reference = FamcReferenceFrame(h.frame0, h.barycenters);
  // The target of the motion model: the input without the decoded global
  // motion, with frame 0 replaced by the reference the decoder has, so the
  // fitted transforms map exactly what both sides hold.
  if (consumable != nullptr) {
    h.target = std::move(*consumable);
  } else {
    h.target = animation;
  }
  RETURN_IF_ERROR(SubtractGlobalMotion(h.barycenters, &h.target));
  h.target.frame(0) = h.reference;
  clock->Lap("global_motion");
  ASSIGN_OR_RETURN(h.vertex_adjacency, BuildVertexAdjacency(h.triangles, v_count));
  RETURN_IF_ERROR(SegmentHead(options, given_partition, clock, &h));
  return h;
}

// The partition and what follows from it (the partition chunk, the fitted
// motion, control frames, cluster adjacency, rdo gains) on a head whose
// frame 0, global motion, target and vertex adjacency are set: EncodeHead's
// second half, and all motion=rdo redoes for another cluster count.
Status SegmentHead(const FamcMotionOptions& options, const Partition* given_partition, StageClock* clock,
                   FamcHead* head) {
  FamcHead& h = *head;
  const int v_count = h.target.num_vertices();
  if (given_partition) {
    if (given_partition->num_vertices() != v_count)
      return InvalidArgumentError("famc encoder: partition has " + std::to_string(given_partition->num_vertices()) +
                                  " vertices, the animation " + std::to_string(v_count));
    RETURN_IF_ERROR(given_partition->Validate("partition"));
    h.partition = *given_partition;
  } else {
    SegmentationOptions seg;
    seg.target_clusters = options.clusters;
    seg.global_rmse = options.globalRMSE;
    ASSIGN_OR_RETURN(h.partition, SegmentMotionInPlace(&h.target, h.vertex_adjacency, seg));
  }
  h.chunks.push_back({ChunkType::kPartition, EncodePartition(h.partition)});
  clock->Lap("segmentation");
  ASSIGN_OR_RETURN(h.fitted, FitAffineMotion(h.target, h.partition));
  ASSIGN_OR_RETURN(h.control, ComputeControlFrames(h.reference, h.partition));
  ASSIGN_OR_RETURN(h.cluster_adjacency, BuildClusterAdjacency(h.partition, h.vertex_adjacency));
  if (options.motion == MotionMode::kRdo) {
    h.diag0 = (h.frame0.colwise().maxCoeff() - h.frame0.colwise().minCoeff()).norm();
    h.affine_gain = RdoAffineGains(h.reference, h.partition, h.control);
  }
  clock->Lap("affine");
  return Status::Ok();
}

// The head of `base` at another cluster count: its frame 0, global motion,
// target and vertex adjacency, segmented again.
StatusOr<FamcHead> ResegmentHead(const FamcHead& base, const FamcMotionOptions& options, StageClock* clock) {
  FamcHead h;
  for (const Chunk& c : base.chunks)
    if (c.type != ChunkType::kPartition) h.chunks.push_back(c);
  h.triangles = base.triangles;
  h.frame0 = base.frame0;
  h.barycenters = base.barycenters;
  h.reference = base.reference;
  h.target = base.target;
  h.vertex_adjacency = base.vertex_adjacency;
  RETURN_IF_ERROR(SegmentHead(options, nullptr, clock, &h));
  return h;
}

// motion=rdo's skinning weights (docs/motion.md): the solved weights at
// each of kRdoWeightBits and the matched bits, and no blending at all (every
// vertex rigid to its cluster), the one kept with the least
// J = SSE + lambda bits, lambda = (ln 2 / 6) delta^2 per bit (the affine
// steps' slope at this qAT). SSE is the prediction's error against the
// target on kRdoWeightFrames frames spread over the sequence (scaled to all):
// what the weights change is the same in every frame, so a sample ranks the
// choices as all frames would at a fraction of the cost.
constexpr int kRdoWeightBits[] = {12, 9, 7, 5};
constexpr int kRdoWeightFrames = 24;

StatusOr<EncodedWeights> RdoWeights(const FamcHead& h, const AffineMotion& decoded_affine,
                                    const SkinningWeights& solved, int qat, int matched_bits) {
  const int f_count = h.target.num_frames();
  const int stride = std::max(1, (f_count - 1) / kRdoWeightFrames);
  std::vector<int> frames;
  for (int t = f_count > 1 ? 1 : 0; t < f_count; t += stride) frames.push_back(t);
  AffineMotion sub;
  sub.num_clusters = decoded_affine.num_clusters;
  sub.num_frames = static_cast<int>(frames.size());
  sub.coefficients.resize(static_cast<size_t>(12) * sub.num_clusters * sub.num_frames);
  for (int k = 0; k < sub.num_clusters; ++k)
    for (size_t i = 0; i < frames.size(); ++i)
      sub.transform(k, static_cast<int>(i)) = decoded_affine.transform(k, frames[i]);
  const double delta = std::ldexp(h.diag0 > 0 ? h.diag0 : 1.0, -qat);
  const double lambda = std::log(2.0) / 6.0 * delta * delta;
  const double scale = static_cast<double>(std::max(1, f_count - 1)) / static_cast<double>(frames.size());
  auto cost = [&](const EncodedWeights& w) -> StatusOr<double> {
    ASSIGN_OR_RETURN(const PositionMatrix p, PredictPositions(h.reference, sub, w.decoded));
    double sse = 0;
    for (size_t i = 0; i < frames.size(); ++i)
      sse += (h.target.positions().row(frames[i]) - p.row(static_cast<Eigen::Index>(i))).squaredNorm();
    return sse * scale + lambda * 8.0 * static_cast<double>(w.bytes.size());
  };
  ASSIGN_OR_RETURN(EncodedWeights best, EncodeWeights(solved, h.partition, h.cluster_adjacency, matched_bits));
  ASSIGN_OR_RETURN(double best_cost, cost(best));
  auto consider = [&](const SkinningWeights& weights, int bits) -> Status {
    ASSIGN_OR_RETURN(EncodedWeights w, EncodeWeights(weights, h.partition, h.cluster_adjacency, bits));
    ASSIGN_OR_RETURN(const double c, cost(w));
    if (c < best_cost) best_cost = c, best = std::move(w);
    return Status::Ok();
  };
  for (const int bits : kRdoWeightBits)
    if (bits < matched_bits) RETURN_IF_ERROR(consider(solved, bits));
  RETURN_IF_ERROR(consider(HardAssignmentWeights(h.partition), matched_bits));
  return best;
}

// The residual of frames 1..F-1 against m's motion (F >= 2): the target
// minus m.prediction when it is kept, else formed without a whole
// prediction (PredictionResidual: the same doubles).
StatusOr<SignalBlock> MotionResidual(const FamcHead& h, const FamcMotion& m) {
  const int f_count = h.target.num_frames();
  if (m.prediction.size() == 0) return PredictionResidual(h.reference, m.motion, m.weights, h.target.positions());
  return SignalBlock(h.target.positions().bottomRows(f_count - 1) - m.prediction.bottomRows(f_count - 1));
}

// *x -= MotionResidual(h, m), value by value, without making it whole.
Status SubtractMotionResidual(const FamcHead& h, const FamcMotion& m, SignalBlock* x) {
  const PositionMatrix& target = h.target.positions();
  if (m.prediction.size() == 0) return SubtractPredictionResidual(h.reference, m.motion, m.weights, target, x);
  if (x->rows() != target.rows() - 1 || x->cols() != target.cols())
    return InternalError("famc encoder: a block of " + std::to_string(x->rows()) + " x " + std::to_string(x->cols()) +
                         " against a residual of " + std::to_string(target.rows() - 1) + " x " +
                         std::to_string(target.cols()));
  for (Eigen::Index t = 1; t < target.rows(); ++t) {
    const Eigen::RowVectorXd residual = target.row(t) - m.prediction.row(t);
    x->row(t - 1) -= residual;
  }
  return Status::Ok();
}

// keep_prediction: false when only the residual is wanted (then the
// prediction is never held whole: FamcMotion::prediction stays empty).
// consume_target: h.target's positions, when this is their last use (the
// residual is then formed in their storage; they are left empty), or
// nullptr.
StatusOr<FamcMotion> EncodeMotion(const FamcHead& h, const FamcMotionOptions& options, int qat, int qweights,
                                  bool keep_prediction, PositionMatrix* consume_target, StageClock* clock) {
  FamcMotion m;
  const AffineSteps rdo_steps = options.motion == MotionMode::kRdo ? RdoAffineSteps(h, qat) : AffineSteps{};
  ASSIGN_OR_RETURN(EncodedAffine affine, EncodeAffineMotion(h.fitted, h.control, qat,
                                                            options.motion == MotionMode::kRdo ? &rdo_steps : nullptr));
  m.chunks.push_back({ChunkType::kAffine, std::move(affine.bytes)});
  clock->Lap("affine");
  const CsrAdjacency& cluster_adjacency = h.cluster_adjacency;
  SkinningWeightOptions w_options;
  w_options.ratio_weights = options.ratioWeights;
  ASSIGN_OR_RETURN(const SkinningWeights solved, ComputeSkinningWeights(h.reference, h.target, h.partition,
                                                                        cluster_adjacency, affine.decoded, w_options));
  EncodedWeights weights;
  if (options.motion == MotionMode::kRdo && options.qWeights == 0) {
    ASSIGN_OR_RETURN(weights, RdoWeights(h, affine.decoded, solved, qat, qweights));
  } else {
    ASSIGN_OR_RETURN(weights, EncodeWeights(solved, h.partition, cluster_adjacency, qweights));
  }
  m.chunks.push_back({ChunkType::kWeights, std::move(weights.bytes)});
  clock->Lap("weights");
  const int f_count = h.target.num_frames();
  m.motion = std::move(affine.decoded);
  m.weights = std::move(weights.decoded);
  // Residuals of frames 1..F-1 (famc_shared.h).
  if (!keep_prediction && f_count > 1) {
    if (consume_target != nullptr) {
      ASSIGN_OR_RETURN(m.residual,
                       PredictionResidualInPlace(h.reference, m.motion, m.weights, std::move(*consume_target)));
    } else {
      ASSIGN_OR_RETURN(m.residual, MotionResidual(h, m));
    }
    clock->Lap("prediction");
    return m;
  }
  ASSIGN_OR_RETURN(m.prediction, PredictPositions(h.reference, m.motion, m.weights));
  if (f_count > 1) {
    ASSIGN_OR_RETURN(m.residual, MotionResidual(h, m));
  }
  clock->Lap("prediction");
  return m;
}

// Bytes a rate target counts besides the residual payload
// (MotionCandidate::side_bytes): header, the framing of every chunk (the
// residual's too) and the side-information payloads.
int64_t SideBytes(size_t container_header_bytes, const std::vector<Chunk>& head, const std::vector<Chunk>& motion) {
  int64_t side = static_cast<int64_t>(container_header_bytes + kChunkFramingBytes * (head.size() + motion.size() + 1));
  for (const std::vector<Chunk>* list : {&head, &motion})
    for (const Chunk& c : *list)
      if (ChunkRateCategory(c.type) != RateCategory::kFrame0) side += static_cast<int64_t>(c.payload.size());
  return side;
}

// The motion model at every qAT the residual coder asks for.
class FamcMotionCandidates final : public MotionCandidates {
 public:
  // keep_prediction: false when nothing will read the predictions (no
  // reconstruction is wanted and no search measures errors). free_target:
  // the head's target when the coder asks for one candidate only and
  // nothing else reads the target: that candidate's residual is made in its
  // storage, and it is freed (nullptr: kept).
  FamcMotionCandidates(const FamcHead& head, const FamcMotionOptions& options, int qweights,
                       size_t container_header_bytes, bool keep_prediction, Animation* free_target, StageClock* clock)
      : head_(head),
        options_(options),
        qweights_(qweights),
        header_bytes_(container_header_bytes),
        keep_prediction_(keep_prediction),
        free_target_(free_target),
        clock_(clock) {}

  StatusOr<MotionCandidate*> At(int qat) override {
    if (qat < kMinQat || qat > kMaxQat)
      return InternalError("famc encoder: the residual coder asked for qAT " + std::to_string(qat) + " outside [" +
                           std::to_string(kMinQat) + ", " + std::to_string(kMaxQat) + "]");
    for (const auto& e : entries_)
      if (e->candidate.qat == qat) return &e->candidate;
    if (target_freed_)
      return InternalError("famc encoder: a coder that codes one candidate asked for a second (qAT " +
                           std::to_string(qat) + ")");
    clock_->Lap("residual");  // the residual coder's time before this call
    ASSIGN_OR_RETURN(FamcMotion m,
                     EncodeMotion(head_, options_, qat, qweights_, keep_prediction_,
                                  free_target_ != nullptr ? &free_target_->mutable_positions() : nullptr, clock_));
    if (free_target_ != nullptr) {
      *free_target_ = Animation();
      target_freed_ = true;
    }
    auto e = std::make_unique<Entry>();
    e->candidate.qat = qat;
    e->candidate.side_bytes = SideBytes(header_bytes_, head_.chunks, m.chunks);
    e->candidate.residual = std::move(m.residual);
    e->motion = std::move(m);  // chunks, prediction (empty unless keep_prediction_), decoded motion
    entries_.push_back(std::move(e));
    return &entries_.back()->candidate;
  }
  bool CanRestore() const override { return free_target_ == nullptr; }
  Status Restore(int qat) override {
    for (const auto& e : entries_) {
      if (e->candidate.qat != qat) continue;
      if (e->candidate.residual.size() > 0 || head_.target.num_frames() < 2) return Status::Ok();
      ASSIGN_OR_RETURN(e->candidate.residual, MotionResidual(head_, e->motion));
      return Status::Ok();
    }
    return InternalError("famc encoder: the residual coder asked to restore qAT " + std::to_string(qat) +
                         ", which it was not given");
  }
  Status SubtractResidual(int qat, SignalBlock* x) override {
    for (const auto& e : entries_) {
      if (e->candidate.qat != qat) continue;
      if (e->candidate.residual.size() > 0) {
        *x -= e->candidate.residual;
        return Status::Ok();
      }
      return SubtractMotionResidual(head_, e->motion, x);
    }
    return InternalError("famc encoder: the residual coder asked for the residual of qAT " + std::to_string(qat) +
                         ", which it was not given");
  }
  void Discard(int qat) override {
    std::erase_if(entries_, [qat](const std::unique_ptr<Entry>& e) { return e->candidate.qat == qat; });
  }
  // The prediction and side bytes of a qAT already coded (nullptr if not).
  const PositionMatrix* Prediction(int qat) const {
    for (const auto& e : entries_)
      if (e->candidate.qat == qat) return &e->motion.prediction;
    return nullptr;
  }
  int64_t SideBytesAt(int qat) const {
    for (const auto& e : entries_)
      if (e->candidate.qat == qat) return e->candidate.side_bytes;
    return 0;
  }
  // The chunks and prediction of a qAT the coder chose (At() was called).
  StatusOr<FamcMotion> Take(int qat) {
    for (auto& e : entries_)
      if (e->candidate.qat == qat)
        return FamcMotion{std::move(e->motion.chunks), std::move(e->motion.prediction), {}, {}, {}};
    return InternalError("famc encoder: the residual coder chose qAT " + std::to_string(qat) +
                         " without coding the motion at it");
  }

 private:
  struct Entry {
    MotionCandidate candidate;
    FamcMotion motion;  // its residual is the candidate's
  };
  const FamcHead& head_;
  const FamcMotionOptions& options_;
  const int qweights_;
  const size_t header_bytes_;
  const bool keep_prediction_;
  Animation* const free_target_;
  bool target_freed_ = false;
  StageClock* clock_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

// One try of motion=rdo's search: the residual coded for real against the
// motion at `qat`.
struct RdoTrial {
  int qat = 0;
  ResidualChoice choice;
  double sse = 0;     // squared error of frames 1..F-1 as decoded, against the target
  int64_t bytes = 0;  // side bytes + the residual payload
};

// Squared error of frames 1..F-1 that the decoder rebuilds (prediction +
// residual) against the motion model's target (the input without global
// motion: the same error as the input against the output).
double TrialError(const Animation& target, const PositionMatrix& prediction, const SignalBlock& residual) {
  const int f_count = target.num_frames();
  if (f_count < 2) return 0;
  return (target.positions().bottomRows(f_count - 1) - prediction.bottomRows(f_count - 1) - residual).squaredNorm();
}

// motion=rdo (docs/motion.md): the residual coded for real against several
// motion models, and the one kept that costs least. A model is a cluster
// count K and a position qAT of the rdo ladder (affine steps
// diag0 / 2^qAT / sqrt(gain_k)). Cost:
//   - rate-targeted coders: the least error among the tries that meet the
//     target;
//   - the others: J = SSE + lambda bits, lambda = (ln 2 / 6) step^2 per bit
//     with the residual quantizer's step at the first try (ResidualEncoding::step; a uniform
//     quantizer's slope of error against rate, which at low rates is far
//     steeper than 2 ln 2 MSE: most levels are 0 there), or 2 ln 2 MSE
//     when the coder has no step.
// Tries, at the user's K: the qAT whose affine step matches the residual's
// (delta = the quantizer's step, from QuantizerStep on the residual at
// kRdoFirstQat without coding it; for a coder without one, the residual is
// coded at kRdoFirstQat (coarser by 3 while a target cannot pay for it) and
// delta = sqrt(12) x its RMS error): the affine coefficients then cost what
// the residual's do per bit. Then the best one's untried neighbour, coarser
// first, while the last try was the best, up to kRdoQatTrialsStep /
// kRdoQatTrialsTargeted tries in all. Then
// for a rate-targeted coder, one other cluster count at the best qAT:
// K' = round(kRdoFewerClusters K) when side information is more than
// kRdoSideHeavyShare of the best try's bytes (the affine chunk shrinks with
// K, the residual grows), else round(kRdoMoreClusters K); not when a
// partition was given or K comes from globalRMSE. The fixed-quantizer coders
// skip it: their step grows with the residual's range, so a coarser motion
// model costs them error at every rate (where every coder tried 0.4 K on
// the five sequences of configs/motion.json, no dct, lift, ld or lift-opt
// point kept it; pca kept it at 7 of 35).
constexpr int kRdoFirstQat = 14;
// Tries at the user's K: rate-targeted coders (their first try measures the
// error) and the others (QuantizerStep gives it for free).
constexpr int kRdoQatTrialsTargeted = 3;
constexpr int kRdoQatTrialsStep = 2;
constexpr double kRdoFewerClusters = 0.4;
constexpr double kRdoMoreClusters = 1.6;
constexpr double kRdoSideHeavyShare = 0.5;

// One motion model family of the search: a head (partition at one K) and
// its motion at any qAT.
struct RdoModel {
  FamcHead head;
  ResidualContext ctx;
  std::unique_ptr<FamcMotionCandidates> motion;
};

struct RdoPick {
  size_t model = 0;
  RdoTrial trial;
};

class RdoSearch {
 public:
  RdoSearch(const ResidualEncoder& residual, const ResidualContext& ctx) : residual_(residual) {
    samples_ = std::max<double>(1.0, 3.0 * ctx.num_vertices * (ctx.num_frames - 1.0));
  }

  // Codes at (model, qat); false when the target cannot be met there.
  StatusOr<bool> Attempt(std::vector<RdoModel>& models, size_t model, int qat) {
    RdoModel& m = models[model];
    ASSIGN_OR_RETURN(ResidualEncoder::CodedOrShortfall r, residual_.EncodeAt(m.ctx, qat, *m.motion));
    if (auto* s = std::get_if<BudgetShortfall>(&r)) {
      shortfall_ = std::move(*s);
      m.motion->Discard(qat);
      return false;
    }
    Entry e;
    e.model = model;
    e.trial.qat = qat;
    e.trial.choice = std::get<ResidualChoice>(std::move(r));
    const PositionMatrix* prediction = m.motion->Prediction(qat);
    if (!prediction) return InternalError("famc encoder: motion=rdo lost the prediction of qAT " + std::to_string(qat));
    e.trial.sse = TrialError(m.head.target, *prediction, e.trial.choice.encoding.reconstruction);
    e.side_bytes = m.motion->SideBytesAt(qat);
    e.trial.bytes = e.side_bytes + static_cast<int64_t>(e.trial.choice.encoding.bytes.size());
    if (entries_.empty()) {
      const double step = e.trial.choice.encoding.step;
      lambda_ = step > 0 ? std::log(2.0) / 6.0 * step * step : 2.0 * std::log(2.0) * e.trial.sse / samples_;
    }
    entries_.push_back(std::move(e));
    // Only the best so far keeps its prediction and reconstruction.
    const Entry* b = Best();
    for (Entry& u : entries_)
      if (&u != b && !u.discarded) {
        models[u.model].motion->Discard(u.trial.qat);
        u.trial.choice.encoding.reconstruction = SignalBlock();
        u.discarded = true;
      }
    return true;
  }
  bool Tried(size_t model, int qat) const {
    return std::any_of(entries_.begin(), entries_.end(),
                       [&](const Entry& e) { return e.model == model && e.trial.qat == qat; });
  }
  bool empty() const { return entries_.empty(); }
  size_t tries(size_t model) const {
    return static_cast<size_t>(
        std::count_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.model == model; }));
  }
  size_t best_model() const { return Best()->model; }
  int best_qat() const { return Best()->trial.qat; }
  bool last_is_best() const { return Best() == &entries_.back(); }
  const RdoTrial& last() const { return entries_.back().trial; }
  // Side bytes over all bytes (without frame 0) of the best try.
  double best_side_share() const {
    const Entry* b = Best();
    return b->trial.bytes > 0 ? static_cast<double>(b->side_bytes) / static_cast<double>(b->trial.bytes) : 0.0;
  }
  const std::optional<BudgetShortfall>& shortfall() const { return shortfall_; }
  double samples() const { return samples_; }
  RdoPick Take() {
    Entry* b = Best();
    return RdoPick{b->model, std::move(b->trial)};
  }

 private:
  struct Entry {
    size_t model = 0;
    RdoTrial trial;
    int64_t side_bytes = 0;
    bool discarded = false;
  };
  // lambda_ is set by the first try and kept: later tries never reorder the
  // earlier ones, so a try discarded as not the best stays so.
  double Cost(const Entry& e) const {
    if (residual_.RateTargeted()) return e.trial.sse;
    return e.trial.sse + lambda_ * 8.0 * static_cast<double>(e.trial.bytes);
  }
  const Entry* Best() const {
    const Entry* b = nullptr;
    for (const Entry& e : entries_)
      if (!b || Cost(e) < Cost(*b)) b = &e;
    return b;
  }
  Entry* Best() { return const_cast<Entry*>(static_cast<const RdoSearch*>(this)->Best()); }

  const ResidualEncoder& residual_;
  double samples_ = 1;
  double lambda_ = 0;  // per bit, of the first try (Cost)
  std::vector<Entry> entries_;
  std::optional<BudgetShortfall> shortfall_;  // of the last try that fell short
};

// The vertex-domain step of the residual of `t`: its quantizer's, else
// sqrt(12) x its RMS error (a uniform quantizer's step at that error).
double RdoTrialDelta(const RdoTrial& t, double samples) {
  const double step = t.choice.encoding.step;
  return step > 0 ? step : std::sqrt(12.0 * t.sse / samples);
}

// The qAT whose affine step delta = diag0 / 2^qAT is the residual's `delta`.
int RdoMatchedQat(const FamcHead& head, double delta) {
  if (!(delta > 0) || !(head.diag0 > 0)) return kMaxQat;
  return std::clamp(static_cast<int>(std::lround(std::log2(head.diag0 / delta))), kMinQat, kMaxQat);
}

// A residual coder without a motion model (UsesMotionModel false): frame 0,
// then the residual coder on x_t minus decoded frame 0.
StatusOr<EncoderOutput> EncodeWithoutMotion(const Animation& animation, const FamcMotionOptions& options,
                                            const ResidualEncoder& residual, const ResidualContext& ctx,
                                            const EncodeInputs& inputs) {
  EncoderOutput out;
  StageClock clock(&out.stages);
  ASSIGN_OR_RETURN(const VertexPositions frame0, EncodeKeyChunks(animation, options, &out.chunks));
  clock.Lap("frame0");
  const int f_count = animation.num_frames();
  PositionMatrix prediction = StaticPrediction(frame0, f_count);
  const BarycenterTrajectory zero = BarycenterTrajectory::Zero(f_count, 3);
  // Every qAT offers the same static residual, x_t - decoded frame 0
  // (famc_shared.h StaticPrediction), computed once.
  MotionCandidate still;
  still.side_bytes = SideBytes(inputs.container_header_bytes, out.chunks, {});
  if (f_count > 1) still.residual = animation.positions().bottomRows(f_count - 1) - prediction.bottomRows(f_count - 1);
  FixedMotionCandidates motion(std::move(still));
  ASSIGN_OR_RETURN(ResidualChoice choice, residual.Encode(ctx, options.qAT, motion));
  if (f_count > 1) out.chunks.push_back({ChunkType::kResidual, std::move(choice.encoding.bytes)});
  clock.Lap("residual");
  if (!inputs.reconstruction) return out;
  out.reconstruction = AssembleFamcReconstruction(frame0, std::move(prediction), choice.encoding.reconstruction, zero);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  return out;
}

}  // namespace

StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcMotionOptions& options,
                                   const ResidualEncoder& residual, const std::string& coder_name,
                                   const EncodeInputs& inputs) {
  // The table's ranges hold for options filled in code too.
  static const ParamTable<FamcMotionOptions> kMotionTable(FamcMotionParams());
  RETURN_IF_ERROR(kMotionTable.Check("famc", options));
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames();
  const int v_count = animation.num_vertices();
  if (static_cast<int64_t>(f_count) * v_count > kMaxStreamVertexFrames)
    return InvalidArgumentError("famc encoder: V x F = " + std::to_string(int64_t{f_count} * v_count) +
                                " above the stream limit " + std::to_string(kMaxStreamVertexFrames));
  ResidualContext ctx;
  ctx.num_vertices = v_count;
  ctx.num_frames = f_count;
  ctx.triangles = &animation.triangles();
  // motion=rdo measures every try's error from its reconstruction.
  ctx.reconstruction = inputs.reconstruction || options.motion == MotionMode::kRdo;
  if (!residual.UsesMotionModel()) {
    if (inputs.partition)
      return InvalidArgumentError("coder '" + coder_name + "' without a motion model has no motion partition to give");
    ASSIGN_OR_RETURN(const CsrAdjacency adjacency, BuildVertexAdjacency(animation.triangles(), v_count));
    ctx.vertex_adjacency = &adjacency;
    return EncodeWithoutMotion(animation, options, residual, ctx, inputs);
  }
  EncoderOutput out;
  StageClock clock(&out.stages);
  const int qweights = options.qWeights != 0 ? options.qWeights : residual.MatchedQweights();
  // Given up by its owner (EncodeInputs::consumable): the first head takes
  // it as its target, and `animation` is not read after that.
  Animation* const consumable = inputs.consumable == &animation ? inputs.consumable : nullptr;
  const AnimationMetadata metadata = animation.metadata();
  std::vector<RdoModel> models;
  // Adds a model: the first from the animation, another (another K) from
  // the first's head.
  auto add_model = [&](const FamcMotionOptions& model_options) -> Status {
    RdoModel m;
    if (models.empty()) {
      ASSIGN_OR_RETURN(m.head, EncodeHead(animation, model_options, inputs.partition, consumable, &clock));
    } else {
      ASSIGN_OR_RETURN(m.head, ResegmentHead(models[0].head, model_options, &clock));
    }
    models.push_back(std::move(m));
    RdoModel& added = models.back();
    added.ctx = ctx;
    added.ctx.triangles = &added.head.triangles;  // `animation` may be consumed by now
    added.ctx.vertex_adjacency = &added.head.vertex_adjacency;
    added.ctx.partition = &added.head.partition;
    // Without a reconstruction to build, under motion=famc, a coder that
    // codes one candidate leaves nothing that reads the target after it.
    const bool one_use = !ctx.reconstruction && options.motion == MotionMode::kFamc && residual.CodesOneCandidate();
    added.motion =
        std::make_unique<FamcMotionCandidates>(added.head, options, qweights, inputs.container_header_bytes,
                                               ctx.reconstruction, one_use ? &added.head.target : nullptr, &clock);
    return Status::Ok();
  };
  models.reserve(2);  // the contexts point into the heads: no reallocation
  RETURN_IF_ERROR(add_model(options));
  clock.Reserve({"weights", "prediction", "residual"});
  size_t chosen_model = 0;
  ResidualChoice choice;
  if (options.motion == MotionMode::kRdo) {
    RdoSearch search(residual, ctx);
    if (options.qAT != 0 || f_count == 1) {
      ASSIGN_OR_RETURN(const bool ok, search.Attempt(models, 0, options.qAT != 0 ? options.qAT : kRdoFirstQat));
      if (!ok) return InvalidArgumentError(search.shortfall()->message);
    } else {
      // A coder with a quantizer step gives it without coding (the step
      // hardly depends on qAT); the others are coded once to measure.
      int matched = 0;
      ASSIGN_OR_RETURN(MotionCandidate * probe, models[0].motion->At(kRdoFirstQat));
      const double step = f_count > 1 ? residual.QuantizerStep(probe->residual) : 0.0;
      if (step > 0) {
        matched = RdoMatchedQat(models[0].head, step);
        if (matched != kRdoFirstQat) models[0].motion->Discard(kRdoFirstQat);
      } else {
        int first = kRdoFirstQat;
        for (;;) {
          ASSIGN_OR_RETURN(const bool ok, search.Attempt(models, 0, first));
          if (ok || first == kMinQat) break;
          first = std::max(kMinQat, first - 3);
        }
        if (!search.empty()) matched = RdoMatchedQat(models[0].head, RdoTrialDelta(search.last(), search.samples()));
      }
      if (matched != 0) {
        if (!search.Tried(0, matched)) RETURN_IF_ERROR(search.Attempt(models, 0, matched).status());
        const size_t budget = static_cast<size_t>(step > 0 ? kRdoQatTrialsStep : kRdoQatTrialsTargeted);
        while (search.last_is_best() && search.tries(0) < budget) {
          const int b = search.best_qat();
          int next = 0;
          for (const int q : {b - 1, b + 1})
            if (next == 0 && q >= kMinQat && q <= kMaxQat && !search.Tried(0, q)) next = q;
          if (next == 0) break;
          ASSIGN_OR_RETURN(const bool ok, search.Attempt(models, 0, next));
          if (!ok) break;
        }
      }
      // One other cluster count for a rate-targeted coder: fewer when the
      // side information is most of the best try's stream (or nothing met
      // the target), else more.
      if (residual.RateTargeted() && !inputs.partition && options.clusters > 0) {
        const bool side_heavy = search.empty() || search.best_side_share() > kRdoSideHeavyShare;
        const int other =
            static_cast<int>(std::lround((side_heavy ? kRdoFewerClusters : kRdoMoreClusters) * options.clusters));
        const int current = models[0].head.partition.num_clusters;
        if (other >= 1 && other != current && other <= v_count && (side_heavy ? other < current : other > current)) {
          FamcMotionOptions other_options = options;
          other_options.clusters = other;
          clock.Lap("residual");  // the tries so far
          RETURN_IF_ERROR(add_model(other_options));
          RETURN_IF_ERROR(search.Attempt(models, 1, search.empty() ? kMinQat : search.best_qat()).status());
        }
      }
      if (search.empty())
        return InvalidArgumentError(search.shortfall()->message + " (motion=rdo also tried qAT " +
                                    std::to_string(kMinQat) + ", its coarsest, and " +
                                    std::to_string(models.back().head.partition.num_clusters) +
                                    " clusters: the smallest motion model it codes)");
    }
    RdoPick pick = search.Take();
    chosen_model = pick.model;
    choice = std::move(pick.trial.choice);
  } else {
    ASSIGN_OR_RETURN(choice, residual.Encode(models[0].ctx, options.qAT, *models[0].motion));
  }
  clock.Lap("residual");
  const FamcHead& head = models[chosen_model].head;
  ASSIGN_OR_RETURN(FamcMotion chosen, models[chosen_model].motion->Take(choice.qat));
  out.chunks = head.chunks;
  for (Chunk& c : chosen.chunks) out.chunks.push_back(std::move(c));
  if (f_count > 1) out.chunks.push_back({ChunkType::kResidual, std::move(choice.encoding.bytes)});
  if (!inputs.reconstruction) return out;
  out.reconstruction = AssembleFamcReconstruction(head.frame0, std::move(chosen.prediction),
                                                  choice.encoding.reconstruction, head.barycenters);
  out.reconstruction.set_triangles(head.triangles);
  out.reconstruction.mutable_metadata() = metadata;
  return out;
}

}  // namespace famc
