// Key-frame (frame 0) encoder: quantized positions, predicted over the
// connectivity (keyframe_shared.h), residuals coded with the project's
// adaptive arithmetic coder (DESIGN.md §4.7, §6).
//
// Payload layout (little-endian):
//   u8  quant_bits
//   f64 origin x, y, z; f64 step
//   u8  UEG order k for the residuals of x, y, z
//   arithmetic-coded: per vertex in traversal order, per axis, the signed
//   residual q - prediction (contexts per predictor kind and axis).
#pragma once

#include <cstdint>
#include <vector>

#include "codec/keyframe/keyframe_shared.h"

namespace famc {

struct EncodedKeyframe {
  std::vector<uint8_t> bytes;     // the payload above
  FramePositions reconstruction;  // V x 3, exactly what the decoder produces
  KeyframeGrid grid;
};

// positions: V x 3 (row v = vertex v), finite. triangles: T x 3, valid for V
// (may be empty). Fails on a bad option or non-finite input.
StatusOr<EncodedKeyframe> EncodeKeyframe(const FramePositions& positions, const TriangleMatrix& triangles,
                                         const KeyframeOptions& options);

}  // namespace famc
