// Encoder of the `o3dgc` baseline (scheme and layout in o3dgc_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/o3dgc_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Quantizes every coordinate to options.q bits on the grid of the whole
// sequence's bounding box (QuantGrid of quant_grid.h, as quant-zstd), codes
// frame 0's indices on their own and the 5/3 lifting coefficients of every
// vertex coordinate's trajectory k_t − k_0 (t = 1..F−1), and writes the three
// payloads of o3dgc_shared.h. The reconstruction is the grid value of every
// coordinate (the lifting is lossless: error per coordinate <=
// QuantGrid::Step(c) / 2).
// Fails (kInvalidArgument) on invalid options, V·F > kMaxStreamVertexFrames, a
// box whose extent is not finite, or (never seen on real data) a lifting
// value beyond kO3dgcMaxCoefficient. Precondition: animation.Validate() is OK.
StatusOr<BaselineEncoded> EncodeO3dgc(const Animation& animation, const O3dgcOptions& options);

}  // namespace famc
