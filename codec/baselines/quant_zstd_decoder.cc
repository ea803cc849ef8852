#include "codec/baselines/quant_zstd_decoder.h"

#include <cmath>

#include "codec/baselines/quant_grid.h"
#include "codec/core/byte_io.h"

namespace famc {
namespace {

Status IndexError(const std::string& where, const std::string& frame, size_t i, int64_t k, const QuantGrid& grid) {
  return CorruptStreamError(where + frame + "vertex " + std::to_string(i / 3) + ": grid index " + std::to_string(k) +
                            " outside [0, " + std::to_string(grid.MaxIndex()) + "]");
}

}  // namespace

StatusOr<Animation> DecodeQuantZstd(const BaselineChunks& chunks, const QuantZstdOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(TriangleMatrix triangles, DecodeBaselineConnectivity(chunks, "quant-zstd"));
  const int f_count = chunks.num_frames, v_count = chunks.num_vertices;

  ByteReader reader(chunks.frame0, chunks.where_frame0);
  ASSIGN_OR_RETURN(const QuantGrid grid, ReadGridBox(&reader, options.q));
  // Largest zig-zag value of a difference of two indices in [0, 2^q − 1].
  const uint32_t limit = (uint32_t{1} << (options.q + 1)) - 1;
  const size_t per_frame = static_cast<size_t>(v_count) * 3;
  std::span<const uint8_t> block;
  RETURN_IF_ERROR(reader.GetSpan(reader.remaining(), &block));
  ASSIGN_OR_RETURN(const std::vector<uint32_t> values0,
                   DecodePlaneBlock(block, 1, v_count, limit, chunks.where_frame0));

  // The residual block's declared size is checked against F before anything
  // of F's size is allocated.
  std::vector<uint32_t> values;
  if (f_count > 1) {
    ASSIGN_OR_RETURN(values, DecodePlaneBlock(chunks.residual, f_count - 1, v_count, limit, chunks.where_residual));
  }
  // One frame of grid indices at a time, dequantized straight into the
  // output: the decoder holds the differences and the positions, nothing
  // else of the sequence's size.
  std::vector<int64_t> k(per_frame);
  // Frame 0 is differenced along the vertex order: add vertex by vertex.
  for (size_t i = 0; i < per_frame; ++i) {
    k[i] = (i >= 3 ? k[i - 3] : 0) + UnZigZag(values0[i]);
    if (k[i] < 0 || k[i] > grid.MaxIndex()) return IndexError(chunks.where_frame0, ": ", i, k[i], grid);
  }
  Animation out(f_count, v_count);
  double* dst = out.mutable_positions().data();
  for (size_t i = 0; i < per_frame; ++i) dst[i] = grid.Dequantize(static_cast<int>(i % 3), k[i]);
  for (int t = 1; t < f_count; ++t) {
    const uint32_t* d = values.data() + (static_cast<size_t>(t) - 1) * per_frame;
    double* row = dst + static_cast<size_t>(t) * per_frame;
    for (size_t i = 0; i < per_frame; ++i) {
      k[i] += UnZigZag(d[i]);
      if (k[i] < 0 || k[i] > grid.MaxIndex())
        return IndexError(chunks.where_residual, ": frame " + std::to_string(t) + ", ", i, k[i], grid);
      row[i] = grid.Dequantize(static_cast<int>(i % 3), k[i]);
    }
  }
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
