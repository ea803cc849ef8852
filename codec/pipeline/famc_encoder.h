// The FAMC encoder (DESIGN.md §4, §5; issue 3): key frame, global motion,
// motion segmentation, per-cluster affine motion, skinning weights,
// closed-loop prediction and a residual coder (`lift` or `dct`). Stream
// layout and the reconstruction formula: famc_shared.h.
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/famc_shared.h"
#include "codec/segmentation/motion_segmentation.h"

namespace famc {

// Encodes `animation` (Animation::Validate OK; triangles needed unless
// options.clusters > 0). When `partition` is given (e.g. from
// ReadPartitionFile, the reference's --partition) it replaces the motion
// segmentation; it must have V entries. The output's reconstruction equals
// DecodeFamc of the chunks bit for bit (closed loop), and the chunks are
// byte-identical for any OpenMP thread count.
StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcOptions& options,
                                   FamcResidualMode mode, const Partition* partition = nullptr);

}  // namespace famc
