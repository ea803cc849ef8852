// The FAMC encoder (DESIGN.md §4, §5): key frame, global motion, motion
// segmentation, per-cluster affine motion, skinning weights, closed-loop
// prediction, and a residual coder behind the interface of
// codec/residual/residual_coder.h. Stream layout and the reconstruction
// formula: famc_shared.h.
#pragma once

#include <string>

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/famc_shared.h"
#include "codec/residual/residual_coder.h"

namespace famc {

// Encodes `animation` (Animation::Validate OK; triangles needed unless
// options.clusters > 0; options within FamcMotionParams' ranges, else
// kInvalidArgument naming the key) with `residual` as the residual coder; `coder_name`
// names it in messages. When inputs.partition is given (e.g. from
// ReadPartitionFile, the reference's --partition) it replaces the motion
// segmentation; it must have V entries, and a residual coder without a motion
// model refuses it. The output's reconstruction equals DecodeFamc of the
// chunks bit for bit (closed loop), and the chunks are byte-identical for any
// OpenMP thread count.
//
// The motion is coded at whatever qAT the residual coder asks for
// (MotionCandidates); the segmentation runs once. The side bytes it is
// offered count inputs.container_header_bytes, the framing of every chunk
// and the side-information payloads (not frame 0 or the connectivity).
StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcMotionOptions& options,
                                   const ResidualEncoder& residual, const std::string& coder_name,
                                   const EncodeInputs& inputs = {});

}  // namespace famc
