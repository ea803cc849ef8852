// Decoder of the `none` coder (chunk layout in none_shared.h).
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/none_shared.h"

namespace famc {

// Rebuilds the animation from the parsed stream. Checks that the chunk set is
// exactly the one of none_shared.h and every payload length matches the
// header's V, F, T before allocating; then checks indices < V and finite
// coordinates. Errors (kCorruptStream) name the stream and the chunk.
StatusOr<Animation> DecodeNone(const ParsedStream& stream, const NoneOptions& options);

}  // namespace famc
