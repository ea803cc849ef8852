// What the FAMC encoder and decoder (`dct` and `lift` coders) agree on:
// options, stream layout and the reconstruction formula (DESIGN.md §4, §5, §9;
// issue 3).
//
// Chunks, in this order (all little-endian; payload layouts in the files named):
//   kConnectivity  triangles                     keyframe/connectivity_coder.h
//   kFrame0        frame 0 at qFrame0 bits       keyframe/keyframe_encoder.h
//   kGlobalMotion  F x 3 barycenters, DCT at qGlobal bits   motion_coding.h
//   kPartition     cluster id per vertex                    motion_coding.h
//   kAffine        control-point trajectories, DCT at qAT   motion_coding.h
//   kWeights       skinning weights at qWeights bits        motion_coding.h
//   kResidual      frames 1..F-1 (absent when F = 1)
//                  residual/lift_shared.h or residual/dct_shared.h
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

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/residual/signal_block.h"
#include "codec/skinning/prediction.h"

namespace famc {

// Which residual coder follows the motion model. kLift and kDct take a
// quantization (qCoord, qDCT); kPca and kLiftOpt take a rate target
// (target_kbps or target_bpvf) and fit their residual to the bytes left
// after the side information; kLd takes qLD (codec/ld/ld_shared.h) and, with
// skinning = 0, codes the displacements from frame 0 without motion model.
enum class FamcResidualMode { kLift, kDct, kPca, kLiftOpt, kLd };

// True for the rate-targeted modes (kPca, kLiftOpt).
inline bool IsRateTargeted(FamcResidualMode mode) {
  return mode == FamcResidualMode::kPca || mode == FamcResidualMode::kLiftOpt;
}

// Parameters of both FAMC coders (the `lift` coder ignores qDCT and the
// `dct` coder qCoord; their parameter tables list only their own).
struct FamcOptions {
  int qCoord = 8;             // lift: bits per quantized residual, [1, 24]
  int qDCT = 8;               // dct: bits of the DCT coefficient quantizer, [1, 24]
  int qAT = 0;                // bits of the control-point DCT coefficients, [4, 24];
                              // 0 = matched to the residual quantization (EffectiveQat)
  int clusters = 30;          // target cluster count K (>= 1); 0 = use globalRMSE
  double globalRMSE = 0.0025; // threshold mode: affine-fit RMSE / diag0, (0, 1)
  double ratioWeights = 0.05; // weight pruning ratio (dimensionless), [0, 1]
  int qWeights = 0;           // bits per skinning weight, [1, 31]; 0 = matched
                              // to the residual quantization (EffectiveQweights)
  int qFrame0 = 14;           // bits per coordinate of frame 0, [4, 24]
  int qGlobal = 16;           // bits of the global-motion DCT coefficients, [4, 24]
  // Rate target of pca and lift-opt (the other coders ignore both): the
  // whole stream without frame 0 (FAMC convention, metrics/rate.h). At most
  // one may be non-zero; both 0 = kDefaultTargetBpvf.
  double target_kbps = 0;     // 1024-bit kilobits per second at 25 fps, >= 0
  double target_bpvf = 0;     // bits per vertex per frame, >= 0
  int allocate = 1;           // lift-opt: 1 = model-based steps, 0 = one common step
  // ld (codec/ld/ld_shared.h LdParams; the other coders ignore these).
  int qLD = 10;               // bin = component range / 2^qLD, bits [1, 24]
  int ldLayers = 6;           // spatial layers, base included, [1, 16]
  int ldP = 4;                // distance between I/P frames [frames], [1, 65536]
  int ldB = 2;                // hierarchical B levels, [0, 16]; ldP <= 2^ldB
  int ldPred = 1;             // 0 delta, 1 linear, 2 rotation-invariant
  int skinning = 1;           // ld: 1 = on the skinning residuals, 0 = on x_t - frame 0
  Status Validate() const;
};

// The qAT the encoder uses: options.qAT when set, else the one matched to
// the residual step. The affine quantization noise reaches the residual as
// temporally white noise, which costs residual bits at every rate; past the
// match, finer motion costs more than the residual saves. Measured on Cow
// (30 clusters, whole sequence; best qAT per residual step): lift qCoord
// 4/6/8/10 -> 12/14/14-16/16; dct (with the context-coded signs and point
// differences of the affine chunk) qDCT 3/4/6/8 -> 11/12/12-13/12-13, qAT
// 15 at qDCT 8 costing 2.4 % more than 12 at equal kg; Chicken prefers the
// finer end. Hence
//   lift: clamp(qCoord + 7, 12, 18),  dct: clamp(qDCT + 8, 10, 13);
//   ld: clamp(qLD + 7, 12, 18) (its bin is lift's step at qCoord = qLD);
//   pca, lift-opt: kProbeQat, the first of their two passes (below).
// The chosen value is in the affine chunk, so the decoder does not need it.
int EffectiveQat(const FamcOptions& options, FamcResidualMode mode);

// The skinning-weight bits the encoder uses: options.qWeights when set, else
// 16 (the reference's) for every mode but dct, whose coarse steps leave the
// low weight bits below the residual noise: clamp(qDCT + 7, 10, 12) (Cow,
// qDCT 3..8: 16 -> 12 bits takes ~2.9 KB off every point at no measurable kg
// cost, 10 bits a further ~1.7 KB at qDCT 3). The bits are in the weights
// chunk, so the decoder does not need this.
int EffectiveQweights(const FamcOptions& options, FamcResidualMode mode);

// The rate-targeted modes have no quantization to match qAT to before their
// residual is coded, so (qAT = 0) they code once at kProbeQat (lift-opt: a
// preview, LiftOptParams::preview, completed only if the probe stands),
// measure the RMS error e of the residual they reached, and code again at the qAT the
// lift rule gives for that error: lift's error at qCoord bits is
// e = range / ((2^qCoord - 1)·sqrt(12)), so qCoord_equivalent =
// log2(range / (e·sqrt(12))), range = mean component range of the residual.
// Returns clamp(round(qCoord_equivalent) + 7, 12, 18), as EffectiveQat.
// When the target cannot pay for the matched qAT's side information, the
// finest qAT between it and the probe that fits is used; when it cannot pay
// for the probe's, the probe is retried 2 bits coarser, down to
// kMinProbeQat (low targets), and no second pass is made.
inline constexpr int kProbeQat = 12;
inline constexpr int kMinProbeQat = 6;
int MatchedQatForError(double residual_range, double rms_error);

// The rate target in bytes without frame 0 for V vertices and F frames:
// target_kbps·1024·F / (8·25), or target_bpvf·V·F / 8, or the default.
inline constexpr double kDefaultTargetBpvf = 2.0;
inline constexpr double kTargetFps = 25.0;  // FAMC convention for kbps
double TargetBytes(const FamcOptions& options, int num_vertices, int num_frames);

// Largest V·F a FAMC stream may declare: a hostile header cannot make the
// decoder allocate more than this many vertex positions (Chicken: 1.2e6).
inline constexpr int64_t kMaxFamcSamples = int64_t{1} << 28;

// Frame t of the output as both sides compute it (see the header comment):
// out row t = (prediction row t + residual row t-1) + barycenter t, t >= 1;
// row 0 = frame0. prediction: F x 3V; residual: (F-1) x 3V (ignored if F = 1);
// frame0: V x 3.
Animation AssembleFamcReconstruction(const VertexPositions& frame0, const PositionMatrix& prediction,
                                     const SignalBlock& residual,
                                     const BarycenterTrajectory& barycenters);

// The prediction without a motion model (ld with skinning = 0): frame 0 in
// every row, F x 3V; with zero barycenters the residual is x_t - frame 0.
PositionMatrix StaticPrediction(const VertexPositions& frame0, int num_frames);

// R = frame0 - barycenters.row(0), per vertex.
VertexPositions FamcReferenceFrame(const VertexPositions& frame0,
                                   const BarycenterTrajectory& barycenters);

}  // namespace famc
