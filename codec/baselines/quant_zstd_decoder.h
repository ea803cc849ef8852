// Decoder of the `quant-zstd` baseline (layout in quant_zstd_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/quant_zstd_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Rebuilds the animation from the three payloads. Checks the header counts
// before allocating, the grid box (finite, min <= max), every zstd frame's
// declared size against the header's V and F, and that every accumulated grid
// index stays in [0, 2^q − 1]. Errors are kCorruptStream naming the chunk
// (and the frame and vertex where a value is wrong).
StatusOr<Animation> DecodeQuantZstd(const BaselineChunks& chunks, const QuantZstdOptions& options);

}  // namespace famc
