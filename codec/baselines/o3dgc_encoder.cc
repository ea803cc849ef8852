#include "codec/baselines/o3dgc_encoder.h"

#include "codec/baselines/quant_grid.h"
#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"

namespace famc {

StatusOr<BaselineEncoded> EncodeO3dgc(const Animation& animation, const O3dgcOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(CheckBaselineSize(animation, "o3dgc"));
  const int f_count = animation.num_frames(), v_count = animation.num_vertices();
  ASSIGN_OR_RETURN(const QuantGrid grid, SequenceGrid(animation, options.q, "o3dgc"));
  const UegConfig cfg = O3dgcUegConfig(options);

  BaselineEncoded out;
  const size_t per_frame = static_cast<size_t>(v_count) * 3;
  std::vector<int64_t> k;
  out.reconstruction = QuantizeToGrid(animation, grid, &k);

  out.connectivity = EncodeConnectivity(animation.triangles());
  ByteWriter frame0;
  WriteGridBox(grid, &frame0);
  {
    // Neighbouring vertices in file order are usually close on the surface.
    ArithmeticEncoder enc(per_frame);
    ValueContexts ctx[3];
    for (size_t i = 0; i < per_frame; ++i)
      EncodeSigned(enc, ctx[i % 3], cfg, static_cast<int32_t>(k[i] - (i >= 3 ? k[i - 3] : 0)));
    frame0.PutBytes(enc.Finish());
  }
  out.frame0 = frame0.Take();

  if (f_count > 1) {
    const int n = f_count - 1;
    const std::vector<uint8_t> bands = Lift53Bands(n, options.levels);
    std::vector<ValueContexts> ctx(static_cast<size_t>(kO3dgcMaxBands) * 3);
    std::vector<int64_t> r(n), scratch;
    ArithmeticEncoder enc(per_frame * n / 4);
    for (size_t i = 0; i < per_frame; ++i) {
      for (int t = 0; t < n; ++t) r[t] = k[(t + 1) * per_frame + i] - k[i];
      if (!Lift53Forward(r, options.levels, &scratch))
        return InvalidArgumentError("o3dgc: vertex " + std::to_string(i / 3) + " axis " + std::to_string(i % 3) +
                                    ": a lifting value exceeds 2^30 (use fewer levels)");
      for (int p = 0; p < n; ++p) EncodeSigned(enc, ctx[bands[p] * 3 + i % 3], cfg, static_cast<int32_t>(r[p]));
    }
    out.residual = enc.Finish();
  }
  return out;
}

}  // namespace famc
