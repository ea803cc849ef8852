#include "codec/io/io_util.h"

#include <cctype>
#include <cmath>
#include <filesystem>

namespace famc::io_internal {

// Header counts come from the file, so the size arithmetic must not wrap:
// a wrapped product could equal the real file size and let a hostile header
// through to a huge allocation.
bool CheckedFileSize(uint64_t head, uint64_t count_a, uint64_t count_b, uint64_t record_bytes, uint64_t* size) {
  uint64_t n = 0;
  if (__builtin_mul_overflow(count_a, count_b, &n)) return false;
  if (__builtin_mul_overflow(n, record_bytes, &n)) return false;
  if (__builtin_add_overflow(n, head, &n)) return false;
  *size = n;
  return true;
}

Status ReadFloatFrames(ByteReader& reader, Endian endian, int num_frames, int num_vertices, int first_row,
                       int first_frame_number, PositionMatrix* positions) {
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(num_vertices);
  for (int f = 0; f < num_frames; ++f) {
    double* row = positions->data() + static_cast<Eigen::Index>(first_row + f) * cols;
    for (Eigen::Index i = 0; i < cols; ++i) {
      float value = 0;
      RETURN_IF_ERROR(endian == Endian::kLittle ? reader.GetF32LE(&value) : reader.GetF32BE(&value));
      // Checked here, while the frame number is known, rather than left to
      // Animation::Validate, so the message can name the frame and vertex.
      if (!std::isfinite(value)) {
        return CorruptStreamError(reader.name() + ": frame " + std::to_string(first_frame_number + f) + ", vertex " +
                                  std::to_string(i / 3) + ": coordinate is not finite (" + std::to_string(value) + ")");
      }
      row[i] = value;
    }
  }
  return Status::Ok();
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace famc::io_internal
