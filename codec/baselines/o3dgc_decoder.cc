#include "codec/baselines/o3dgc_decoder.h"

#include "codec/baselines/quant_grid.h"
#include "codec/core/byte_io.h"

namespace famc {
namespace {

Status IndexError(const std::string& where, int64_t frame, size_t i, int64_t k, const QuantGrid& g) {
  return CorruptStreamError(where + ": frame " + std::to_string(frame) + ", vertex " + std::to_string(i / 3) +
                            ": grid index " + std::to_string(k) + " outside [0, " + std::to_string(g.MaxIndex()) + "]");
}

}  // namespace

StatusOr<Animation> DecodeO3dgc(const BaselineChunks& chunks, const O3dgcOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(TriangleMatrix triangles, DecodeBaselineConnectivity(chunks, "o3dgc"));
  const int f_count = chunks.num_frames, v_count = chunks.num_vertices;
  const size_t per_frame = static_cast<size_t>(v_count) * 3;
  const UegConfig cfg = O3dgcUegConfig(options);

  ByteReader reader(chunks.frame0, chunks.where_frame0);
  ASSIGN_OR_RETURN(const QuantGrid grid, ReadGridBox(&reader, options.q));
  std::span<const uint8_t> stream0;
  RETURN_IF_ERROR(reader.GetSpan(reader.remaining(), &stream0));
  // Every value costs at least its significance bin: the counts the header
  // declares are checked against the streams before anything is allocated.
  RETURN_IF_ERROR(CheckCodedCount(static_cast<int64_t>(per_frame), stream0.size(), chunks.where_frame0,
                                  "values (" + std::to_string(v_count) + " vertices x 3)"));
  const int n = f_count - 1;
  if (n > 0)
    RETURN_IF_ERROR(
        CheckCodedCount(static_cast<int64_t>(per_frame) * n, chunks.residual.size(), chunks.where_residual,
                        "values (" + std::to_string(n) + " frames x " + std::to_string(v_count) + " vertices x 3)"));

  Animation out(f_count, v_count);
  double* dst = out.mutable_positions().data();
  std::vector<int64_t> k0(per_frame);
  {
    ArithmeticDecoder dec(stream0, chunks.where_frame0);
    ValueContexts ctx[3];
    for (size_t i = 0; i < per_frame && !dec.overrun(); ++i) {
      k0[i] = (i >= 3 ? k0[i - 3] : 0) + DecodeSigned(dec, ctx[i % 3], cfg);
      if (k0[i] < 0 || k0[i] > grid.MaxIndex()) return IndexError(chunks.where_frame0, 0, i, k0[i], grid);
    }
    RETURN_IF_ERROR(dec.Finish());
  }
  for (size_t i = 0; i < per_frame; ++i) dst[i] = grid.Dequantize(static_cast<int>(i % 3), k0[i]);

  if (n > 0) {
    const std::vector<uint8_t> bands = Lift53Bands(n, options.levels);
    std::vector<ValueContexts> ctx(static_cast<size_t>(kO3dgcMaxBands) * 3);
    std::vector<int64_t> r(n), scratch;
    ArithmeticDecoder dec(chunks.residual, chunks.where_residual);
    // A hostile stream stops at the first overrun instead of decoding V·F
    // values from zeros; Finish() then names the problem.
    for (size_t i = 0; i < per_frame && !dec.overrun(); ++i) {
      for (int p = 0; p < n; ++p) r[p] = DecodeSigned(dec, ctx[bands[p] * 3 + i % 3], cfg);
      if (!Lift53Inverse(r, options.levels, &scratch))
        return CorruptStreamError(chunks.where_residual + ": vertex " + std::to_string(i / 3) + " axis " +
                                  std::to_string(i % 3) + ": lifting value beyond 2^30");
      for (int t = 0; t < n; ++t) {
        const int64_t k = k0[i] + r[t];
        if (k < 0 || k > grid.MaxIndex()) return IndexError(chunks.where_residual, t + 1, i, k, grid);
        dst[(t + 1) * per_frame + i] = grid.Dequantize(static_cast<int>(i % 3), k);
      }
    }
    RETURN_IF_ERROR(dec.Finish());
  }
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
