#include "codec/baselines/quant_grid.h"

namespace famc {

StatusOr<QuantGrid> SequenceGrid(const Animation& animation, int bits, const std::string& coder) {
  const BoundingBox box = animation.BoundingBoxAllFrames();
  const QuantGrid grid{box.min, box.max, bits};
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(grid.Step(c)))
      return InvalidArgumentError(coder + ": the sequence's bounding box along axis " + std::to_string(c) +
                                  " is not finite");
  return grid;
}

Animation QuantizeToGrid(const Animation& animation, const QuantGrid& grid, std::vector<int64_t>* indices) {
  Animation rec(animation.num_frames(), animation.num_vertices());
  rec.set_triangles(animation.triangles());
  rec.mutable_metadata() = animation.metadata();
  const double* src = animation.positions().data();
  double* dst = rec.mutable_positions().data();
  indices->resize(static_cast<size_t>(animation.positions().size()));
  for (size_t i = 0; i < indices->size(); ++i) {
    const int c = static_cast<int>(i % 3);
    (*indices)[i] = grid.Quantize(c, src[i]);
    dst[i] = grid.Dequantize(c, (*indices)[i]);
  }
  return rec;
}

void WriteGridBox(const QuantGrid& grid, ByteWriter* writer) {
  for (int c = 0; c < 3; ++c) writer->PutF64LE(grid.min[c]);
  for (int c = 0; c < 3; ++c) writer->PutF64LE(grid.max[c]);
}

StatusOr<QuantGrid> ReadGridBox(ByteReader* reader, int bits) {
  QuantGrid grid;
  grid.bits = bits;
  for (int c = 0; c < 3; ++c) RETURN_IF_ERROR(reader->GetF64LE(&grid.min[c]));
  for (int c = 0; c < 3; ++c) RETURN_IF_ERROR(reader->GetF64LE(&grid.max[c]));
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(grid.min[c]) || !std::isfinite(grid.max[c]) || grid.max[c] < grid.min[c] ||
        !std::isfinite(grid.Step(c)))
      return reader->Error("grid box axis " + std::to_string(c) + " [" + std::to_string(grid.min[c]) + ", " +
                           std::to_string(grid.max[c]) + "] is not a finite interval");
  return grid;
}

}  // namespace famc
