// MDD point caches (DESIGN.md §3), read and written.
//
// Layout, big-endian:
//   int32 F (frames), int32 V (points), F float32 times in seconds,
//   then F x V x 3 float32, frame-major (frame f = x0 y0 z0 x1 ...).
// The file size must be 8 + 4F + 12·V·F. Old Blender exporters wrote one extra
// rest-pose block of V points between the times and frame 0, giving
// 8 + 4F + 12·V·(F+1): that size is detected and, unless the caller asks to
// drop the block, rejected with a message that says so.
//
// Metadata on read: when F >= 2 and the times increase, fps = (F−1) / (t_last −
// t_0) and start_frame = t_0·fps, and a derived fps above kMaxFps (times
// 1e-45 s apart) is an error naming the file; otherwise fps stays 25 (the
// FAMC convention) and start_frame = 0. On write: time of frame f =
// (start_frame + f) / fps. An MDD has no connectivity (no triangles).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// Decodes MDD bytes. `name` (the file name) starts every error message.
// Checks: F > 0, V > 0, the size against the header (both numbers named;
// overflow-safe and before any allocation), finite times and coordinates,
// the fps the times give (see above).
// skip_rest_block: accept the rest-pose variant by dropping its first block.
StatusOr<Animation> ParseMdd(std::span<const uint8_t> bytes, const std::string& name, bool skip_rest_block = false);

// Reads a .mdd file (ParseMdd on its bytes; metadata.source = path).
StatusOr<Animation> ReadMdd(const std::string& path, bool skip_rest_block = false);

// Encodes as MDD float32 (no rest-pose block). Fails on a coordinate outside
// float32's range or fps <= 0. Positions are rounded to float32.
StatusOr<std::vector<uint8_t>> EncodeMdd(const Animation& animation, const std::string& name);

// EncodeMdd, then an atomic write (nothing at `path` on failure).
Status WriteMdd(const Animation& animation, const std::string& path);

}  // namespace famc
