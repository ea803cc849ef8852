// The `draco` baseline (issue 6): every frame compressed on its own with
// Google Draco (libdraco, Debian libdraco-dev), what a practitioner with a
// static mesh coder at hand would do.
//
// Vertex correspondence. Draco's mesh encoders (edgebreaker) reorder and
// de-duplicate vertices, and its kd-tree point-cloud encoder reorders points,
// so neither can be used as is. Each frame is instead encoded as a POINT
// CLOUD of V points with one position attribute (float32, identity point ->
// value mapping) using Draco's sequential point-cloud method
// (POINT_CLOUD_SEQUENTIAL_ENCODING), which writes the values in point order:
// decoded point i is vertex i, with no mapping to transmit. The triangles,
// which a point cloud does not carry, are sent once in the kConnectivity
// chunk with the project's connectivity coder. Every byte the decoder reads
// is in the stream: Draco's own per-frame header and quantization parameters
// (origin and range of that frame's box) included.
//
// Quantization is Draco's: `qp` bits over each frame's own bounding cube
// (range = the frame's largest axis extent), so the error per coordinate is
// at most half of range / (2^qp − 1), plus float32 rounding. The compression
// level `cl` maps to Draco's speed options as speed = 10 − cl (encode and
// decode), Draco's own convention.
//
// Hostile input: libdraco allocates from the counts inside a buffer (its
// point count drives the attribute buffers: 100 million points in a 3 KB
// frame asked 2.7 GB and 28 s before our check against V could run), and it
// has no allocator hook or memory cap to give it. So the decoder parses the
// fixed start of every frame's buffer itself, BEFORE libdraco sees it, and
// accepts only what our encoder writes (kDracoFramePrefixBytes):
//   "DRACO", u8 major version (kDracoBitstreamMajor; any minor), u8 encoder
//   type 0 (point cloud), u8 method 0 (sequential), u16 flags 0 (no
//   metadata), i32 point count (must be the header's V), then the attribute
//   layout kDracoAttributeLayout: 1 attributes decoder holding 1 attribute,
//   POSITION, float32, 3 components, not normalized, unique id 0, decoded by
//   the quantization decoder.
// What libdraco then allocates is bounded by V (itself under the decoding
// limit, codec/pipeline/coder.h DecodeLimits) and by the buffer's bytes.
//
// Chunks (rate categories in brackets, stream_ids.h):
//   kConnectivity [frame0]    codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]    frame 0's Draco buffer (the whole payload)
//   kResidual     [residual]  frames 1..F−1, each: varint length L, then the
//                             frame's Draco buffer of L bytes (absent when F = 1)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "codec/core/status.h"

namespace famc {

inline constexpr int kDracoMinBits = 1;
inline constexpr int kDracoMaxBits = 30;
inline constexpr int kDracoMinLevel = 0;
inline constexpr int kDracoMaxLevel = 10;

// The start of every frame's Draco buffer (see "Hostile input" above).
inline constexpr size_t kDracoFramePrefixBytes = 23;
inline constexpr uint8_t kDracoBitstreamMajor = 2;
inline constexpr size_t kDracoPointCountOffset = 11;  // i32 LE
inline constexpr size_t kDracoAttributeLayoutOffset = 15;
inline constexpr std::array<uint8_t, 8> kDracoAttributeLayout = {1, 1, 0, 9, 3, 0, 0, 2};

struct DracoOptions {
  int qp = 11;  // position quantization bits over each frame's bounding cube, [1, 30]
  int cl = 7;   // Draco compression level (speed = 10 − cl), [0, 10]
  Status Validate() const;
};

}  // namespace famc
