// Decoder of the `draco` baseline (method and chunk layout in draco_shared.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/draco_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Rebuilds the animation from the three payloads. Checks the header counts
// before allocating, every per-frame length against the bytes left, the start
// of each Draco buffer (draco_shared.h: our layout, V points) before libdraco
// runs on it, that it decodes to a point cloud of exactly V points with a
// 3-component position attribute and uses all of its bytes, and that every
// coordinate is finite. Errors are kCorruptStream naming the chunk and the
// frame.
StatusOr<Animation> DecodeDraco(const BaselineChunks& chunks, const DracoOptions& options);

// Decodes one frame's Draco buffer into frame `frame` of `out` (V = its
// num_vertices()). `where` prefixes errors. Shared with the encoder, which
// decodes its own buffers to build the exact reconstruction.
Status DecodeDracoFrame(std::span<const uint8_t> bytes, int frame, const std::string& where, Animation* out);

}  // namespace famc
