// The FAMC decoder, the inverse of famc_encoder.h (layout in famc_shared.h).
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/famc_shared.h"
#include "codec/residual/residual_coder.h"

namespace famc {

// Rebuilds the animation from the chunks alone, with `residual` decoding
// the residual chunk (built from the header's parameters, which say only
// whether there is a motion model). Checks the chunk set, V·F <=
// kMaxStreamVertexFrames before allocating, and every payload; errors are
// kCorruptStream naming the stream and the chunk. `partial`: only for a
// residual decoder that DecodesPartially().
StatusOr<Animation> DecodeFamc(const ParsedStream& stream, const ResidualDecoder& residual,
                               const PartialDecode& partial = {});

}  // namespace famc
