// Coders of the FAMC motion side information (DESIGN.md §4.1-§4.4): the
// global-motion trajectory, the partition, the per-cluster affine motion (as
// control-point trajectories) and the skinning weights. Each encoder returns
// the chunk payload and the values the decoder will rebuild from it, so the
// FAMC encoder can predict from exactly those (closed loop, §4.5).
//
// Payloads (little-endian; "coefficients" = codec/signal/coefficient_coding.h
// with DctBands of the trajectory length):
//   global motion  u8 bits; 3 x f64 max|c|_j; coefficients of the F x 3
//                  orthonormal DCT of the barycenters (one FamcDctQuantizer
//                  per axis; the reference codes it with a DCT at 16 bits).
//   partition      varint K; arithmetic: per vertex a bin "same cluster as
//                  the previous vertex" (context), else the id in
//                  bit_width(K-1) bypass bits.
//   affine         u8 bits; varint K; K x f64 step_k; coefficients of the
//                  F x 12K DCT of the control-point DISPLACEMENTS
//                  Q_i(k, t) - q_i(k) (affine_motion.h; column 12k + 3i + axis),
//                  level = round(c / step_k), one uniform step per cluster:
//                  step_k = (largest |AC coefficient| of cluster k) /
//                  (2^qAT - 1), so the DC (mean displacement), which may be
//                  much larger, does not coarsen the step (levels |.| <= 2^30).
//                  Coding the displacement from the frame-0 points (known to
//                  the decoder) keeps the DC small. Then ceil(3K / 8) flag
//                  bytes: bit 3k + i - 1 (LSB first; padding bits 0) set =
//                  the levels of control point i (1..3) of cluster k are
//                  coded as their difference from point 0's (same step, so
//                  lossless on the levels); the encoder sets it where that
//                  lowers Σ bit_width(|level|) (a mostly translating cluster
//                  moves its 4 points alike; Cow, qAT 10: 40.8 -> 36.3 KB).
//                  Referenced layout (motion=rdo, AffineSteps): byte 0 is
//                  bits | 0x80, and after the flags come K varints
//                  ref(k) + 1 (0: no reference, else a cluster other than k;
//                  the references form a forest). Clusters are rebuilt by
//                  depth in that forest, then id: cluster k's coefficient
//                  (t, point i, axis) is sum_j w(i, j) rec(t, ref, point j,
//                  axis) + level * step_k, w = point i of k in ref's
//                  control frame (A^ref q_i(k) = sum_j w(i, j) Q_j(ref):
//                  the neighbour's motion applied to k). Levels there are a
//                  dead-zone quantization of the prediction error.
//   weights        u8 bits; f32 min; f32 max; u8 k; arithmetic: per vertex
//                  the "blended" flag (context = previous flag), then for
//                  every entry of a blended vertex the signed difference of
//                  its code from the code of 1.0 (own cluster, first entry)
//                  or of 0.0 (neighbours), UEG-k.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/adjacency.h"
#include "codec/mesh/partition.h"
#include "codec/skinning/affine_motion.h"
#include "codec/skinning/prediction.h"
#include "codec/skinning/skinning_weights.h"

namespace famc {

struct EncodedGlobalMotion {
  std::vector<uint8_t> bytes;
  BarycenterTrajectory decoded;  // F x 3, what DecodeGlobalMotion returns
};
// barycenters: F x 3 (F >= 1), finite; bits in [4, 24].
StatusOr<EncodedGlobalMotion> EncodeGlobalMotion(const BarycenterTrajectory& barycenters, int bits);
StatusOr<BarycenterTrajectory> DecodeGlobalMotion(std::span<const uint8_t> bytes, int num_frames,
                                                  const std::string& name);

std::vector<uint8_t> EncodePartition(const Partition& partition);
// Errors: K outside [1, V], an id >= K, an empty cluster, bad arithmetic stream.
StatusOr<Partition> DecodePartition(std::span<const uint8_t> bytes, int num_vertices, const std::string& name);

struct EncodedAffine {
  std::vector<uint8_t> bytes;
  AffineMotion decoded;  // K x F transforms rebuilt from the decoded points
};
// The encoder's other choice of steps (motion=rdo, docs/motion.md): the
// payload layout and the decoder are the same, only the steps and the
// rounding differ.
struct AffineSteps {
  std::vector<double> step;  // K steps, > 0 and finite (levels stay below 2^30: coarsened if not)
  // level = sign(c) floor(|c| / step + rounding); 0.5 rounds to nearest,
  // less is a dead zone, in (0, 0.5].
  double rounding = 0.5;
  // When given (the partition's cluster adjacency, K rows): each cluster's
  // coefficients may be predicted from one neighbour's reconstruction
  // (the referenced layout above), chosen by the encoder.
  const CsrAdjacency* cluster_adjacency = nullptr;
};

// motion: K x F; frames: K control frames from the DECODED reference frame.
// Without `steps`, the standard's rule (one step per cluster from its
// largest AC coefficient at `bits`); with them, those steps (`bits` is
// still written, as the stream's qAT).
StatusOr<EncodedAffine> EncodeAffineMotion(const AffineMotion& motion, const std::vector<ControlFrame>& frames,
                                           int bits, const AffineSteps* steps = nullptr);
StatusOr<AffineMotion> DecodeAffineMotion(std::span<const uint8_t> bytes, const std::vector<ControlFrame>& frames,
                                          int num_frames, const std::string& name);

struct EncodedWeights {
  std::vector<uint8_t> bytes;
  SkinningWeights decoded;  // dequantized, what DecodeWeights returns
};
// weights: from ComputeSkinningWeights with the same partition and cluster
// adjacency (its layout must be MakeWeightLayout's). bits in [1, 31].
StatusOr<EncodedWeights> EncodeWeights(const SkinningWeights& weights, const Partition& partition,
                                       const CsrAdjacency& cluster_adjacency, int bits);
StatusOr<SkinningWeights> DecodeWeights(std::span<const uint8_t> bytes, const Partition& partition,
                                        const CsrAdjacency& cluster_adjacency, const std::string& name);

}  // namespace famc
