#include "codec/io/md2.h"

#include <array>
#include <cmath>
#include <cstring>

#include "codec/core/byte_io.h"
#include "codec/core/file_io.h"
#include "codec/io/io_util.h"

namespace famc {
namespace {

// Header fields after magic and version, in file order.
enum Field {
  kSkinWidth,
  kSkinHeight,
  kFrameSize,
  kNumSkins,
  kNumXyz,
  kNumSt,
  kNumTris,
  kNumGlCmds,
  kNumFrames,
  kOfsSkins,
  kOfsSt,
  kOfsTris,
  kOfsFrames,
  kOfsGlCmds,
  kOfsEnd,
  kNumFields
};
constexpr const char* kFieldNames[kNumFields] = {"skinwidth", "skinheight", "framesize",  "num_skins",  "num_xyz",
                                                 "num_st",    "num_tris",   "num_glcmds", "num_frames", "ofs_skins",
                                                 "ofs_st",    "ofs_tris",   "ofs_frames", "ofs_glcmds", "ofs_end"};

// Checks that `count` records of `record_bytes` starting at `offset` lie in
// the file.
Status CheckSection(const std::string& name, const char* what, int32_t offset, int32_t count, uint64_t record_bytes,
                    size_t file_size) {
  uint64_t end = 0;
  const bool fits =
      io_internal::CheckedFileSize(static_cast<uint64_t>(offset), static_cast<uint64_t>(count), 1, record_bytes, &end);
  if (offset < kMd2HeaderBytes || !fits || end > file_size) {
    return CorruptStreamError(name + ": MD2 " + what + " at offset " + std::to_string(offset) + " (" +
                              std::to_string(count) + " x " + std::to_string(record_bytes) +
                              " bytes) lies outside the file of " + std::to_string(file_size) + " bytes");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Animation> ParseMd2(std::span<const uint8_t> bytes, const std::string& name) {
  if (bytes.size() < static_cast<size_t>(kMd2HeaderBytes)) {
    return CorruptStreamError(name + ": truncated MD2 header: file has " + std::to_string(bytes.size()) +
                              " bytes, the header needs " + std::to_string(kMd2HeaderBytes));
  }
  if (std::memcmp(bytes.data(), "IDP2", 4) != 0) {
    return CorruptStreamError(name + ": not an MD2 file: the first 4 bytes are not \"IDP2\"");
  }
  ByteReader reader(bytes, name);
  RETURN_IF_ERROR(reader.Skip(4));
  int32_t version = 0;
  RETURN_IF_ERROR(reader.GetI32LE(&version));
  if (version != 8) {
    return UnsupportedVersionError(name + ": MD2 version " + std::to_string(version) + ", only version 8 is read");
  }
  // Negative counts or offsets are rejected up front so every later check can
  // work in unsigned arithmetic.
  std::array<int32_t, kNumFields> h{};
  for (int i = 0; i < kNumFields; ++i) {
    RETURN_IF_ERROR(reader.GetI32LE(&h[static_cast<size_t>(i)]));
    if (h[static_cast<size_t>(i)] < 0) {
      return CorruptStreamError(name + ": MD2 header: " + kFieldNames[i] + " = " +
                                std::to_string(h[static_cast<size_t>(i)]) + " is negative");
    }
  }
  const int32_t num_xyz = h[kNumXyz], num_frames = h[kNumFrames], num_tris = h[kNumTris];
  if (num_xyz == 0) return CorruptStreamError(name + ": MD2 header: num_xyz is 0");
  if (num_frames == 0) return CorruptStreamError(name + ": MD2 header: num_frames is 0");
  if (static_cast<uint64_t>(h[kOfsEnd]) > bytes.size()) {
    return CorruptStreamError(name + ": MD2 header: ofs_end " + std::to_string(h[kOfsEnd]) +
                              " is past the end of the file (" + std::to_string(bytes.size()) +
                              " bytes): truncated file");
  }
  const uint64_t min_frame_size = 40 + 4 * static_cast<uint64_t>(num_xyz);
  if (static_cast<uint64_t>(h[kFrameSize]) < min_frame_size) {
    return CorruptStreamError(name + ": MD2 header: framesize " + std::to_string(h[kFrameSize]) +
                              " is less than 40 + 4*num_xyz = " + std::to_string(min_frame_size));
  }
  if (num_tris > 0) {
    RETURN_IF_ERROR(CheckSection(name, "triangles", h[kOfsTris], num_tris, 12, bytes.size()));
  }
  RETURN_IF_ERROR(
      CheckSection(name, "frames", h[kOfsFrames], num_frames, static_cast<uint64_t>(h[kFrameSize]), bytes.size()));

  TriangleMatrix triangles(num_tris, 3);
  ByteReader tri_reader(bytes, name);
  RETURN_IF_ERROR(tri_reader.Skip(static_cast<size_t>(h[kOfsTris])));
  for (int t = 0; t < num_tris; ++t) {
    for (int c = 0; c < 3; ++c) {
      uint16_t idx = 0;
      RETURN_IF_ERROR(tri_reader.GetU16LE(&idx));
      if (idx >= num_xyz) {
        return CorruptStreamError(name + ": MD2 triangle " + std::to_string(t) + ": vertex index " +
                                  std::to_string(idx) + " out of range [0, " + std::to_string(num_xyz) + ")");
      }
      triangles(t, c) = idx;
    }
    RETURN_IF_ERROR(tri_reader.Skip(6));  // st[3]
  }

  // All sections are known to be inside the file from here on; the readers
  // still bound every access.
  PositionMatrix positions(num_frames, 3 * static_cast<Eigen::Index>(num_xyz));
  for (int f = 0; f < num_frames; ++f) {
    ByteReader fr(bytes, name);
    RETURN_IF_ERROR(
        fr.Skip(static_cast<size_t>(h[kOfsFrames]) + static_cast<size_t>(f) * static_cast<size_t>(h[kFrameSize])));
    float scale[3], translate[3];
    for (float& s : scale) RETURN_IF_ERROR(fr.GetF32LE(&s));
    for (float& t : translate) RETURN_IF_ERROR(fr.GetF32LE(&t));
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(scale[c]) || !std::isfinite(translate[c])) {
        return CorruptStreamError(name + ": MD2 frame " + std::to_string(f) + ": scale or translate is not finite");
      }
    }
    RETURN_IF_ERROR(fr.Skip(16));  // name
    double* row = positions.data() + static_cast<Eigen::Index>(f) * positions.cols();
    for (int v = 0; v < num_xyz; ++v) {
      uint8_t q[4];
      for (uint8_t& b : q) RETURN_IF_ERROR(fr.GetU8(&b));
      for (int c = 0; c < 3; ++c) {
        row[3 * v + c] = static_cast<double>(q[c]) * scale[c] + static_cast<double>(translate[c]);
      }
    }
  }
  AnimationMetadata metadata;
  metadata.source = name;
  return Animation(std::move(positions), std::move(triangles), std::move(metadata));
}

StatusOr<Animation> ReadMd2(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseMd2(bytes, path);
}

}  // namespace famc
