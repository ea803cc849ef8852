#include "codec/baselines/draco_decoder.h"

#include <cmath>

#include <draco/compression/decode.h>

#include "codec/core/byte_io.h"

namespace famc {

Status DecodeDracoFrame(std::span<const uint8_t> bytes, int frame, const std::string& where, Animation* out) {
  const std::string at = where + ": frame " + std::to_string(frame);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::POINT_CLOUD)
    return CorruptStreamError(at + ": not a Draco point cloud" +
                              (type.ok() ? std::string() : ": " + type.status().error_msg_string()));
  draco::Decoder decoder;
  auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
  if (!decoded.ok()) return CorruptStreamError(at + ": Draco: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::PointCloud> pc = std::move(decoded).value();
  const int v_count = out->num_vertices();
  if (pc->num_points() != static_cast<draco::PointIndex::ValueType>(v_count))
    return CorruptStreamError(at + ": " + std::to_string(pc->num_points()) + " points, the header says " +
                              std::to_string(v_count) + " vertices");
  if (buffer.remaining_size() != 0)
    return CorruptStreamError(at + ": " + std::to_string(buffer.remaining_size()) + " bytes after the Draco buffer");
  const draco::PointAttribute* att = pc->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (att == nullptr || att->num_components() != 3)
    return CorruptStreamError(at + ": no 3-component position attribute");
  for (int v = 0; v < v_count; ++v) {
    float p[3];
    if (!att->ConvertValue<float, 3>(att->mapped_index(draco::PointIndex(v)), p) || !std::isfinite(p[0]) ||
        !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return CorruptStreamError(at + ", vertex " + std::to_string(v) + ": position is not finite");
    for (int c = 0; c < 3; ++c) out->vertex(frame, v)[c] = static_cast<double>(p[c]);
  }
  return Status::Ok();
}

StatusOr<Animation> DecodeDraco(const BaselineChunks& chunks, const DracoOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(TriangleMatrix triangles, DecodeBaselineConnectivity(chunks, "draco"));
  // Every frame after the first takes at least its length byte: a hostile F
  // is refused before the positions are allocated.
  if (chunks.residual.size() < static_cast<size_t>(chunks.num_frames - 1))
    return CorruptStreamError(chunks.where_residual + ": " + std::to_string(chunks.residual.size()) +
                              " bytes cannot hold " + std::to_string(chunks.num_frames - 1) + " frames");
  Animation out(chunks.num_frames, chunks.num_vertices);
  RETURN_IF_ERROR(DecodeDracoFrame(chunks.frame0, 0, chunks.where_frame0, &out));
  ByteReader reader(chunks.residual, chunks.where_residual);
  for (int f = 1; f < chunks.num_frames; ++f) {
    uint64_t length = 0;
    RETURN_IF_ERROR(reader.GetVarint(&length));
    if (length > reader.remaining())
      return reader.Error("frame " + std::to_string(f) + ": Draco buffer of " + std::to_string(length) +
                          " bytes, only " + std::to_string(reader.remaining()) + " left");
    std::span<const uint8_t> frame;
    RETURN_IF_ERROR(reader.GetSpan(length, &frame));
    RETURN_IF_ERROR(DecodeDracoFrame(frame, f, chunks.where_residual, &out));
  }
  if (!reader.AtEnd()) return reader.Error(std::to_string(reader.remaining()) + " bytes after the last frame");
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
