#include "codec/pipeline/baseline_adapter.h"

namespace famc {

StatusOr<EncoderOutput> BaselineOutput(StatusOr<BaselineEncoded> encoded) {
  if (!encoded.ok()) return encoded.status();
  EncoderOutput out;
  out.chunks.push_back({ChunkType::kConnectivity, std::move(encoded->connectivity)});
  out.chunks.push_back({ChunkType::kFrame0, std::move(encoded->frame0)});
  if (encoded->reconstruction.num_frames() > 1)
    out.chunks.push_back({ChunkType::kResidual, std::move(encoded->residual)});
  out.reconstruction = std::move(encoded->reconstruction);
  return out;
}

StatusOr<BaselineChunks> BaselineInput(const ParsedStream& stream) {
  static constexpr ChunkType kAllowed[] = {ChunkType::kConnectivity, ChunkType::kFrame0, ChunkType::kResidual};
  RETURN_IF_ERROR(CheckChunkTypes(stream, kAllowed));
  const StreamHeader& h = stream.header;
  ASSIGN_OR_RETURN(const ParsedChunk* conn, FindChunk(stream, ChunkType::kConnectivity, true));
  ASSIGN_OR_RETURN(const ParsedChunk* frame0, FindChunk(stream, ChunkType::kFrame0, true));
  ASSIGN_OR_RETURN(const ParsedChunk* res, FindChunk(stream, ChunkType::kResidual, h.num_frames > 1));
  if (h.num_frames == 1 && res) return CorruptStreamError(stream.Where(*res) + ": unexpected for a 1-frame stream");
  BaselineChunks c;
  c.name = stream.name;
  c.num_vertices = h.num_vertices;
  c.num_frames = h.num_frames;
  c.num_triangles = h.num_triangles;
  c.fps = h.fps;
  c.connectivity = conn->payload;
  c.where_connectivity = stream.Where(*conn);
  c.frame0 = frame0->payload;
  c.where_frame0 = stream.Where(*frame0);
  if (res) {
    c.residual = res->payload;
    c.where_residual = stream.Where(*res);
  }
  return c;
}

}  // namespace famc
