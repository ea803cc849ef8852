#include "codec/baselines/quant_zstd_decoder.h"

#include <cmath>

#include "codec/baselines/quant_grid.h"
#include "codec/core/byte_io.h"

namespace famc {
namespace {

// Adds decoded differences to the grid indices `base` (`values.size()` of
// them, 3 per vertex, rows of V vertices starting at frame `first_frame`);
// every sum must stay on the grid.
Status Accumulate(std::span<const int64_t> base, std::span<const uint32_t> values, const QuantGrid& grid,
                  int first_frame, int v_count, const std::string& where, int64_t* out) {
  for (size_t i = 0; i < values.size(); ++i) {
    out[i] = base[i] + UnZigZag(values[i]);
    if (out[i] < 0 || out[i] > grid.MaxIndex()) {
      const size_t vertex = i / 3;
      return CorruptStreamError(where + ": frame " + std::to_string(first_frame + vertex / v_count) + ", vertex " +
                                std::to_string(vertex % v_count) + ": grid index " + std::to_string(out[i]) +
                                " outside [0, " + std::to_string(grid.MaxIndex()) + "]");
    }
  }
  return Status::Ok();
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
  std::vector<int64_t> k(per_frame * f_count);
  // Frame 0 is differenced along the vertex order: add vertex by vertex.
  for (size_t i = 0; i < per_frame; ++i) {
    k[i] = (i >= 3 ? k[i - 3] : 0) + UnZigZag(values0[i]);
    if (k[i] < 0 || k[i] > grid.MaxIndex())
      return CorruptStreamError(chunks.where_frame0 + ": vertex " + std::to_string(i / 3) + ": grid index " +
                                std::to_string(k[i]) + " outside [0, " + std::to_string(grid.MaxIndex()) + "]");
  }
  RETURN_IF_ERROR(Accumulate(std::span(k).first(values.size()), values, grid, 1, v_count, chunks.where_residual,
                             k.data() + per_frame));

  Animation out(f_count, v_count);
  double* dst = out.mutable_positions().data();
  for (size_t i = 0; i < k.size(); ++i) dst[i] = grid.Dequantize(static_cast<int>(i % 3), k[i]);
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
