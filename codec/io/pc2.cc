#include "codec/io/pc2.h"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <new>
#include <vector>

#include "codec/core/byte_io.h"
#include "codec/core/file_io.h"
#include "codec/io/io_util.h"

namespace famc {
namespace {

constexpr char kMagic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};

struct Pc2Header {
  int32_t num_points = 0, num_samples = 0;
  float start_frame = 0;
};

// The header (`head`: the file's first min(32, size) bytes) checked against
// the size of the whole file, before anything of the header's size is
// allocated.
StatusOr<Pc2Header> ParseHeader(std::span<const uint8_t> head, uint64_t file_size, const std::string& name) {
  if (file_size < static_cast<uint64_t>(kPc2HeaderBytes)) {
    return CorruptStreamError(name + ": truncated PC2 header: file has " + std::to_string(file_size) +
                              " bytes, the header needs " + std::to_string(kPc2HeaderBytes));
  }
  if (std::memcmp(head.data(), kMagic, sizeof(kMagic)) != 0) {
    return CorruptStreamError(name + ": not a PC2 file: the first 12 bytes are not \"POINTCACHE2\\0\"");
  }
  ByteReader reader(head, name);
  RETURN_IF_ERROR(reader.Skip(sizeof(kMagic)));
  int32_t version = 0;
  float sample_rate = 0;
  Pc2Header h;
  RETURN_IF_ERROR(reader.GetI32LE(&version));
  RETURN_IF_ERROR(reader.GetI32LE(&h.num_points));
  RETURN_IF_ERROR(reader.GetF32LE(&h.start_frame));
  RETURN_IF_ERROR(reader.GetF32LE(&sample_rate));
  RETURN_IF_ERROR(reader.GetI32LE(&h.num_samples));
  if (version != 1) {
    return UnsupportedVersionError(name + ": PC2 version " + std::to_string(version) + ", only version 1 is read");
  }
  if (h.num_points <= 0) {
    return CorruptStreamError(name + ": PC2 header: numPoints " + std::to_string(h.num_points) + " must be > 0");
  }
  if (h.num_samples <= 0) {
    return CorruptStreamError(name + ": PC2 header: numSamples " + std::to_string(h.num_samples) + " must be > 0");
  }
  // The size check comes before the allocation: the header alone must not be
  // able to ask for memory the file does not back.
  uint64_t expected = 0;
  const bool fits = io_internal::CheckedFileSize(kPc2HeaderBytes, static_cast<uint64_t>(h.num_points),
                                                 static_cast<uint64_t>(h.num_samples), 12, &expected);
  if (!fits || expected != file_size) {
    return CorruptStreamError(name + ": file has " + std::to_string(file_size) +
                              " bytes, but the PC2 header (numPoints " + std::to_string(h.num_points) +
                              ", numSamples " + std::to_string(h.num_samples) + ") implies " +
                              (fits ? std::to_string(expected) : std::string("more than 2^64")) + " = 32 + 12*" +
                              std::to_string(h.num_points) + "*" + std::to_string(h.num_samples));
  }
  if (!std::isfinite(h.start_frame)) {
    return CorruptStreamError(name + ": PC2 header: startFrame is not finite");
  }
  return h;
}

Animation MakeAnimation(PositionMatrix positions, const Pc2Header& h, const std::string& name) {
  AnimationMetadata metadata;
  metadata.source = name;
  metadata.start_frame = h.start_frame;
  return Animation(std::move(positions), TriangleMatrix(), std::move(metadata));
}

}  // namespace

