#include "codec/pipeline/coder.h"

#include <algorithm>

namespace famc {

Status DecodeLimits::Validate() const {
  if (max_vertex_frames >= 1 && max_vertex_frames <= kMaxStreamVertexFrames) return Status::Ok();
  return InvalidArgumentError("decoding limit: max_vertex_frames = " + std::to_string(max_vertex_frames) +
                              " outside [1, " + std::to_string(kMaxStreamVertexFrames) + "]");
}

Status DecodeLimits::Check(const StreamHeader& header, const std::string& name) const {
  const int64_t vf = int64_t{header.num_vertices} * header.num_frames;
  if (vf <= max_vertex_frames && header.num_triangles <= max_vertex_frames) return Status::Ok();
  const std::string what = vf > max_vertex_frames ? "V x F = " + std::to_string(header.num_vertices) + " x " +
                                                        std::to_string(header.num_frames) + " = " + std::to_string(vf) +
                                                        " vertex positions"
                                                  : "T = " + std::to_string(header.num_triangles) + " triangles";
  return InvalidArgumentError(name + ": header declares " + what + ", above the decoding limit of " +
                              std::to_string(max_vertex_frames) + " (DecodeLimits::max_vertex_frames; raise it with " +
                              "--max-vertex-frames, up to " + std::to_string(kMaxStreamVertexFrames) + ")");
}

DecodeLimits DecodeLimits::Admitting(int64_t vertex_frames, int64_t triangles) {
  DecodeLimits limits;
  limits.max_vertex_frames =
      std::min(kMaxStreamVertexFrames, std::max({limits.max_vertex_frames, vertex_frames, triangles}));
  return limits;
}

Status UnknownParamError(const std::string& coder, std::string_view key, const std::vector<ParamInfo>& params) {
  std::string known;
  for (const auto& p : params) known += (known.empty() ? "" : ", ") + p.key;
  return InvalidArgumentError("coder '" + coder + "': unknown parameter '" + std::string(key) + "' (" +
                              (known.empty() ? "this coder has no parameters" : "known parameters: " + known) + ")");
}

std::string Coder::Descriptor() const {
  std::string d = name();
  const auto values = Values();
  for (size_t i = 0; i < values.size(); ++i) d += (i == 0 ? ":" : ",") + values[i].key + "=" + values[i].value;
  return d;
}

}  // namespace famc
