// FAMC `dct` residual encoder (layout and steps in dct_shared.h).
#pragma once

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/residual/dct_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

// residual: N x 3V (N >= 1, V >= 1), finite; bits in [kMinDctBits,
// kMaxDctBits]. The reconstruction is what DecodeDctResidual returns.
// `spatial`: the vertex adjacency (V vertices) for the coefficients'
// spatial prediction (coefficient_coding.h), or nullptr for none; the
// decoder must be given the same.
StatusOr<ResidualEncoding> EncodeDctResidual(const SignalBlock& residual, int bits,
                                             const CsrAdjacency* spatial = nullptr);

// The same bytes without the reconstruction (left empty) and without a copy
// of the block: *residual is transformed in place and freed (left empty)
// once quantized.
StatusOr<ResidualEncoding> EncodeDctResidualInPlace(SignalBlock* residual, int bits,
                                                    const CsrAdjacency* spatial = nullptr);

}  // namespace famc
