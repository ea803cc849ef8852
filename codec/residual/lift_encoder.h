// FAMC `lift` residual encoder (layout and steps in lift_shared.h).
#pragma once

#include <cstdint>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/residual/lift_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

// residual: N x 3V (N >= 1, V >= 1), finite. bits in [kMinLiftBits,
// kMaxLiftBits]. Peak error per coordinate: half a quantization step,
// (max_j - min_j) / (2 (2^bits - 1)).
// `spatial`: as EncodeDctResidual (dct_encoder.h).
StatusOr<ResidualEncoding> EncodeLiftResidual(const SignalBlock& residual, int bits,
                                              const CsrAdjacency* spatial = nullptr);

// The same bytes without the reconstruction (left empty), freeing *residual
// (left empty) as soon as it is quantized.
StatusOr<ResidualEncoding> EncodeLiftResidualInPlace(SignalBlock* residual, int bits,
                                                     const CsrAdjacency* spatial = nullptr);

}  // namespace famc
