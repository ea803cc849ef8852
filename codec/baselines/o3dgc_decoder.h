// Decoder of the `o3dgc` baseline (scheme and layout in o3dgc_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/o3dgc_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Rebuilds the animation from the three payloads. Checks the header counts
// and that each arithmetic stream is long enough to hold the values the
// header declares (every value costs at least its significance bin:
// MaxBinsInStream, arithmetic_decoder.h) before allocating, the grid box
// (finite, min <= max), every lifting stage against kO3dgcMaxCoefficient,
// every grid index against [0, 2^q − 1] and each stream's termination.
// Errors are kCorruptStream naming the chunk (and the frame and vertex where
// a value is wrong).
StatusOr<Animation> DecodeO3dgc(const BaselineChunks& chunks, const O3dgcOptions& options);

}  // namespace famc
