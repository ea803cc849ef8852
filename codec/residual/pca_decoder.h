// `pca` residual decoder (paper §3.1; payload layout in pca_shared.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/residual/pca_shared.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Decodes the rows x cols residual block (cols = 3V, the caller has bounded
// rows·cols) coded by EncodePcaResidual with the same partition
// (cluster_of_vertex: V entries in [0, num_clusters), every cluster
// non-empty; a bad partition is InvalidArgument). The result is bit for bit
// the encoder's ResidualEncoding::reconstruction.
// kCorruptStream, prefixed with `name` and naming the cluster / component
// and byte, for: a short payload, a wrong version, a stream length that does
// not match the bytes that follow (truncated or trailing bytes), r_k above
// min(3V_k, rows), a step index outside the grid, a Rice split above
// kPcaMaxRiceBits, a bad arithmetic stream, or a non-finite reconstruction;
// in version 2 also for a predictor above its range, a level the predictor
// takes out of int32, or the neighbour predictor without `adjacency` (the
// mesh's vertex adjacency, V entries, as the encoder's PcaLayout had it; a
// size that does not match is InvalidArgument).
StatusOr<SignalBlock> DecodePcaResidual(std::span<const uint8_t> bytes, int rows, int cols,
                                        std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                        const std::string& name, const CsrAdjacency* adjacency = nullptr);

}  // namespace famc
