// FAMC `lift` residual decoder (layout in lift_shared.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/residual/lift_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Decodes an N x C block (C a multiple of 3; the caller has bounded N·C).
// kCorruptStream prefixed with `name` for any malformed payload. `spatial`:
// what the encoder was given.
StatusOr<SignalBlock> DecodeLiftResidual(std::span<const uint8_t> bytes, int rows, int cols, const std::string& name,
                                         const CsrAdjacency* spatial = nullptr);

}  // namespace famc
