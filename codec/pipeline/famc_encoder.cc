#include "codec/pipeline/famc_encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_encoder.h"
#include "codec/ld/ld_encoder.h"
#include "codec/mesh/adjacency.h"
#include "codec/pipeline/motion_coding.h"
#include "codec/residual/dct_encoder.h"
#include "codec/residual/lift_encoder.h"
#include "codec/residual/lift_opt_encoder.h"
#include "codec/residual/pca_encoder.h"
#include "codec/residual/residual_quantizer.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"

namespace famc {
namespace {

// Adds the wall time since the last Lap (or construction) to the stage
// `name`: a stage that runs in both passes of a rate-targeted encode is
// reported once, with the time of both.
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

 private:
  std::vector<StageTime>* stages_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};


// What every pass shares: frame 0, global motion, the motion model's target
// and the partition (the segmentation runs once per encode).
struct FamcHead {
  std::vector<Chunk> chunks;  // connectivity, frame 0, global motion, partition
  TriangleMatrix triangles;
  VertexPositions frame0;     // decoded
  BarycenterTrajectory barycenters;  // decoded
  VertexPositions reference;
  Animation target;           // input minus decoded global motion, frame 0 = reference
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
  SignalBlock residual;       // (F-1) x 3V; empty when F = 1
};

// Appends the connectivity and frame-0 chunks; returns decoded frame 0.
StatusOr<VertexPositions> EncodeKeyChunks(const Animation& animation, const FamcOptions& options,
                                          std::vector<Chunk>* chunks) {
  chunks->push_back({ChunkType::kConnectivity, EncodeConnectivity(animation.triangles())});
  KeyframeOptions kf_options;
  kf_options.quant_bits = options.qFrame0;
  ASSIGN_OR_RETURN(EncodedKeyframe kf, EncodeKeyframe(FramePositions(animation.frame(0)),
                                                      animation.triangles(), kf_options));
  chunks->push_back({ChunkType::kFrame0, std::move(kf.bytes)});
  return std::move(kf.reconstruction);
}

StatusOr<FamcHead> EncodeHead(const Animation& animation, const FamcOptions& options,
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
      return InvalidArgumentError("famc encoder: partition has " +
                                  std::to_string(given_partition->num_vertices()) +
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

StatusOr<FamcMotion> EncodeMotion(const FamcHead& h, const FamcOptions& options, int qat, int qweights,
                                  StageClock* clock) {
  FamcMotion m;
  ASSIGN_OR_RETURN(EncodedAffine affine, EncodeAffineMotion(h.fitted, h.control, qat));
  m.chunks.push_back({ChunkType::kAffine, std::move(affine.bytes)});
  clock->Lap("affine");
  const CsrAdjacency& cluster_adjacency = h.cluster_adjacency;
  SkinningWeightOptions w_options;
  w_options.ratio_weights = options.ratioWeights;
  ASSIGN_OR_RETURN(const SkinningWeights solved,
                   ComputeSkinningWeights(h.reference, h.target, h.partition, cluster_adjacency,
                                          affine.decoded, w_options));
  ASSIGN_OR_RETURN(EncodedWeights weights,
                   EncodeWeights(solved, h.partition, cluster_adjacency, qweights));
  m.chunks.push_back({ChunkType::kWeights, std::move(weights.bytes)});
  clock->Lap("weights");
  ASSIGN_OR_RETURN(m.prediction, PredictPositions(h.reference, affine.decoded, weights.decoded));
  const int f_count = h.target.num_frames();
  // Residuals of frames 1..F-1 (famc_shared.h).
  if (f_count > 1)
    m.residual = h.target.positions().bottomRows(f_count - 1) - m.prediction.bottomRows(f_count - 1);
  clock->Lap("prediction");
  return m;
}

LdParams LdParamsOf(const FamcOptions& o) {
  LdParams p;
  p.qLD = o.qLD;
  p.layers = o.ldLayers;
  p.p_distance = o.ldP;
  p.b_levels = o.ldB;
  p.predictor = static_cast<LdPredictor>(o.ldPred);
  return p;
}

// ld without a motion model (skinning = 0): frame 0, then LD on x_t minus
// decoded frame 0 (famc_shared.h StaticPrediction).
StatusOr<EncoderOutput> EncodeWithoutMotion(const Animation& animation, const FamcOptions& options) {
  EncoderOutput out;
  StageClock clock(&out.stages);
  ASSIGN_OR_RETURN(const VertexPositions frame0, EncodeKeyChunks(animation, options, &out.chunks));
  clock.Lap("frame0");
  const int f_count = animation.num_frames();
  const PositionMatrix prediction = StaticPrediction(frame0, f_count);
  const BarycenterTrajectory zero = BarycenterTrajectory::Zero(f_count, 3);
  SignalBlock residual_rec;
  if (f_count > 1) {
    const SignalBlock residual = animation.positions().bottomRows(f_count - 1) - prediction.bottomRows(f_count - 1);
    ASSIGN_OR_RETURN(ResidualEncoding enc, EncodeLdResidual(residual, animation.triangles(), LdParamsOf(options)));
    out.chunks.push_back({ChunkType::kResidual, std::move(enc.bytes)});
    residual_rec = std::move(enc.reconstruction);
  }
  clock.Lap("residual");
  out.reconstruction = AssembleFamcReconstruction(frame0, prediction, residual_rec, zero);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  return out;
}

// Residual bytes left by a rate target once everything else is counted.
StatusOr<int64_t> ResidualBudget(const FamcOptions& options, FamcResidualMode mode, const FamcHead& h,
                                 const FamcMotion& m, size_t container_header_bytes, int qat) {
  const int v_count = h.target.num_vertices(), f_count = h.target.num_frames();
  const double target = TargetBytes(options, v_count, f_count);
  // Header, framing of every chunk (the residual's too), side information.
  double side = static_cast<double>(container_header_bytes + kChunkFramingBytes * (h.chunks.size() + m.chunks.size() + 1));
  for (const std::vector<Chunk>* list : {&h.chunks, &m.chunks})
    for (const Chunk& c : *list)
      if (ChunkRateCategory(c.type) != RateCategory::kFrame0) side += static_cast<double>(c.payload.size());
  const double budget = std::floor(target - side);
  if (budget < 1) {
    const double kbps_per_byte = 8.0 * kTargetFps / (1024.0 * f_count);
    const double bpvf_per_byte = 8.0 / (static_cast<double>(v_count) * f_count);
    return InvalidArgumentError(
        std::string(mode == FamcResidualMode::kPca ? "pca" : "lift-opt") + ": target " +
        std::to_string(target * kbps_per_byte) + " kbps (" + std::to_string(target * bpvf_per_byte) +
        " bpvf, " + std::to_string(static_cast<int64_t>(target)) +
        " bytes without frame 0) leaves nothing for the residual: the side information (header, global motion, "
        "partition, affine at qAT=" + std::to_string(qat) + ", weights) alone is " +
        std::to_string(static_cast<int64_t>(side)) + " bytes (" + std::to_string(side * kbps_per_byte) +
        " kbps); raise the target or lower clusters/qAT");
  }
  return static_cast<int64_t>(budget);
}

// lift-opt only: `preview` (LiftOptParams), `state` resumed and replaced by
// this call's rate-control state; `complete` false for a preview that
// stopped early (empty bytes).
struct LiftOptResume {
  bool preview = false;
  LiftOptRateHint state;
  bool complete = true;
};
// consume: lift-opt may transform `residual` in place (the caller needs it
// no more); the other modes leave it as it is.
StatusOr<ResidualEncoding> EncodeResidual(const FamcOptions& options, FamcResidualMode mode,
                                          SignalBlock& residual, const FamcHead& h, int64_t budget,
                                          LiftOptResume* resume, bool consume = false) {
  const Partition& partition = h.partition;
  switch (mode) {
    case FamcResidualMode::kLift: return EncodeLiftResidual(residual, options.qCoord, &h.vertex_adjacency);
    case FamcResidualMode::kDct: return EncodeDctResidual(residual, options.qDCT, &h.vertex_adjacency);
    case FamcResidualMode::kPca: {
      PcaParams p;
      p.budget_bytes = budget;
      return EncodePcaResidual(residual, partition.cluster_of_vertex, partition.num_clusters, p);
    }
    case FamcResidualMode::kLd: return EncodeLdResidual(residual, h.triangles, LdParamsOf(options));
    case FamcResidualMode::kLiftOpt: {
      LiftOptParams p;
      p.budget_bytes = budget;
      p.allocate = options.allocate != 0;
      p.spatial = &h.vertex_adjacency;
      p.hint = resume->state;
      p.preview = resume->preview;
      LiftOptReport report;
      ASSIGN_OR_RETURN(ResidualEncoding enc, consume ? EncodeLiftOptResidual(std::move(residual), p, &report)
                                                     : EncodeLiftOptResidual(residual, p, &report));
      resume->state = report.hint;
      resume->complete = report.complete;
      return enc;
    }
  }
  return InternalError("famc encoder: unknown residual mode");
}

// Mean over x, y, z of the residual's component range, and the RMS error of
// its reconstruction (MatchedQatForError's inputs).
std::pair<double, double> RangeAndError(const SignalBlock& residual, const SignalBlock& reconstruction) {
  double range = 0;
  for (int j = 0; j < 3; ++j) {
    const StridedValues v = ComponentValues(residual, j);
    double lo = v[0], hi = v[0];
    for (size_t i = 1; i < v.count; ++i) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    range += (hi - lo) / 3.0;
  }
  const double mse = (reconstruction - residual).squaredNorm() / static_cast<double>(residual.size());
  return {range, std::sqrt(mse)};
}

}  // namespace

StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcOptions& options,
                                   FamcResidualMode mode, const EncodeInputs& inputs) {
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames();
  const int v_count = animation.num_vertices();
  if (static_cast<int64_t>(f_count) * v_count > kMaxFamcSamples)
    return InvalidArgumentError("famc encoder: V x F = " + std::to_string(int64_t{f_count} * v_count) +
                                " above the stream limit " + std::to_string(kMaxFamcSamples));
  if (mode == FamcResidualMode::kLd && options.skinning == 0) return EncodeWithoutMotion(animation, options);
  EncoderOutput out;
  StageClock clock(&out.stages);
  ASSIGN_OR_RETURN(const FamcHead head, EncodeHead(animation, options, inputs.partition, &clock));

  // One attempt: motion at `qat`, then the residual in what the target leaves.
  struct Attempt {
    FamcMotion motion;
    ResidualEncoding residual;
    int64_t budget = 0;
    LiftOptResume resume;  // lift-opt: complete = false for a preview
  };
  // consume: the attempt's residual is not needed after its coding (a
  // matched qAT's; the probe's may be coded again, and gives its error).
  auto attempt_at = [&](int qat, bool preview, bool consume) -> StatusOr<Attempt> {
    Attempt a;
    ASSIGN_OR_RETURN(a.motion, EncodeMotion(head, options, qat, EffectiveQweights(options, mode), &clock));
    if (f_count > 1) {
      if (IsRateTargeted(mode)) {
        ASSIGN_OR_RETURN(a.budget, ResidualBudget(options, mode, head, a.motion, inputs.container_header_bytes, qat));
      }
      a.resume.preview = preview;
      ASSIGN_OR_RETURN(a.residual,
                       EncodeResidual(options, mode, a.motion.residual, head, a.budget, &a.resume, consume));
    }
    clock.Lap("residual");
    return a;
  };
  StatusOr<Attempt> best = InternalError("famc encoder: no attempt");
  if (!IsRateTargeted(mode) || options.qAT != 0 || f_count == 1) {
    best = attempt_at(EffectiveQat(options, mode), false, false);
  } else {
    // Probe at kProbeQat; a target too low for its side information is
    // retried with coarser motion (kMinProbeQat at the least).
    // lift-opt previews the probe (LiftOptParams::preview): its error picks
    // the matched qAT, and it is coded in full only if it stands.
    int probe = kProbeQat;
    best = attempt_at(probe, mode == FamcResidualMode::kLiftOpt, false);
    while (!best.ok() && best.status().code() == StatusCode::kInvalidArgument && probe - 2 >= kMinProbeQat) {
      probe -= 2;
      best = attempt_at(probe, false, false);
    }
    if (!best.ok()) return best.status();
    if (probe == kProbeQat) {
      const auto [range, error] = RangeAndError(best->motion.residual, best->residual.reconstruction);
      // The matched qAT, or the finest one below it whose side information
      // the target still pays for; none: the probe stands.
      for (int qat = MatchedQatForError(range, error); qat > probe; --qat) {
        StatusOr<Attempt> matched = attempt_at(qat, false, true);
        if (matched.ok()) {
          best = std::move(matched);
          break;
        }
        if (matched.status().code() != StatusCode::kInvalidArgument) return matched.status();
      }
      if (!best->resume.complete) {
        // The probe stands: code it, resuming the preview's search.
        best->resume.preview = false;
        ASSIGN_OR_RETURN(best->residual, EncodeResidual(options, mode, best->motion.residual, head, best->budget,
                                                        &best->resume, /*consume=*/true));
        clock.Lap("residual");
      }
    }
  }
  if (!best.ok()) return best.status();
  FamcMotion& motion = best->motion;
  ResidualEncoding& enc = best->residual;
  out.chunks = head.chunks;
  for (Chunk& c : motion.chunks) out.chunks.push_back(std::move(c));
  if (f_count > 1) out.chunks.push_back({ChunkType::kResidual, std::move(enc.bytes)});
  out.reconstruction =
      AssembleFamcReconstruction(head.frame0, motion.prediction, enc.reconstruction, head.barycenters);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  return out;
}

}  // namespace famc
