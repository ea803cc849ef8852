// FAMC `ld` residual decoder (payload layout in ld_shared.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/ld/ld_shared.h"
#include "codec/mesh/animation.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Decodes an N x C block (rows = N >= 1, cols = C = 3V; the caller has bounded
// N·C) coded by EncodeLdResidual with the same connectivity: the decoder
// rebuilds the layers from `triangles` alone. Partial decodes (options)
// return a full-size N x C block: vertices of skipped layers at the mean of
// their rings, skipped B frames interpolated linearly in time between their
// enclosing I/P frames; the streams they would need are not parsed.
// kCorruptStream prefixed with `name` and the byte offset or stream for any
// malformed payload (short, bad header field, layer count not matching the
// connectivity, bad arithmetic stream, trailing bytes, non-finite output);
// InvalidArgument for a bad shape, triangle index or option.
StatusOr<SignalBlock> DecodeLdResidual(std::span<const uint8_t> bytes, int rows, int cols,
                                       const TriangleMatrix& triangles, const std::string& name,
                                       const LdDecodeOptions& options = {});

}  // namespace famc
