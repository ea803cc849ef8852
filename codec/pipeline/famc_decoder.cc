#include "codec/pipeline/famc_decoder.h"

#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_decoder.h"
#include "codec/mesh/adjacency.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/motion_coding.h"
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

StatusOr<Animation> DecodeFamc(const ParsedStream& stream, const ResidualDecoder& residual_decoder,
                               const PartialDecode& partial) {
  const bool motion_model = residual_decoder.UsesMotionModel();
  static constexpr ChunkType kWithMotion[] = {ChunkType::kConnectivity, ChunkType::kFrame0, ChunkType::kGlobalMotion,
                                              ChunkType::kPartition,    ChunkType::kAffine, ChunkType::kWeights,
                                              ChunkType::kResidual};
  static constexpr ChunkType kWithoutMotion[] = {ChunkType::kConnectivity, ChunkType::kFrame0, ChunkType::kResidual};
  if (motion_model) {
    RETURN_IF_ERROR(CheckChunkTypes(stream, kWithMotion));
  } else {
    RETURN_IF_ERROR(CheckChunkTypes(stream, kWithoutMotion));
  }
  if (!partial.is_default() && !residual_decoder.DecodesPartially())
    return InternalError(stream.name + ": partial decode of a stream whose residual coder has none");
  const StreamHeader& h = stream.header;
  const int f_count = h.num_frames, v_count = h.num_vertices;
  if (f_count < 1 || v_count < 1 || static_cast<int64_t>(f_count) * v_count > kMaxStreamVertexFrames)
    return CorruptStreamError(stream.name + ": header: V x F = " + std::to_string(v_count) + " x " +
                              std::to_string(f_count) + " outside [1, " + std::to_string(kMaxStreamVertexFrames) + "]");
  ASSIGN_OR_RETURN(const ParsedChunk* conn, FindChunk(stream, ChunkType::kConnectivity, true));
  ASSIGN_OR_RETURN(const ParsedChunk* frame0, FindChunk(stream, ChunkType::kFrame0, true));
  ASSIGN_OR_RETURN(const ParsedChunk* res, FindChunk(stream, ChunkType::kResidual, f_count > 1));
  if (f_count == 1 && res) return CorruptStreamError(stream.Where(*res) + ": unexpected for a 1-frame stream");

  ASSIGN_OR_RETURN(TriangleMatrix triangles,
                   DecodeConnectivity(conn->payload, v_count, h.num_triangles, stream.Where(*conn)));
  ASSIGN_OR_RETURN(const FramePositions f0, DecodeKeyframe(frame0->payload, v_count, triangles, stream.Where(*frame0)));
  auto vertex_adjacency = BuildVertexAdjacency(triangles, v_count);
  RETURN_IF_ERROR(AsCorrupt(vertex_adjacency.status(), stream.Where(*conn)));

  // The residual first: its decoder checks its payload against the block it
  // declares before it allocates, while the static prediction and the zero
  // barycenters (no motion model) are F-sized whatever the bytes.
  Partition partition;
  if (motion_model) {
    ASSIGN_OR_RETURN(const ParsedChunk* part, FindChunk(stream, ChunkType::kPartition, true));
    ASSIGN_OR_RETURN(partition, DecodePartition(part->payload, v_count, stream.Where(*part)));
  }
  SignalBlock residual;
  if (f_count > 1) {
    const int rows = f_count - 1, cols = 3 * v_count;
    const std::string where = stream.Where(*res);
    ResidualContext ctx;
    ctx.num_vertices = v_count;
    ctx.num_frames = f_count;
    ctx.triangles = &triangles;
    ctx.vertex_adjacency = &*vertex_adjacency;
    ctx.partition = motion_model ? &partition : nullptr;
    StatusOr<SignalBlock> decoded = residual_decoder.Decode(res->payload, ctx, where, partial);
    if (decoded.ok() && (decoded->rows() != rows || decoded->cols() != cols))
      return InternalError(where + ": the residual decoder returned " + std::to_string(decoded->rows()) + " x " +
                           std::to_string(decoded->cols()) + ", not " + std::to_string(rows) + " x " +
                           std::to_string(cols));
    ASSIGN_OR_RETURN(residual, std::move(decoded));
  }

  // Without a motion model the prediction of every frame is frame 0 itself
  // (famc_shared.h), and there is no global motion.
  PositionMatrix prediction;
  BarycenterTrajectory g;
  if (motion_model) {
    ASSIGN_OR_RETURN(const ParsedChunk* global, FindChunk(stream, ChunkType::kGlobalMotion, true));
    ASSIGN_OR_RETURN(const ParsedChunk* part, FindChunk(stream, ChunkType::kPartition, true));
    ASSIGN_OR_RETURN(const ParsedChunk* affine, FindChunk(stream, ChunkType::kAffine, true));
    ASSIGN_OR_RETURN(const ParsedChunk* wchunk, FindChunk(stream, ChunkType::kWeights, true));
    ASSIGN_OR_RETURN(g, DecodeGlobalMotion(global->payload, f_count, stream.Where(*global)));
    const VertexPositions reference = FamcReferenceFrame(f0, g);
    auto control = ComputeControlFrames(reference, partition);
    RETURN_IF_ERROR(AsCorrupt(control.status(), stream.Where(*part)));
    ASSIGN_OR_RETURN(const AffineMotion motion,
                     DecodeAffineMotion(affine->payload, *control, f_count, stream.Where(*affine)));
    auto cluster_adjacency = BuildClusterAdjacency(partition, *vertex_adjacency);
    RETURN_IF_ERROR(AsCorrupt(cluster_adjacency.status(), stream.Where(*part)));
    ASSIGN_OR_RETURN(const SkinningWeights weights,
                     DecodeWeights(wchunk->payload, partition, *cluster_adjacency, stream.Where(*wchunk)));
    auto predicted = PredictPositions(reference, motion, weights);
    RETURN_IF_ERROR(AsCorrupt(predicted.status(), stream.Where(*wchunk)));
    prediction = std::move(predicted).value();
  } else {
    g = BarycenterTrajectory::Zero(f_count, 3);
    prediction = StaticPrediction(f0, f_count);
  }

  Animation out = AssembleFamcReconstruction(f0, std::move(prediction), residual, g);
  residual = SignalBlock();
  if (!out.positions().allFinite()) return CorruptStreamError(stream.name + ": decoded positions are not finite");
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = h.fps;
  return out;
}

}  // namespace famc
