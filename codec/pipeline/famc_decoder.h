// The FAMC decoder, the inverse of famc_encoder.h (layout in famc_shared.h).
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/famc_shared.h"

namespace famc {

// Rebuilds the animation from the chunks alone: every parameter the decoder
// needs is in the chunks, except `options.skinning` of an ld stream, which
// the header's parameters give (the registry sets `options` from them).
// Checks the chunk set, V·F <= kMaxFamcSamples before allocating, and every
// payload; errors are kCorruptStream naming the stream and the chunk.
// `partial` (ld streams only): spatial layers or B frames to leave out.
StatusOr<Animation> DecodeFamc(const ParsedStream& stream, FamcResidualMode mode,
                               const FamcOptions& options = {}, const DecodeInputs& partial = {});

}  // namespace famc
