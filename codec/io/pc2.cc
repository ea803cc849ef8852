#include "codec/io/pc2.h"

#include <cfloat>
#include <cmath>
#include <cstring>

#include "codec/core/byte_io.h"
#include "codec/core/file_io.h"
#include "codec/io/io_util.h"

namespace famc {
namespace {

constexpr char kMagic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};

}  // namespace

StatusOr<Animation> ParsePc2(std::span<const uint8_t> bytes, const std::string& name) {
  if (bytes.size() < static_cast<size_t>(kPc2HeaderBytes)) {
    return CorruptStreamError(name + ": truncated PC2 header: file has " + std::to_string(bytes.size()) +
                              " bytes, the header needs " + std::to_string(kPc2HeaderBytes));
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return CorruptStreamError(name + ": not a PC2 file: the first 12 bytes are not \"POINTCACHE2\\0\"");
  }
  ByteReader reader(bytes, name);
  RETURN_IF_ERROR(reader.Skip(sizeof(kMagic)));
  int32_t version = 0, num_points = 0, num_samples = 0;
  float start_frame = 0, sample_rate = 0;
  RETURN_IF_ERROR(reader.GetI32LE(&version));
  RETURN_IF_ERROR(reader.GetI32LE(&num_points));
  RETURN_IF_ERROR(reader.GetF32LE(&start_frame));
  RETURN_IF_ERROR(reader.GetF32LE(&sample_rate));
  RETURN_IF_ERROR(reader.GetI32LE(&num_samples));
  if (version != 1) {
    return UnsupportedVersionError(name + ": PC2 version " + std::to_string(version) + ", only version 1 is read");
  }
  if (num_points <= 0) {
    return CorruptStreamError(name + ": PC2 header: numPoints " + std::to_string(num_points) + " must be > 0");
  }
  if (num_samples <= 0) {
    return CorruptStreamError(name + ": PC2 header: numSamples " + std::to_string(num_samples) + " must be > 0");
  }
  // The size check comes before the allocation: the header alone must not be
  // able to ask for memory the file does not back.
  uint64_t expected = 0;
  const bool fits = io_internal::CheckedFileSize(kPc2HeaderBytes, static_cast<uint64_t>(num_points),
                                                 static_cast<uint64_t>(num_samples), 12, &expected);
  if (!fits || expected != bytes.size()) {
    return CorruptStreamError(name + ": file has " + std::to_string(bytes.size()) +
                              " bytes, but the PC2 header (numPoints " + std::to_string(num_points) + ", numSamples " +
                              std::to_string(num_samples) + ") implies " +
                              (fits ? std::to_string(expected) : std::string("more than 2^64")) + " = 32 + 12*" +
                              std::to_string(num_points) + "*" + std::to_string(num_samples));
  }
  if (!std::isfinite(start_frame)) {
    return CorruptStreamError(name + ": PC2 header: startFrame is not finite");
  }
  // 3·P fits in Eigen::Index because 12·P·S <= the real file size.
  PositionMatrix positions(num_samples, 3 * static_cast<Eigen::Index>(num_points));
  RETURN_IF_ERROR(
      io_internal::ReadFloatFrames(reader, io_internal::Endian::kLittle, num_samples, num_points, 0, 0, &positions));
  AnimationMetadata metadata;
  metadata.source = name;
  metadata.start_frame = start_frame;
  return Animation(std::move(positions), TriangleMatrix(), std::move(metadata));
}

StatusOr<Animation> ReadPc2(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParsePc2(bytes, path);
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
