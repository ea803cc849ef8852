#include "codec/io/mdd.h"

#include <cfloat>
#include <cmath>
#include <cstdio>

#include "codec/core/byte_io.h"
#include "codec/core/file_io.h"
#include "codec/io/io_util.h"

namespace famc {

StatusOr<Animation> ParseMdd(std::span<const uint8_t> bytes, const std::string& name, bool skip_rest_block) {
  ByteReader reader(bytes, name);
  int32_t num_frames = 0, num_points = 0;
  if (bytes.size() < 8) {
    return CorruptStreamError(name + ": truncated MDD header: file has " + std::to_string(bytes.size()) +
                              " bytes, the header needs 8");
  }
  RETURN_IF_ERROR(reader.GetI32BE(&num_frames));
  RETURN_IF_ERROR(reader.GetI32BE(&num_points));
  if (num_frames <= 0) {
    return CorruptStreamError(name + ": MDD header: frame count " + std::to_string(num_frames) + " must be > 0");
  }
  if (num_points <= 0) {
    return CorruptStreamError(name + ": MDD header: point count " + std::to_string(num_points) + " must be > 0");
  }
  const auto f64 = static_cast<uint64_t>(num_frames);
  const auto v64 = static_cast<uint64_t>(num_points);
  // Both the plain and the rest-pose size are computed before anything is
  // allocated, so the error can say which of the two the file is close to.
  const uint64_t head = 8 + 4 * f64;  // cannot overflow: F < 2^31
  uint64_t expected = 0, with_rest = 0;
  const bool fits = io_internal::CheckedFileSize(head, v64, f64, 12, &expected);
  const bool rest_fits = io_internal::CheckedFileSize(head, v64, f64 + 1, 12, &with_rest);
  bool has_rest_block = false;
  if (!fits || expected != bytes.size()) {
    if (rest_fits && with_rest == bytes.size()) {
      if (!skip_rest_block) {
        return CorruptStreamError(name + ": file has " + std::to_string(bytes.size()) + " bytes = 8 + 4*" +
                                  std::to_string(num_frames) + " + 12*" + std::to_string(num_points) + "*(" +
                                  std::to_string(num_frames) + "+1): it has one extra rest-pose block of " +
                                  std::to_string(num_points) +
                                  " points, as old Blender exporters wrote; use --mdd-skip-rest-block to drop it");
      }
      has_rest_block = true;
    } else {
      return CorruptStreamError(
          name + ": file has " + std::to_string(bytes.size()) + " bytes, but the MDD header (" +
          std::to_string(num_frames) + " frames, " + std::to_string(num_points) + " points) implies " +
          (fits ? std::to_string(expected) : std::string("more than 2^64")) + " = 8 + 4*" + std::to_string(num_frames) +
          " + 12*" + std::to_string(num_points) + "*" + std::to_string(num_frames));
    }
  }
  std::vector<float> times(static_cast<size_t>(num_frames));
  for (int f = 0; f < num_frames; ++f) {
    RETURN_IF_ERROR(reader.GetF32BE(&times[static_cast<size_t>(f)]));
    if (!std::isfinite(times[static_cast<size_t>(f)])) {
      return CorruptStreamError(name + ": frame " + std::to_string(f) + ": time is not finite");
    }
  }
  // Blender's exporter put the rest pose before frame 0.
  if (has_rest_block) RETURN_IF_ERROR(reader.Skip(12 * static_cast<size_t>(num_points)));
  PositionMatrix positions(num_frames, 3 * static_cast<Eigen::Index>(num_points));
  RETURN_IF_ERROR(
      io_internal::ReadFloatFrames(reader, io_internal::Endian::kBig, num_frames, num_points, 0, 0, &positions));
  AnimationMetadata metadata;
  metadata.source = name;
  // The average step over the whole clip, not t1 - t0: exporters round each
  // time to float32, and one step carries that rounding alone.
  if (num_frames >= 2) {
    const double span = static_cast<double>(times.back()) - times.front();
    if (span > 0) {
      metadata.fps = (num_frames - 1) / span;
      // Tiny steps (1e-45 s) would give an fps no figure accepts: refused
      // here, where the file can be named.
      if (metadata.fps > kMaxFps) {
        char text[160];
        std::snprintf(text, sizeof text, ": frame times %.9g .. %.9g s over %d frames give %.6g fps, above %g",
                      static_cast<double>(times.front()), static_cast<double>(times.back()), num_frames, metadata.fps,
                      kMaxFps);
        return CorruptStreamError(name + text);
      }
      metadata.start_frame = times.front() * metadata.fps;
    }
  }
  return Animation(std::move(positions), TriangleMatrix(), std::move(metadata));
}

StatusOr<Animation> ReadMdd(const std::string& path, bool skip_rest_block) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseMdd(bytes, path, skip_rest_block);
}

StatusOr<std::vector<uint8_t>> EncodeMdd(const Animation& animation, const std::string& name) {
  RETURN_IF_ERROR(animation.Validate(name));
  RETURN_IF_ERROR(animation.CheckFloat32Range(name));
  const double fps = animation.metadata().fps;
  if (!(fps > 0) || !std::isfinite(fps)) {
    return InvalidArgumentError(name + ": metadata fps " + std::to_string(fps) +
                                " must be > 0 to write MDD frame times");
  }
  ByteWriter w;
  w.PutI32BE(animation.num_frames());
  w.PutI32BE(animation.num_vertices());
  for (int f = 0; f < animation.num_frames(); ++f) {
    // A tiny fps (1e-300 Hz) puts the times beyond float32, where they would
    // become inf (and a float cast of them is undefined).
    const double t = (animation.metadata().start_frame + f) / fps;
    if (!(std::fabs(t) <= static_cast<double>(FLT_MAX)))
      return InvalidArgumentError(name + ": frame " + std::to_string(f) + ": time " + std::to_string(t) + " s (fps " +
                                  std::to_string(fps) + ") does not fit in float32");
    w.PutF32BE(static_cast<float>(t));
  }
  const PositionMatrix& p = animation.positions();
  for (Eigen::Index f = 0; f < p.rows(); ++f) {
    for (Eigen::Index i = 0; i < p.cols(); ++i) w.PutF32BE(static_cast<float>(p(f, i)));
  }
  return w.Take();
}

Status WriteMdd(const Animation& animation, const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, EncodeMdd(animation, path));
  return WriteFileAtomic(path, bytes);
}

}  // namespace famc
