// Helpers shared by the binary point-cache readers and writers of codec/io
// (PC2, MDD, MD2). Internal to the io stage: other stages include
// codec/io/animation_io.h or a format header instead.
#pragma once

#include <cstdint>
#include <string>

#include "codec/core/byte_io.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc::io_internal {

// Byte order of the float32 coordinates of a point cache.
enum class Endian { kLittle, kBig };

// The expected size of a file made of `head` bytes followed by `count_a` x
// `count_b` records of `record_bytes` each, computed without overflow: returns
// false when the product does not fit in 64 bits (then no file can match, and
// a hostile header is rejected before anything is allocated from it).
bool CheckedFileSize(uint64_t head, uint64_t count_a, uint64_t count_b, uint64_t record_bytes, uint64_t* size);

// Reads `num_frames` x `num_vertices` x 3 float32 (frame-major, x y z per
// vertex) from `reader` into rows [first_row, first_row + num_frames) of
// `positions` (F x 3V, see animation.h). Every value must be finite; the
// error names the file, the frame (numbered from `first_frame_number`) and the
// vertex. Precondition: the caller checked that the bytes are there.
Status ReadFloatFrames(ByteReader& reader, Endian endian, int num_frames, int num_vertices, int first_row,
                       int first_frame_number, PositionMatrix* positions);

// Lower-case extension of `path` including the dot (".pc2"), "" if none.
std::string LowerExtension(const std::string& path);

}  // namespace famc::io_internal