StatusOr<Animation> ParsePc2(std::span<const uint8_t> bytes, const std::string& name) {
  ASSIGN_OR_RETURN(
      const Pc2Header h,
      ParseHeader(bytes.first(std::min(bytes.size(), static_cast<size_t>(kPc2HeaderBytes))), bytes.size(), name));
  ByteReader reader(bytes, name);
  RETURN_IF_ERROR(reader.Skip(static_cast<size_t>(kPc2HeaderBytes)));
  // 3·P fits in Eigen::Index because 12·P·S <= the real file size.
  PositionMatrix positions(h.num_samples, 3 * static_cast<Eigen::Index>(h.num_points));
  RETURN_IF_ERROR(io_internal::ReadFloatFrames(reader, io_internal::Endian::kLittle, h.num_samples, h.num_points, 0, 0,
                                               &positions));
  return MakeAnimation(std::move(positions), h, name);
}

StatusOr<Animation> ReadPc2(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {  // a pipe, say: its size is known once read
    ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
    return ParsePc2(bytes, path);
  }
  // A regular file is converted a few frames at a time, so its float32
  // bytes (12 per position) are not held beside the positions (24).
  ASSIGN_OR_RETURN(SequentialFile file, SequentialFile::Open(path));
  std::vector<uint8_t> head(static_cast<size_t>(std::min<uint64_t>(file.size(), kPc2HeaderBytes)));
  RETURN_IF_ERROR(file.Read(head));
  ASSIGN_OR_RETURN(const Pc2Header h, ParseHeader(head, file.size(), path));
  PositionMatrix positions;
  try {
    positions.resize(h.num_samples, 3 * static_cast<Eigen::Index>(h.num_points));
  } catch (const std::bad_alloc&) {
    return InvalidArgumentError(path + ": " + std::to_string(file.size()) + " bytes: too large to read into memory");
  }
  constexpr size_t kChunkBytes = size_t{8} << 20;
  const size_t frame_bytes = 12 * static_cast<size_t>(h.num_points);
  const int per_chunk = static_cast<int>(std::clamp<size_t>(kChunkBytes / frame_bytes, 1, INT32_MAX));
  std::vector<uint8_t> chunk;
  for (int f = 0; f < h.num_samples; f += per_chunk) {
    const int n = std::min(per_chunk, h.num_samples - f);
    chunk.resize(static_cast<size_t>(n) * frame_bytes);
    RETURN_IF_ERROR(file.Read(chunk));
    ByteReader reader(chunk, path);
    RETURN_IF_ERROR(
        io_internal::ReadFloatFrames(reader, io_internal::Endian::kLittle, n, h.num_points, f, f, &positions));
  }
  return MakeAnimation(std::move(positions), h, path);
}

StatusOr<std::vector<uint8_t>> EncodePc2(const Animation& animation, const std::string& name) {
  RETURN_IF_ERROR(animation.Validate(name));
  RETURN_IF_ERROR(animation.CheckFloat32Range(name));
  // An MDD's start frame is t0 * fps: beyond float32 it would become inf,
  // which ParsePc2 then refuses.
  const double start_frame = animation.metadata().start_frame;
  if (!(std::fabs(start_frame) <= static_cast<double>(FLT_MAX)))
    return InvalidArgumentError(name + ": start frame " + std::to_string(start_frame) +
                                " does not fit in float32 (PC2 startFrame)");
  ByteWriter w;
  // Byte by byte: a 12-byte PutBytes into the empty buffer trips a false
  // -Wstringop-overflow in GCC 12 -O2.
  for (char c : kMagic) w.PutU8(static_cast<uint8_t>(c));
  w.PutI32LE(1);
  w.PutI32LE(animation.num_vertices());
  w.PutF32LE(static_cast<float>(animation.metadata().start_frame));
  w.PutF32LE(1.0f);
  w.PutI32LE(animation.num_frames());
  const PositionMatrix& p = animation.positions();
  for (Eigen::Index f = 0; f < p.rows(); ++f) {
    for (Eigen::Index i = 0; i < p.cols(); ++i) w.PutF32LE(static_cast<float>(p(f, i)));
  }
  return w.Take();
}

Status WritePc2(const Animation& animation, const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, EncodePc2(animation, path));
  return WriteFileAtomic(path, bytes);
}

}  // namespace famc
