// FAMC `dct` residual encoder (layout and steps in dct_shared.h).
#pragma once

#include "codec/core/status.h"
#include "codec/residual/dct_shared.h"
#include "codec/residual/lift_encoder.h"  // ResidualEncoding
#include "codec/residual/signal_block.h"

namespace famc {

// residual: N x 3V (N >= 1, V >= 1), finite; bits in [kMinDctBits,
// kMaxDctBits]. The reconstruction is what DecodeDctResidual returns.
StatusOr<ResidualEncoding> EncodeDctResidual(const SignalBlock& residual, int bits);

}  // namespace famc
