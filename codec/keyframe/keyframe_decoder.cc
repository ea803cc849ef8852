#include "codec/keyframe/keyframe_decoder.h"

#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/keyframe/keyframe_coding.h"

namespace famc {

StatusOr<FramePositions> DecodeKeyframe(std::span<const uint8_t> bytes, int num_vertices,
                                        const TriangleMatrix& triangles, const std::string& name) {
  if (num_vertices <= 0) return CorruptStreamError(name + ": no vertices");
  ByteReader r(bytes, name);
  uint8_t bits;
  RETURN_IF_ERROR(r.GetU8(&bits));
  KeyframeOptions check{bits};
  if (!check.Validate().ok()) return r.Error("quantization bits " + std::to_string(bits) + " outside [4, 24]");
  KeyframeGrid grid;
  grid.quant_bits = bits;
  for (int a = 0; a < 3; ++a) RETURN_IF_ERROR(r.GetF64LE(&grid.origin[a]));
  RETURN_IF_ERROR(r.GetF64LE(&grid.step));
  if (!grid.origin.allFinite() || !std::isfinite(grid.step) || !(grid.step > 0))
    return r.Error("grid origin or step is not finite and positive");
  std::array<UegConfig, 3> cfg;
  for (int a = 0; a < 3; ++a) {
    uint8_t k;
    RETURN_IF_ERROR(r.GetU8(&k));
    if (k > 20) return r.Error("residual order k = " + std::to_string(k) + " above 20");
    cfg[a] = keyframe_internal::ResidualConfig(k);
  }
  std::span<const uint8_t> coded;
  RETURN_IF_ERROR(r.GetSpan(r.remaining(), &coded));
  // Each coordinate takes at least its significance bin: checked before
  // anything of V's size is built.
  RETURN_IF_ERROR(CheckCodedCount(3 * int64_t{num_vertices}, coded.size(), name,
                                  "coordinates (" + std::to_string(num_vertices) + " vertices)"));

  const std::vector<PredictionStep> plan = PlanKeyframeTraversal(triangles, num_vertices);
  const int64_t limit = int64_t{1} << bits;
  const Eigen::Vector3i centre = Eigen::Vector3i::Constant(static_cast<int>(limit / 2));
  std::vector<Eigen::Vector3i> q(static_cast<size_t>(num_vertices), Eigen::Vector3i::Zero());
  keyframe_internal::ResidualContexts ctx;
  ArithmeticDecoder dec(coded, name + " (residuals)");
  for (const PredictionStep& s : plan) {
    Eigen::Vector3i pred = s.c >= 0 ? Eigen::Vector3i(q[s.a] + q[s.b] - q[s.c]) : (s.a >= 0 ? q[s.a] : centre);
    const int kind = s.Kind();
    for (int a = 0; a < 3; ++a) {
      const int64_t value = int64_t{pred[a]} + DecodeSigned(dec, ctx.at(kind, a), cfg[a]);
      if (value < 0 || value >= limit) {
        return CorruptStreamError(name + ": vertex " + std::to_string(s.vertex) + ": quantized coordinate off the " +
                                  std::to_string(bits) + "-bit grid");
      }
      q[s.vertex][a] = static_cast<int>(value);
    }
  }
  RETURN_IF_ERROR(dec.Finish());
  FramePositions out(num_vertices, 3);
  for (int v = 0; v < num_vertices; ++v) out.row(v) = grid.Reconstruct(q[v]).transpose();
  return out;
}

}  // namespace famc
