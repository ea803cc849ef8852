#include "codec/keyframe/keyframe_encoder.h"

#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/keyframe/keyframe_coding.h"

namespace famc {

StatusOr<EncodedKeyframe> EncodeKeyframe(const FramePositions& positions, const TriangleMatrix& triangles,
                                         const KeyframeOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  const int V = static_cast<int>(positions.rows());
  if (V <= 0) return InvalidArgumentError("frame 0: no vertices");
  if (!positions.allFinite()) return InvalidArgumentError("frame 0: non-finite coordinate");

  KeyframeGrid grid;
  grid.quant_bits = options.quant_bits;
  grid.origin = positions.colwise().minCoeff().transpose();
  const double extent = (positions.colwise().maxCoeff().transpose() - grid.origin).maxCoeff();
  const int64_t levels = (int64_t{1} << options.quant_bits) - 1;
  // A single point (zero extent) still needs a positive step.
  grid.step = extent > 0 ? extent / static_cast<double>(levels) : 1.0;

  std::vector<Eigen::Vector3i> q(static_cast<size_t>(V));
  EncodedKeyframe out;
  out.grid = grid;
  out.reconstruction.resize(V, 3);
  for (int v = 0; v < V; ++v) {
    for (int a = 0; a < 3; ++a) {
      const double t = std::round((positions(v, a) - grid.origin[a]) / grid.step);
      q[v][a] = static_cast<int>(std::clamp<double>(t, 0, static_cast<double>(levels)));
    }
    out.reconstruction.row(v) = grid.Reconstruct(q[v]).transpose();
  }

  const std::vector<PredictionStep> plan = PlanKeyframeTraversal(triangles, V);
  const Eigen::Vector3i centre = Eigen::Vector3i::Constant(1 << (options.quant_bits - 1));
  auto predict = [&](const PredictionStep& s) -> Eigen::Vector3i {
    if (s.c >= 0) return q[s.a] + q[s.b] - q[s.c];
    if (s.a >= 0) return q[s.a];
    return centre;
  };
  // Choose each axis' Exp-Golomb order from the mean residual magnitude.
  std::vector<Eigen::Vector3i> residual(plan.size());
  Eigen::Vector3d mean_abs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < plan.size(); ++i) {
    residual[i] = q[plan[i].vertex] - predict(plan[i]);
    mean_abs += residual[i].cwiseAbs().cast<double>();
  }
  mean_abs /= static_cast<double>(plan.size());
  std::array<int, 3> k{};
  for (int a = 0; a < 3; ++a) k[a] = std::clamp(static_cast<int>(std::floor(std::log2(mean_abs[a] + 1.0))) - 1, 0, 20);

  ByteWriter w;
  w.PutU8(static_cast<uint8_t>(grid.quant_bits));
  for (int a = 0; a < 3; ++a) w.PutF64LE(grid.origin[a]);
  w.PutF64LE(grid.step);
  for (int a = 0; a < 3; ++a) w.PutU8(static_cast<uint8_t>(k[a]));

  keyframe_internal::ResidualContexts ctx;
  std::array<UegConfig, 3> cfg;
  for (int a = 0; a < 3; ++a) cfg[a] = keyframe_internal::ResidualConfig(k[a]);
  ArithmeticEncoder enc(static_cast<size_t>(V) * 3);
  for (size_t i = 0; i < plan.size(); ++i) {
    const int kind = plan[i].Kind();
    for (int a = 0; a < 3; ++a) EncodeSigned(enc, ctx.at(kind, a), cfg[a], residual[i][a]);
  }
  const std::vector<uint8_t> coded = enc.Finish();
  w.PutBytes(coded);
  out.bytes = w.Take();
  return out;
}

}  // namespace famc
