#include "codec/pipeline/famc_encoder.h"

#include <chrono>

#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_encoder.h"
#include "codec/mesh/adjacency.h"
#include "codec/pipeline/motion_coding.h"
#include "codec/residual/dct_encoder.h"
#include "codec/residual/lift_encoder.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"

namespace famc {
namespace {

// Appends the wall time since the last Lap (or construction) as one stage.
class StageClock {
 public:
  explicit StageClock(std::vector<StageTime>* stages) : stages_(stages) {}
  void Lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    stages_->push_back({name, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTime>* stages_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcOptions& options,
                                   FamcResidualMode mode, const Partition* given_partition) {
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames();
  const int v_count = animation.num_vertices();
  if (static_cast<int64_t>(f_count) * v_count > kMaxFamcSamples)
    return InvalidArgumentError("famc encoder: V x F = " + std::to_string(int64_t{f_count} * v_count) +
                                " above the stream limit " + std::to_string(kMaxFamcSamples));
  EncoderOutput out;
  StageClock clock(&out.stages);
  out.chunks.push_back({ChunkType::kConnectivity, EncodeConnectivity(animation.triangles())});

  // Frame 0 first: everything after predicts from its decoded version.
  KeyframeOptions kf_options;
  kf_options.quant_bits = options.qFrame0;
  ASSIGN_OR_RETURN(EncodedKeyframe kf, EncodeKeyframe(FramePositions(animation.frame(0)),
                                                      animation.triangles(), kf_options));
  out.chunks.push_back({ChunkType::kFrame0, std::move(kf.bytes)});
  clock.Lap("frame0");

  ASSIGN_OR_RETURN(EncodedGlobalMotion gm, EncodeGlobalMotion(FrameBarycenters(animation), options.qGlobal));
  out.chunks.push_back({ChunkType::kGlobalMotion, std::move(gm.bytes)});
  const BarycenterTrajectory& g = gm.decoded;
  const VertexPositions reference = FamcReferenceFrame(kf.reconstruction, g);

  // The target of the motion model: the input without the decoded global
  // motion, with frame 0 replaced by the reference the decoder has, so the
  // fitted transforms map exactly what both sides hold.
  Animation target = animation;
  RETURN_IF_ERROR(SubtractGlobalMotion(g, &target));
  target.frame(0) = reference;
  clock.Lap("global_motion");

  ASSIGN_OR_RETURN(const CsrAdjacency vertex_adjacency,
                   BuildVertexAdjacency(animation.triangles(), v_count));
  Partition partition;
  if (given_partition) {
    if (given_partition->num_vertices() != v_count)
      return InvalidArgumentError("famc encoder: partition has " +
                                  std::to_string(given_partition->num_vertices()) +
                                  " vertices, the animation " + std::to_string(v_count));
    RETURN_IF_ERROR(given_partition->Validate("partition"));
    partition = *given_partition;
  } else {
    SegmentationOptions seg;
    seg.target_clusters = options.clusters;
    seg.global_rmse = options.globalRMSE;
    ASSIGN_OR_RETURN(partition, SegmentMotion(target, vertex_adjacency, seg));
  }
  out.chunks.push_back({ChunkType::kPartition, EncodePartition(partition)});
  clock.Lap("segmentation");

  ASSIGN_OR_RETURN(const AffineMotion fitted, FitAffineMotion(target, partition));
  ASSIGN_OR_RETURN(const std::vector<ControlFrame> control, ComputeControlFrames(reference, partition));
  ASSIGN_OR_RETURN(EncodedAffine affine, EncodeAffineMotion(fitted, control, EffectiveQat(options, mode)));
  out.chunks.push_back({ChunkType::kAffine, std::move(affine.bytes)});
  clock.Lap("affine");

  ASSIGN_OR_RETURN(const CsrAdjacency cluster_adjacency, BuildClusterAdjacency(partition, vertex_adjacency));
  SkinningWeightOptions w_options;
  w_options.ratio_weights = options.ratioWeights;
  ASSIGN_OR_RETURN(const SkinningWeights solved,
                   ComputeSkinningWeights(reference, target, partition, cluster_adjacency,
                                          affine.decoded, w_options));
  ASSIGN_OR_RETURN(EncodedWeights weights, EncodeWeights(solved, partition, cluster_adjacency, options.qWeights));
  out.chunks.push_back({ChunkType::kWeights, std::move(weights.bytes)});
  clock.Lap("weights");

  ASSIGN_OR_RETURN(const PositionMatrix prediction,
                   PredictPositions(reference, affine.decoded, weights.decoded));
  clock.Lap("prediction");
  SignalBlock residual_rec;
  if (f_count > 1) {
    // Residuals of frames 1..F-1 (famc_shared.h).
    const SignalBlock residual =
        target.positions().bottomRows(f_count - 1) - prediction.bottomRows(f_count - 1);
    ResidualEncoding enc;
    if (mode == FamcResidualMode::kLift) {
      ASSIGN_OR_RETURN(enc, EncodeLiftResidual(residual, options.qCoord));
    } else {
      ASSIGN_OR_RETURN(enc, EncodeDctResidual(residual, options.qDCT));
    }
    out.chunks.push_back({ChunkType::kResidual, std::move(enc.bytes)});
    residual_rec = std::move(enc.reconstruction);
  }
  clock.Lap("residual");
  out.reconstruction = AssembleFamcReconstruction(kf.reconstruction, prediction, residual_rec, g);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  return out;
}

}  // namespace famc
