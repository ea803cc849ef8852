#include "codec/pipeline/famc_encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <memory>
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
};

// The per-qAT part: affine motion, weights, prediction and the residual.
struct FamcMotion {
  std::vector<Chunk> chunks;  // affine, weights
  PositionMatrix prediction;
  SignalBlock residual;  // (F-1) x 3V; empty when F = 1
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

StatusOr<FamcHead> EncodeHead(const Animation& animation, const FamcMotionOptions& options,
                              const Partition* given_partition, StageClock* clock) {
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
  h.target = animation;
  RETURN_IF_ERROR(SubtractGlobalMotion(h.barycenters, &h.target));
  h.target.frame(0) = h.reference;
  clock->Lap("global_motion");
  ASSIGN_OR_RETURN(h.vertex_adjacency, BuildVertexAdjacency(animation.triangles(), v_count));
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
    ASSIGN_OR_RETURN(h.partition, SegmentMotion(h.target, h.vertex_adjacency, seg));
  }
  h.chunks.push_back({ChunkType::kPartition, EncodePartition(h.partition)});
  clock->Lap("segmentation");
  ASSIGN_OR_RETURN(h.fitted, FitAffineMotion(h.target, h.partition));
  ASSIGN_OR_RETURN(h.control, ComputeControlFrames(h.reference, h.partition));
  ASSIGN_OR_RETURN(h.cluster_adjacency, BuildClusterAdjacency(h.partition, h.vertex_adjacency));
  clock->Lap("affine");
  return h;
}

