// The `none` coder (STYLE.md lesson 7): raw float32 positions, no
// prediction, no entropy coding. It measures the harness's overhead and pins
// every metric at its boundary value (the only error is float32 rounding).
//
// Chunks (all little-endian), in this order:
//   kConnectivity   T x 3 u32 vertex indices (T from the header; 12·T bytes,
//                   present even when T = 0)
//   kFrame0         frame 0: V x 3 float32, x0 y0 z0 x1 ... (12·V bytes)
//   kRawPositions   frames 1..F-1, frame-major, each like kFrame0
//                   (12·V·(F-1) bytes; absent when F = 1)
// Rate categories: connectivity and frame 0 count as "frame0", the raw
// positions as "residual" (stream_ids.h).
#pragma once

#include "codec/core/status.h"

namespace famc {

// The none coder has no parameters; the struct exists so that it plugs into
// the registry like every other coder.
struct NoneOptions {
  Status Validate() const { return Status::Ok(); }
};

// Bytes per vertex per frame: three float32 coordinates.
inline constexpr size_t kNoneBytesPerVertex = 12;
// Bytes per triangle: three u32 indices.
inline constexpr size_t kNoneBytesPerTriangle = 12;

}  // namespace famc
