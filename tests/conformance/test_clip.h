// The short clip of the conformance suite and of the golden streams: a tube
// of 3 affine parts, 24 rings of 8 vertices (192 vertices, 372 triangles),
// 12 frames at 25 fps, built from code (no data file), so that every build
// encodes exactly the same input.
#pragma once

#include <cstdint>
#include <vector>

#include "bench/micro/synthetic_motion.h"
#include "codec/mesh/animation.h"

namespace famc::testing {

inline constexpr int kClipFrames = 12;

inline Animation ConformanceClip() {
  Tube tube;
  tube.around = 8;
  tube.along = 24;
  std::vector<int32_t> labels;
  Animation a = PiecewiseAffineTube(tube, /*parts=*/3, kClipFrames, /*affine=*/true, &labels);
  a.mutable_metadata().fps = 25;
  return a;
}

}  // namespace famc::testing
