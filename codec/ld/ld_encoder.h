// FAMC `ld` residual encoder (layers in ld_layers.h; prediction, quantization
// and payload layout in ld_shared.h).
#pragma once

#include "codec/core/status.h"
#include "codec/ld/ld_shared.h"
#include "codec/mesh/animation.h"
#include "codec/signal/signal_block.h"

namespace famc {

// — either the skinning residuals of frames 1..F-1 or raw positions of all
// frames. triangles: T x 3 in [0, V) (empty: no spatial prediction beyond the
// base layer's zero). The reconstruction is exactly what DecodeLdResidual
// returns for the bytes (full decode); per coordinate |x - x̂| <= bin_j / 2.
// InvalidArgument for bad params (LdParams::Validate), shape, indices or a
// non-finite value (naming its row and column).
StatusOr<ResidualEncoding> EncodeLdResidual(const SignalBlock& signal, const TriangleMatrix& triangles,
                                            const LdParams& params);

// The same bytes without the reconstruction (left empty), made in *signal
// itself (each value is replaced by its reconstruction once its level is
// set: a prediction reads only values coded before it, as the decoder's
// does), which is freed (left empty) before the levels are entropy coded.
StatusOr<ResidualEncoding> EncodeLdResidualInPlace(SignalBlock* signal, const TriangleMatrix& triangles,
                                                   const LdParams& params);

}  // namespace famc