StatusOr<FamcMotion> EncodeMotion(const FamcHead& h, const FamcMotionOptions& options, int qat, int qweights,
                                  StageClock* clock) {
  FamcMotion m;
  ASSIGN_OR_RETURN(EncodedAffine affine, EncodeAffineMotion(h.fitted, h.control, qat));
  m.chunks.push_back({ChunkType::kAffine, std::move(affine.bytes)});
  clock->Lap("affine");
  const CsrAdjacency& cluster_adjacency = h.cluster_adjacency;
  SkinningWeightOptions w_options;
  w_options.ratio_weights = options.ratioWeights;
  ASSIGN_OR_RETURN(const SkinningWeights solved, ComputeSkinningWeights(h.reference, h.target, h.partition,
                                                                        cluster_adjacency, affine.decoded, w_options));
  ASSIGN_OR_RETURN(EncodedWeights weights, EncodeWeights(solved, h.partition, cluster_adjacency, qweights));
  m.chunks.push_back({ChunkType::kWeights, std::move(weights.bytes)});
  clock->Lap("weights");
  ASSIGN_OR_RETURN(m.prediction, PredictPositions(h.reference, affine.decoded, weights.decoded));
  const int f_count = h.target.num_frames();
  // Residuals of frames 1..F-1 (famc_shared.h).
  if (f_count > 1) m.residual = h.target.positions().bottomRows(f_count - 1) - m.prediction.bottomRows(f_count - 1);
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
  FamcMotionCandidates(const FamcHead& head, const FamcMotionOptions& options, int qweights,
                       size_t container_header_bytes, StageClock* clock)
      : head_(head), options_(options), qweights_(qweights), header_bytes_(container_header_bytes), clock_(clock) {}

  StatusOr<MotionCandidate*> At(int qat) override {
    if (qat < kMinQat || qat > kMaxQat)
      return InternalError("famc encoder: the residual coder asked for qAT " + std::to_string(qat) + " outside [" +
                           std::to_string(kMinQat) + ", " + std::to_string(kMaxQat) + "]");
    for (const auto& e : entries_)
      if (e->candidate.qat == qat) return &e->candidate;
    clock_->Lap("residual");  // the residual coder's time before this call
    ASSIGN_OR_RETURN(FamcMotion m, EncodeMotion(head_, options_, qat, qweights_, clock_));
    auto e = std::make_unique<Entry>();
    e->candidate.qat = qat;
    e->candidate.side_bytes = SideBytes(header_bytes_, head_.chunks, m.chunks);
    e->candidate.residual = std::move(m.residual);
    e->chunks = std::move(m.chunks);
    e->prediction = std::move(m.prediction);
    entries_.push_back(std::move(e));
    return &entries_.back()->candidate;
  }
  void Discard(int qat) override {
    std::erase_if(entries_, [qat](const std::unique_ptr<Entry>& e) { return e->candidate.qat == qat; });
  }
  // The chunks and prediction of a qAT the coder chose (At() was called).
  StatusOr<FamcMotion> Take(int qat) {
    for (auto& e : entries_)
      if (e->candidate.qat == qat) return FamcMotion{std::move(e->chunks), std::move(e->prediction), {}};
    return InternalError("famc encoder: the residual coder chose qAT " + std::to_string(qat) +
                         " without coding the motion at it");
  }

 private:
  struct Entry {
    MotionCandidate candidate;
    std::vector<Chunk> chunks;
    PositionMatrix prediction;
  };
  const FamcHead& head_;
  const FamcMotionOptions& options_;
  const int qweights_;
  const size_t header_bytes_;
  StageClock* clock_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

// Without a motion model: every qAT offers the same static residual,
// x_t - decoded frame 0 (famc_shared.h StaticPrediction), computed once.
class StaticMotionCandidates final : public MotionCandidates {
 public:
  StaticMotionCandidates(const Animation& animation, const PositionMatrix& prediction, int64_t side_bytes) {
    const int f_count = animation.num_frames();
    candidate_.side_bytes = side_bytes;
    if (f_count > 1)
      candidate_.residual = animation.positions().bottomRows(f_count - 1) - prediction.bottomRows(f_count - 1);
  }
  StatusOr<MotionCandidate*> At(int qat) override {
    candidate_.qat = qat;
    return &candidate_;
  }
  void Discard(int) override {}

 private:
  MotionCandidate candidate_;
};

// A residual coder without a motion model (UsesMotionModel false): frame 0,
// then the residual coder on x_t minus decoded frame 0.
StatusOr<EncoderOutput> EncodeWithoutMotion(const Animation& animation, const FamcMotionOptions& options,
                                            const ResidualEncoder& residual, const ResidualContext& ctx,
                                            size_t container_header_bytes) {
  EncoderOutput out;
  StageClock clock(&out.stages);
  ASSIGN_OR_RETURN(const VertexPositions frame0, EncodeKeyChunks(animation, options, &out.chunks));
  clock.Lap("frame0");
  const int f_count = animation.num_frames();
  const PositionMatrix prediction = StaticPrediction(frame0, f_count);
  const BarycenterTrajectory zero = BarycenterTrajectory::Zero(f_count, 3);
  StaticMotionCandidates motion(animation, prediction, SideBytes(container_header_bytes, out.chunks, {}));
  ASSIGN_OR_RETURN(ResidualChoice choice, residual.Encode(ctx, options.qAT, motion));
  if (f_count > 1) out.chunks.push_back({ChunkType::kResidual, std::move(choice.encoding.bytes)});
  clock.Lap("residual");
  out.reconstruction = AssembleFamcReconstruction(frame0, prediction, choice.encoding.reconstruction, zero);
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
  if (!residual.UsesMotionModel()) {
    if (inputs.partition)
      return InvalidArgumentError("coder '" + coder_name + "' without a motion model has no motion partition to give");
    ASSIGN_OR_RETURN(const CsrAdjacency adjacency, BuildVertexAdjacency(animation.triangles(), v_count));
    ctx.vertex_adjacency = &adjacency;
    return EncodeWithoutMotion(animation, options, residual, ctx, inputs.container_header_bytes);
  }
  EncoderOutput out;
  StageClock clock(&out.stages);
  ASSIGN_OR_RETURN(const FamcHead head, EncodeHead(animation, options, inputs.partition, &clock));
  clock.Reserve({"weights", "prediction", "residual"});
  ctx.vertex_adjacency = &head.vertex_adjacency;
  ctx.partition = &head.partition;
  const int qweights = options.qWeights != 0 ? options.qWeights : residual.MatchedQweights();
  FamcMotionCandidates motion(head, options, qweights, inputs.container_header_bytes, &clock);
  ASSIGN_OR_RETURN(ResidualChoice choice, residual.Encode(ctx, options.qAT, motion));
  clock.Lap("residual");
  ASSIGN_OR_RETURN(FamcMotion chosen, motion.Take(choice.qat));
  out.chunks = head.chunks;
  for (Chunk& c : chosen.chunks) out.chunks.push_back(std::move(c));
  if (f_count > 1) out.chunks.push_back({ChunkType::kResidual, std::move(choice.encoding.bytes)});
  out.reconstruction =
      AssembleFamcReconstruction(head.frame0, chosen.prediction, choice.encoding.reconstruction, head.barycenters);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  return out;
}

}  // namespace famc
