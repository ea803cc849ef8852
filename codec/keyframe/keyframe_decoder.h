// Key-frame (frame 0) decoder, the inverse of keyframe_encoder.h.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/keyframe/keyframe_shared.h"

namespace famc {

// Decodes `num_vertices` positions (V x 3) from `bytes`, given the same
// triangles the encoder had. `name` prefixes every error ("chunk 2 (frame0)").
// A malformed payload (bad bits or step, values off the grid, trailing or
// missing bytes) is a kCorruptStream error.
StatusOr<FramePositions> DecodeKeyframe(std::span<const uint8_t> bytes, int num_vertices,
                                        const TriangleMatrix& triangles, const std::string& name);

}  // namespace famc
