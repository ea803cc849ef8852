// Encoder of the `none` coder (chunk layout in none_shared.h).
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/none_shared.h"

namespace famc {

// Writes the three chunks of none_shared.h. The reconstruction is the input
// rounded to float32 (and back to double), with the same triangles.
// Fails (kInvalidArgument) on a coordinate outside the float32 range.
// Precondition: animation.Validate() is OK.
StatusOr<EncoderOutput> EncodeNone(const Animation& animation, const NoneOptions& options);

}  // namespace famc
