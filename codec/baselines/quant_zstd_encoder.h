// Encoder of the `quant-zstd` baseline (layout and measurements in
// quant_zstd_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/quant_zstd_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Quantizes every coordinate to options.q bits on the grid of the whole
// sequence's bounding box and writes the three payloads of
// quant_zstd_shared.h. The reconstruction is the grid value of every
// coordinate (error per coordinate <= QuantGrid::Step(c) / 2).
// Fails (kInvalidArgument) on invalid options, V·F > kMaxStreamVertexFrames or a
// box whose extent is not finite. Precondition: animation.Validate() is OK.
StatusOr<BaselineEncoded> EncodeQuantZstd(const Animation& animation, const QuantZstdOptions& options);

}  // namespace famc
