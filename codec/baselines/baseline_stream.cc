#include "codec/baselines/baseline_stream.h"

#include "codec/keyframe/connectivity_coder.h"

namespace famc {

StatusOr<TriangleMatrix> DecodeBaselineConnectivity(const BaselineChunks& chunks, const std::string& coder) {
  const int64_t v = chunks.num_vertices, f = chunks.num_frames;
  if (v < 1 || f < 1 || chunks.num_triangles < 0 || v * f > kMaxStreamVertexFrames)
    return CorruptStreamError(chunks.name + ": " + coder + ": header: V x F = " + std::to_string(v) + " x " +
                              std::to_string(f) + " (T = " + std::to_string(chunks.num_triangles) + ") outside [1, " +
                              std::to_string(kMaxStreamVertexFrames) + "]");
  return DecodeConnectivity(chunks.connectivity, chunks.num_vertices, chunks.num_triangles, chunks.where_connectivity);
}

Status CheckBaselineSize(const Animation& animation, const std::string& coder) {
  const int64_t v = animation.num_vertices(), f = animation.num_frames();
  if (v * f > kMaxStreamVertexFrames)
    return InvalidArgumentError(coder + ": V x F = " + std::to_string(v) + " x " + std::to_string(f) +
                                " above the stream limit " + std::to_string(kMaxStreamVertexFrames));
  return Status::Ok();
}

Status CheckBaselineRange(const std::string& coder, const std::string& field, int value, int lo, int hi) {
  if (value >= lo && value <= hi) return Status::Ok();
  return InvalidArgumentError(coder + ": " + field + " = " + std::to_string(value) + " outside [" + std::to_string(lo) +
                              ", " + std::to_string(hi) + "]");
}

}  // namespace famc
