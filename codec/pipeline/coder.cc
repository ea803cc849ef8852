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
  for (size_t i = 0; i < values.size(); ++i)
    d += (i == 0 ? ":" : ",") + values[i].key + "=" + EscapeDescriptorValue(values[i].value);
  return d;
}

std::string EscapeDescriptorValue(std::string_view value) {
  std::string out;
  for (const char c : value) {
    if (c == '%')
      out += "%25";
    else if (c == ',')
      out += "%2C";
    else
      out += c;
  }
  return out;
}

StatusOr<std::string> UnescapeDescriptorValue(std::string_view value) {
  std::string out;
  for (size_t i = 0; i < value.size(); ++i) {
    if (value[i] != '%') {
      out += value[i];
      continue;
    }
    const std::string_view code = value.substr(i + 1, 2);
    if (code == "25")
      out += '%';
    else if (code == "2C" || code == "2c")
      out += ',';
    else
      return InvalidArgumentError("value '" + std::string(value) +
                                  "': '%' must start %25 or %2C (an escaped '%' or ',')");
    i += 2;
  }
  return out;
}

}  // namespace famc
