#include "codec/pipeline/none_decoder.h"

#include <bit>
#include <cmath>

namespace famc {
namespace {

uint32_t LoadU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

Status CheckLength(const ParsedStream& s, const ParsedChunk& c, uint64_t expected, const std::string& what) {
  if (c.payload.size() != expected)
    return CorruptStreamError(s.Where(c) + ": payload has " + std::to_string(c.payload.size()) + " bytes, expected " +
                              std::to_string(expected) + " (" + what + ")");
  return Status::Ok();
}

// Reads float32 coordinates into rows [first_frame, ...) of `out`.
Status GetFrames(const ParsedStream& s, const ParsedChunk& c, int first_frame, Animation* out) {
  const size_t per_frame = static_cast<size_t>(out->num_vertices()) * 3;
  double* dst = out->mutable_positions().data() + static_cast<size_t>(first_frame) * per_frame;
  const size_t n = c.payload.size() / 4;
  for (size_t i = 0; i < n; ++i) {
    const float x = std::bit_cast<float>(LoadU32(c.payload.data() + 4 * i));
    if (!std::isfinite(x))
      return CorruptStreamError(s.Where(c) + ": frame " + std::to_string(first_frame + i / per_frame) + ", vertex " +
                                std::to_string((i % per_frame) / 3) + ": coordinate is not finite");
    dst[i] = static_cast<double>(x);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Animation> DecodeNone(const ParsedStream& stream, const NoneOptions& /*options*/) {
  static constexpr ChunkType kAllowed[] = {ChunkType::kConnectivity, ChunkType::kFrame0, ChunkType::kRawPositions};
  RETURN_IF_ERROR(CheckChunkTypes(stream, kAllowed));
  const StreamHeader& h = stream.header;
  const uint64_t v = static_cast<uint64_t>(h.num_vertices);
  const uint64_t f = static_cast<uint64_t>(h.num_frames);
  ASSIGN_OR_RETURN(const ParsedChunk* conn, FindChunk(stream, ChunkType::kConnectivity, true));
  ASSIGN_OR_RETURN(const ParsedChunk* frame0, FindChunk(stream, ChunkType::kFrame0, true));
  ASSIGN_OR_RETURN(const ParsedChunk* rest, FindChunk(stream, ChunkType::kRawPositions, f > 1));
  if (f == 1 && rest) return CorruptStreamError(stream.Where(*rest) + ": unexpected for a 1-frame stream");

  // Every length is checked against the header before anything is allocated;
  // v, f, T <= INT32_MAX, so the products below cannot overflow 64 bits.
  RETURN_IF_ERROR(CheckLength(stream, *conn, static_cast<uint64_t>(h.num_triangles) * kNoneBytesPerTriangle,
                              std::to_string(h.num_triangles) + " triangles"));
  RETURN_IF_ERROR(CheckLength(stream, *frame0, v * kNoneBytesPerVertex, std::to_string(v) + " vertices"));
  if (rest)
    RETURN_IF_ERROR(CheckLength(stream, *rest, (f - 1) * v * kNoneBytesPerVertex,
                                std::to_string(f - 1) + " frames x " + std::to_string(v) + " vertices"));

  TriangleMatrix tri(h.num_triangles, 3);
  for (int32_t t = 0; t < h.num_triangles; ++t) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t idx = LoadU32(conn->payload.data() + (static_cast<size_t>(t) * 3 + c) * 4);
      if (idx >= v)
        return CorruptStreamError(stream.Where(*conn) + ": triangle " + std::to_string(t) + ": vertex index " +
                                  std::to_string(idx) + " out of range [0, " + std::to_string(v) + ")");
      tri(t, c) = static_cast<int32_t>(idx);
    }
  }
  Animation out(h.num_frames, h.num_vertices);
  out.set_triangles(std::move(tri));
  out.mutable_metadata().fps = h.fps;
  RETURN_IF_ERROR(GetFrames(stream, *frame0, 0, &out));
  if (rest) RETURN_IF_ERROR(GetFrames(stream, *rest, 1, &out));
  return out;
}

}  // namespace famc
