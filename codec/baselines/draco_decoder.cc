#include "codec/baselines/draco_decoder.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <draco/compression/decode.h>

#include "codec/core/byte_io.h"

namespace famc {
namespace {

// The fixed start of the buffer against what our encoder writes
// (draco_shared.h), before libdraco allocates anything from it.
Status CheckDracoPrefix(std::span<const uint8_t> bytes, int v_count, const std::string& at) {
  if (bytes.size() < kDracoFramePrefixBytes)
    return CorruptStreamError(at + ": Draco buffer of " + std::to_string(bytes.size()) + " bytes, shorter than the " +
                              std::to_string(kDracoFramePrefixBytes) + " of its header");
  if (std::memcmp(bytes.data(), "DRACO", 5) != 0) return CorruptStreamError(at + ": not a Draco buffer (bad magic)");
  if (bytes[5] != kDracoBitstreamMajor)
    return CorruptStreamError(at + ": Draco bitstream version " + std::to_string(bytes[5]) + "." +
                              std::to_string(bytes[6]) + " (the draco coder writes " +
                              std::to_string(kDracoBitstreamMajor) + ".x)");
  if (bytes[7] != 0 || bytes[8] != 0)
    return CorruptStreamError(at + ": Draco encoder type " + std::to_string(bytes[7]) + ", method " +
                              std::to_string(bytes[8]) + ": not a sequentially coded point cloud (type 0, method 0)");
  if (bytes[9] != 0 || bytes[10] != 0)
    return CorruptStreamError(at + ": Draco header flags " + std::to_string(bytes[9] | bytes[10] << 8) +
                              " (the draco coder writes none: no metadata)");
  const uint32_t points = static_cast<uint32_t>(bytes[11]) | static_cast<uint32_t>(bytes[12]) << 8 |
                          static_cast<uint32_t>(bytes[13]) << 16 | static_cast<uint32_t>(bytes[14]) << 24;
  if (points != static_cast<uint32_t>(v_count))
    return CorruptStreamError(at + ": Draco header declares " + std::to_string(static_cast<int32_t>(points)) +
                              " points, the stream header " + std::to_string(v_count) + " vertices");
  if (std::memcmp(bytes.data() + kDracoAttributeLayoutOffset, kDracoAttributeLayout.data(),
                  kDracoAttributeLayout.size()) != 0)
    return CorruptStreamError(at + ": Draco attributes (bytes " + std::to_string(kDracoAttributeLayoutOffset) + ".." +
                              std::to_string(kDracoFramePrefixBytes - 1) +
                              ") are not the one quantized float32 position the draco coder writes");
  return Status::Ok();
}

}  // namespace

Status DecodeDracoFrame(std::span<const uint8_t> bytes, int frame, const std::string& where, Animation* out) {
  const std::string at = where + ": frame " + std::to_string(frame);
  RETURN_IF_ERROR(CheckDracoPrefix(bytes, out->num_vertices(), at));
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
  // Every frame after the first takes at least its length byte and its
  // Draco header: a hostile F is refused before the positions are allocated.
  const uint64_t min_bytes = (uint64_t{1} + kDracoFramePrefixBytes) * static_cast<uint64_t>(chunks.num_frames - 1);
  if (chunks.residual.size() < min_bytes)
    return CorruptStreamError(chunks.where_residual + ": " + std::to_string(chunks.residual.size()) +
                              " bytes cannot hold " + std::to_string(chunks.num_frames - 1) + " frames (at least " +
                              std::to_string(1 + kDracoFramePrefixBytes) + " bytes each)");
  // Every frame's buffer located and its fixed start checked (a cheap walk,
  // no libdraco) before the positions of all frames are allocated.
  std::vector<std::span<const uint8_t>> frames = {chunks.frame0};
  frames.reserve(static_cast<size_t>(chunks.num_frames));
  ByteReader reader(chunks.residual, chunks.where_residual);
  for (int f = 1; f < chunks.num_frames; ++f) {
    uint64_t length = 0;
    RETURN_IF_ERROR(reader.GetVarint(&length));
    if (length > reader.remaining())
      return reader.Error("frame " + std::to_string(f) + ": Draco buffer of " + std::to_string(length) +
                          " bytes, only " + std::to_string(reader.remaining()) + " left");
    RETURN_IF_ERROR(reader.GetSpan(length, &frames.emplace_back()));
  }
  if (!reader.AtEnd()) return reader.Error(std::to_string(reader.remaining()) + " bytes after the last frame");
  for (int f = 0; f < chunks.num_frames; ++f)
    RETURN_IF_ERROR(
        CheckDracoPrefix(frames[static_cast<size_t>(f)], chunks.num_vertices,
                         (f == 0 ? chunks.where_frame0 : chunks.where_residual) + ": frame " + std::to_string(f)));
  Animation out(chunks.num_frames, chunks.num_vertices);
  for (int f = 0; f < chunks.num_frames; ++f)
    RETURN_IF_ERROR(DecodeDracoFrame(frames[static_cast<size_t>(f)], f,
                                     f == 0 ? chunks.where_frame0 : chunks.where_residual, &out));
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
