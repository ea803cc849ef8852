#include "codec/baselines/quant_zstd_encoder.h"

#include <algorithm>
#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"

namespace famc {

StatusOr<BaselineEncoded> EncodeQuantZstd(const Animation& animation,
                                          const QuantZstdOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames(), v_count = animation.num_vertices();
  RETURN_IF_ERROR(CheckBaselineSize(animation, "quant-zstd"));
  const BoundingBox box = animation.BoundingBoxAllFrames();
  const QuantGrid grid{box.min, box.max, options.q};
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(grid.Step(c)))
      return InvalidArgumentError("quant-zstd: the sequence's bounding box along axis " +
                                  std::to_string(c) + " is not finite");

  BaselineEncoded out;
  out.reconstruction = Animation(f_count, v_count);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  const size_t per_frame = static_cast<size_t>(v_count) * 3;
  std::vector<int64_t> k(per_frame * f_count);
  for (int f = 0; f < f_count; ++f)
    for (int v = 0; v < v_count; ++v)
      for (int c = 0; c < 3; ++c) {
        const double step = grid.Step(c);
        const int64_t idx =
            step > 0 ? std::clamp<int64_t>(std::llround((animation.vertex(f, v)[c] - grid.min[c]) / step),
                                           0, grid.MaxIndex())
                     : 0;
        k[f * per_frame + 3 * v + c] = idx;
        out.reconstruction.vertex(f, v)[c] = grid.Dequantize(c, idx);
      }

  out.connectivity = EncodeConnectivity(animation.triangles());
  ByteWriter frame0;
  for (int c = 0; c < 3; ++c) frame0.PutF64LE(grid.min[c]);
  for (int c = 0; c < 3; ++c) frame0.PutF64LE(grid.max[c]);
  // Neighbouring vertices in file order are usually close on the surface.
  std::vector<uint32_t> values(per_frame);
  for (size_t i = 0; i < per_frame; ++i) values[i] = ZigZag(k[i] - (i >= 3 ? k[i - 3] : 0));
  frame0.PutBytes(EncodePlaneBlock(values, 1, v_count, options.level));
  out.frame0 = frame0.Take();

  if (f_count > 1) {
    values.resize(per_frame * (f_count - 1));
    for (size_t i = 0; i < values.size(); ++i) values[i] = ZigZag(k[i + per_frame] - k[i]);
    out.residual = EncodePlaneBlock(values, f_count - 1, v_count, options.level);
  }
  return out;
}

}  // namespace famc
