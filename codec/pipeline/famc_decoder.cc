#include "codec/pipeline/famc_decoder.h"

#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_decoder.h"
#include "codec/mesh/adjacency.h"
#include "codec/pipeline/motion_coding.h"
#include "codec/residual/dct_decoder.h"
#include "codec/residual/lift_decoder.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"

namespace famc {
namespace {

// Errors of a stage that is not itself a stream parser (a helper fed with
// decoded values) become kCorruptStream naming the chunk.
Status AsCorrupt(const Status& s, const std::string& where) {
  if (s.ok()) return s;
  return CorruptStreamError(where + ": " + s.message());
}

}  // namespace

StatusOr<Animation> DecodeFamc(const ParsedStream& stream, FamcResidualMode mode) {
  static constexpr ChunkType kAllowed[] = {ChunkType::kConnectivity, ChunkType::kFrame0,
                                           ChunkType::kGlobalMotion, ChunkType::kPartition,
                                           ChunkType::kAffine,       ChunkType::kWeights,
                                           ChunkType::kResidual};
  RETURN_IF_ERROR(CheckChunkTypes(stream, kAllowed));
  const StreamHeader& h = stream.header;
  const int f_count = h.num_frames, v_count = h.num_vertices;
  if (f_count < 1 || v_count < 1 || static_cast<int64_t>(f_count) * v_count > kMaxFamcSamples)
    return CorruptStreamError(stream.name + ": header: V x F = " + std::to_string(v_count) + " x " +
                              std::to_string(f_count) + " outside [1, " + std::to_string(kMaxFamcSamples) + "]");
  ASSIGN_OR_RETURN(const ParsedChunk* conn, FindChunk(stream, ChunkType::kConnectivity, true));
  ASSIGN_OR_RETURN(const ParsedChunk* frame0, FindChunk(stream, ChunkType::kFrame0, true));
  ASSIGN_OR_RETURN(const ParsedChunk* global, FindChunk(stream, ChunkType::kGlobalMotion, true));
  ASSIGN_OR_RETURN(const ParsedChunk* part, FindChunk(stream, ChunkType::kPartition, true));
  ASSIGN_OR_RETURN(const ParsedChunk* affine, FindChunk(stream, ChunkType::kAffine, true));
  ASSIGN_OR_RETURN(const ParsedChunk* wchunk, FindChunk(stream, ChunkType::kWeights, true));
  ASSIGN_OR_RETURN(const ParsedChunk* res, FindChunk(stream, ChunkType::kResidual, f_count > 1));
  if (f_count == 1 && res)
    return CorruptStreamError(stream.Where(*res) + ": unexpected for a 1-frame stream");

  ASSIGN_OR_RETURN(TriangleMatrix triangles,
                   DecodeConnectivity(conn->payload, v_count, h.num_triangles, stream.Where(*conn)));
  ASSIGN_OR_RETURN(const FramePositions f0,
                   DecodeKeyframe(frame0->payload, v_count, triangles, stream.Where(*frame0)));
  ASSIGN_OR_RETURN(const BarycenterTrajectory g,
                   DecodeGlobalMotion(global->payload, f_count, stream.Where(*global)));
  const VertexPositions reference = FamcReferenceFrame(f0, g);

  auto vertex_adjacency = BuildVertexAdjacency(triangles, v_count);
  RETURN_IF_ERROR(AsCorrupt(vertex_adjacency.status(), stream.Where(*conn)));
  ASSIGN_OR_RETURN(const Partition partition, DecodePartition(part->payload, v_count, stream.Where(*part)));
  auto control = ComputeControlFrames(reference, partition);
  RETURN_IF_ERROR(AsCorrupt(control.status(), stream.Where(*part)));
  ASSIGN_OR_RETURN(const AffineMotion motion,
                   DecodeAffineMotion(affine->payload, *control, f_count, stream.Where(*affine)));
  auto cluster_adjacency = BuildClusterAdjacency(partition, *vertex_adjacency);
  RETURN_IF_ERROR(AsCorrupt(cluster_adjacency.status(), stream.Where(*part)));
  ASSIGN_OR_RETURN(const SkinningWeights weights,
                   DecodeWeights(wchunk->payload, partition, *cluster_adjacency, stream.Where(*wchunk)));
  auto prediction = PredictPositions(reference, motion, weights);
  RETURN_IF_ERROR(AsCorrupt(prediction.status(), stream.Where(*wchunk)));

  SignalBlock residual;
  if (f_count > 1) {
    if (mode == FamcResidualMode::kLift) {
      ASSIGN_OR_RETURN(residual, DecodeLiftResidual(res->payload, f_count - 1, 3 * v_count, stream.Where(*res)));
    } else {
      ASSIGN_OR_RETURN(residual, DecodeDctResidual(res->payload, f_count - 1, 3 * v_count, stream.Where(*res)));
    }
  }
  Animation out = AssembleFamcReconstruction(f0, *prediction, residual, g);
  if (!out.positions().allFinite())
    return CorruptStreamError(stream.name + ": decoded positions are not finite");
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = h.fps;
  return out;
}

}  // namespace famc
