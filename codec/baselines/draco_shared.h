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
// Chunks (rate categories in brackets, stream_ids.h):
//   kConnectivity [frame0]    codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]    frame 0's Draco buffer (the whole payload)
//   kResidual     [residual]  frames 1..F−1, each: varint length L, then the
//                             frame's Draco buffer of L bytes (absent when F = 1)
#pragma once

#include "codec/core/status.h"

namespace famc {

inline constexpr int kDracoMinBits = 1;
inline constexpr int kDracoMaxBits = 30;
inline constexpr int kDracoMinLevel = 0;
inline constexpr int kDracoMaxLevel = 10;

struct DracoOptions {
  int qp = 11;  // position quantization bits over each frame's bounding cube, [1, 30]
  int cl = 7;   // Draco compression level (speed = 10 − cl), [0, 10]
  Status Validate() const;
};

}  // namespace famc
