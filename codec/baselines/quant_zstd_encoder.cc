#include "codec/baselines/quant_zstd_encoder.h"

#include <algorithm>
#include <cmath>

#include "codec/baselines/quant_grid.h"
#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"

namespace famc {

StatusOr<BaselineEncoded> EncodeQuantZstd(const Animation& animation, const QuantZstdOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  const int f_count = animation.num_frames(), v_count = animation.num_vertices();
  RETURN_IF_ERROR(CheckBaselineSize(animation, "quant-zstd"));
  ASSIGN_OR_RETURN(const QuantGrid grid, SequenceGrid(animation, options.q, "quant-zstd"));

  BaselineEncoded out;
  const size_t per_frame = static_cast<size_t>(v_count) * 3;
  std::vector<int64_t> k;
  out.reconstruction = QuantizeToGrid(animation, grid, &k);

  out.connectivity = EncodeConnectivity(animation.triangles());
  ByteWriter frame0;
  WriteGridBox(grid, &frame0);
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
