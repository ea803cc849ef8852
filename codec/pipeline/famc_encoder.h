// The FAMC encoder (DESIGN.md §4, §5; issues 3 and 4): key frame, global
// motion, motion segmentation, per-cluster affine motion, skinning weights,
// closed-loop prediction and a residual coder (`lift`, `dct`, `pca` or
// `lift-opt`). Stream layout and the reconstruction formula: famc_shared.h.
#pragma once

#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/famc_shared.h"
#include "codec/segmentation/motion_segmentation.h"

namespace famc {

// Encodes `animation` (Animation::Validate OK; triangles needed unless
// options.clusters > 0). When inputs.partition is given (e.g. from
// ReadPartitionFile, the reference's --partition) it replaces the motion
// segmentation; it must have V entries. The output's reconstruction equals
// DecodeFamc of the chunks bit for bit (closed loop), and the chunks are
// byte-identical for any OpenMP thread count.
//
// Rate-targeted modes (IsRateTargeted): the residual gets the bytes of the
// target (TargetBytes) left after inputs.container_header_bytes, the chunk
// framing and the side-information chunks (global motion, partition,
// affine, weights); frame 0 and the connectivity are outside the target, as
// in every FAMC-comparable rate. A target below the side information is an
// InvalidArgument error that gives both figures. With qAT = 0 they code
// twice (famc_shared.h MatchedQatForError); the segmentation runs once.
StatusOr<EncoderOutput> EncodeFamc(const Animation& animation, const FamcOptions& options,
                                   FamcResidualMode mode, const EncodeInputs& inputs = {});

}  // namespace famc
