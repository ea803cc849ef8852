// Encoder of the `draco` baseline (method and chunk layout in draco_shared.h).
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/baselines/draco_shared.h"
#include "codec/mesh/animation.h"

namespace famc {

// Encodes every frame as an order-preserving Draco point cloud. The
// reconstruction is what the decoder returns: the encoder decodes its own
// Draco buffers, so the two agree bit for bit. Fails (kInvalidArgument) on
// invalid options, a coordinate outside the float32 range, a frame whose
// extent Draco's float32 quantization cannot represent, or V·F above
// kMaxStreamVertexFrames; (kInternal) when Draco refuses to encode.
// Precondition: animation.Validate() is OK.
StatusOr<BaselineEncoded> EncodeDraco(const Animation& animation, const DracoOptions& options);

}  // namespace famc
