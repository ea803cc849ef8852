// What the FAMC encoder and decoder agree on, whatever the residual coder:
// the motion options, the stream layout and the reconstruction formula
// (DESIGN.md §4, §5, §9).
//
// Chunks, in this order (all little-endian; payload layouts in the files named):
//   kConnectivity  triangles                     keyframe/connectivity_coder.h
//   kFrame0        frame 0 at qFrame0 bits       keyframe/keyframe_encoder.h
//   kGlobalMotion  F x 3 barycenters, DCT at qGlobal bits   skinning/motion_coding.h
//   kPartition     cluster id per vertex                    skinning/motion_coding.h
//   kAffine        control-point trajectories, DCT at qAT   skinning/motion_coding.h
//   kWeights       skinning weights at qWeights bits        skinning/motion_coding.h
//   kResidual      frames 1..F-1 (absent when F = 1), the residual coder's
//                  payload (residual/<coder>_shared.h, ld/ld_shared.h)
//
// Model (decoder side; the encoder computes the same from its decoded copies,
// closed loop, DESIGN.md §4.5):
//   G_t   decoded barycenter of frame t
//   R     decoded frame 0 minus G_0 (the skinning reference chi_1)
//   P_t   PredictPositions(R, decoded transforms, dequantized weights)
//   frame 0   = the decoded key frame exactly (no residual: FAMC streams
//               start at frame 1, DESIGN.md §4.7)
//   frame t>0 = (P_t + E_t) + G_t, E = decoded residual row t-1.
// The whole sequence is one segment (DESIGN.md §4.6 sizeAnimSeg = F).
#pragma once

#include <cstdint>
#include <vector>

#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/signal/signal_block.h"
#include "codec/skinning/prediction.h"

namespace famc {

// The motion-model parameters every FAMC coder shares (DESIGN.md §4). The
// ranges are in FamcMotionParams(); a residual coder's own options are its
// own struct (codec/residual/residual_coder.h).
inline constexpr int kMinQat = 4, kMaxQat = 24;  // bits of the affine DCT coefficients
inline constexpr int kMaxClusters = 1000000;
// How the motion side information is chosen (docs/motion.md):
//   kFamc  the standard's rules: K = clusters, one step per cluster from its
//          largest AC coefficient at qAT bits, qAT from the residual coder's
//          matched rule or rate control (the paper's configuration);
//   kRdo   rate-distortion optimized: steps that give every cluster the same
//          error per bit in the vertex domain, a dead zone, and qAT (and K)
//          searched with the residual coded for real, kept by a Lagrangian
//          cost of the stream's bytes and the decoded error.
// Both decode with the same decoder: every choice is in the chunks.
enum class MotionMode { kFamc = 0, kRdo = 1 };

struct FamcMotionOptions {
  MotionMode motion = MotionMode::kFamc;
  int qAT = 0;                 // bits of the control-point DCT coefficients, [kMinQat, kMaxQat];
                               // 0 = chosen by the residual coder (its matched rule or rate control)
  int clusters = 30;           // target cluster count K, [0, kMaxClusters]; 0 = use globalRMSE
  double globalRMSE = 0.0025;  // threshold mode: affine-fit RMSE / diag0, (0, 1)
  double ratioWeights = 0.05;  // weight pruning ratio (dimensionless), [0, 1]
  int qWeights = 0;            // bits per skinning weight, [1, 31]; 0 = the residual coder's
                               // ResidualEncoder::MatchedQweights
  int qFrame0 = 14;            // bits per coordinate of frame 0, [4, 24]
  int qGlobal = 16;            // bits of the global-motion DCT coefficients, [4, 24]
  Status Validate() const { return Status::Ok(); }  // no cross-field rule
};

// The table of FamcMotionOptions (after the residual coder's own parameters
// in every FAMC coder's descriptor).
std::vector<ParamField<FamcMotionOptions>> FamcMotionParams();

// Frame t of the output as both sides compute it (see the header comment):
// out row t = (prediction row t + residual row t-1) + barycenter t, t >= 1;
// row 0 = frame0. prediction: F x 3V; residual: (F-1) x 3V (ignored if F = 1);
// frame0: V x 3. Built in the prediction's storage, which it takes.
Animation AssembleFamcReconstruction(const VertexPositions& frame0, PositionMatrix&& prediction,
                                     const SignalBlock& residual, const BarycenterTrajectory& barycenters);

// The prediction without a motion model (ResidualEncoder::UsesMotionModel
// false, e.g. ld with skinning = 0): frame 0 in every row, F x 3V; with zero
// barycenters the residual is x_t - frame 0.
PositionMatrix StaticPrediction(const VertexPositions& frame0, int num_frames);

// R = frame0 - barycenters.row(0), per vertex.
VertexPositions FamcReferenceFrame(const VertexPositions& frame0, const BarycenterTrajectory& barycenters);

}  // namespace famc
