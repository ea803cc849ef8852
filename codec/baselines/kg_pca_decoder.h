// Decoder of the `kg-pca` baseline (layout in kg_pca_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/kg_pca_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Rebuilds the animation from the three payloads; every parameter it needs
// is in the bytes (`options` is only validated). Checks the header counts
// before allocating, the steps (finite, > 0), r <= min(F−1, 3V), the LPC
// order, the mean mode, every value count against its stream's size
// (MaxBinsInStream, arithmetic_decoder.h), step indices, LPC integers, Rice splits and level
// magnitudes, that each arithmetic stream ends where its chunk says, and
// that every decoded position is finite. Errors are kCorruptStream naming
// the chunk.
StatusOr<Animation> DecodeKgPca(const BaselineChunks& chunks, const KgPcaOptions& options);

}  // namespace famc
