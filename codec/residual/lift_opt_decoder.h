// `lift-opt` residual decoder (layout in lift_opt_shared.h; DESIGN.md §5.2).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/residual/lift_opt_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Decodes an N x C block (N = rows >= 1, C = cols a positive multiple of 3;
// the caller has bounded N·C). The payload alone gives everything else.
// kCorruptStream prefixed with `name` and naming the byte or subband for a
// short payload, a bad step (NaN, infinite, negative, outside
// [kLiftOptMinStep, kLiftOptMaxStep]), a non-zero level in a skipped
// subband, a bad coefficient payload (truncated, trailing bytes) or a
// non-finite reconstruction. `spatial`: what the encoder was given
// (LiftOptParams::spatial).
StatusOr<SignalBlock> DecodeLiftOptResidual(std::span<const uint8_t> bytes, int rows, int cols, const std::string& name,
                                            const CsrAdjacency* spatial = nullptr);

// Steps 5 of lift_opt_shared.h, shared with the encoder so that its
// reconstruction is the decoder's bit for bit: levels (coded.rows.size() x
// cols, the coded rows only) dequantized with steps[s] (0: skipped, level
// must be 0), zeros elsewhere, then InverseLiftingReal over `rows` rows.
// kCorruptStream prefixed with `name` for a non-zero level in a skipped
// subband or a non-finite result.
StatusOr<SignalBlock> ReconstructLiftOpt(const IntSignalBlock& levels, const LiftOptCodedRows& coded,
                                         const std::vector<double>& steps, int rows, int cols, const std::string& name);

}  // namespace famc
