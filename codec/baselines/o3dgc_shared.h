// The `o3dgc` baseline (issue 6): the dynamic-vector coding of Open3DGC
// (K. Mamou's Open 3D Graphics Compression, the scheme behind the MPEG
// SC3DMC tools), rewritten from its public description and behaviour.
//
// What Open3DGC's dynamic-vector (DV) encoder does, and how it maps here:
//   1. Quantization per dimension over [min_d, max_d] of the whole sequence
//      to q bits: k = (x − min_d)·(2^q − 1)/(max_d − min_d) rounded.
//      Here the dimensions are the axes x, y, z and the range is the whole
//      sequence's bounding box (Open3DGC's "max per separate dimension"),
//      i.e. exactly quant-zstd's grid (QuantGrid, quant_grid.h): at equal
//      q both coders decode the same positions, so they compare on bytes
//      alone. (Open3DGC sends min/max as float32; we send the f64 box, 48
//      bytes.)
//   2. An integer 5/3 (LeGall) lifting along the vector index (time here),
//      one signal per vertex coordinate: predict odd samples from the mean of
//      their two even neighbours, update evens by a quarter of the two
//      neighbouring details, split evens to the front, recurse on the low
//      band down to length 1 (Open3DGC's default; `levels` caps it).
//      Borders use symmetric extension (x[n] = x[n−2], d[−1] = d[0]), our
//      choice; the transform is exactly invertible on integers whatever the
//      length (Lift53Forward / Lift53Inverse below).
//   3. Entropy coding: Open3DGC maps every coefficient to an unsigned value
//      (zig-zag), codes values below M = 1024 with ONE adaptive 1026-symbol
//      model and sends M as an escape followed by an Exp-Golomb-0 code of the
//      excess (adaptive unary bits, raw binary bits). The project's coder is
//      binary (codec/entropy), so here the adaptive symbol model becomes
//      a significance bin + a truncated-unary prefix of |c| − 1 over adaptive
//      contexts, cut at `escape` bins; from there the Exp-Golomb-0 suffix in
//      bypass takes over (binarization.h EncodeSigned, UEG-0); the sign is a
//      bypass bin. A unary prefix cannot learn a 1024-symbol histogram, so
//      each (subband, axis) pair has its own contexts instead of one model
//      for everything (the low band and each level's high band differ by
//      orders of magnitude).
//
// Frame 0 (FAMC-comparable rate leaves it out, DESIGN.md §4.7, §7) is coded
// on its own; the lifting runs over the F − 1 differences k_t − k_0,
// t = 1..F−1, of each vertex coordinate, so the kResidual chunk holds
// frames 1..F−1 and nothing of frame 0.
//
// Chunks (rate categories in brackets, stream_ids.h):
//   kConnectivity [frame0]   codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]   6 x f64 LE: the grid box min_x min_y min_z max_x
//                            max_y max_z (side info every frame needs, sent
//                            once here), then one arithmetic stream (the rest
//                            of the chunk): for v = 0..V−1, c = x, y, z:
//                            EncodeSigned(k_0(v, c) − k_0(v−1, c)), k_0(−1) = 0,
//                            contexts per axis
//   kResidual     [residual] one arithmetic stream (absent when F = 1): for
//                            v = 0..V−1, c = x, y, z: the F − 1 lifting
//                            coefficients of r_t = k_t(v, c) − k_0(v, c) in
//                            transform order (low band first, then the high
//                            bands from the coarsest level to the finest),
//                            each EncodeSigned with the contexts of its
//                            (subband, axis)
// UEG config of both streams: k = 0, cutoff = escape,
// prefix_contexts = min(escape, 16), no Rice split. The longest prefix is
// the default: measured at q = 10 (levels 0), escape 4 / 8 / 16 / 32 gave
// Chicken 1.591 / 1.574 / 1.553 / 1.527 MB and Cow 1.455 / 1.434 / 1.406 /
// 1.375 MB; capping the lifting at 1 / 2 / 3 / 4 levels instead of going
// down to length 1 cost +115 / +46 / +17 / +5 % on Chicken.
// q, levels and escape are container header parameters (the registry's
// descriptor), not repeated here.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"

namespace famc {

inline constexpr int kO3dgcMinBits = 1;
inline constexpr int kO3dgcMaxBits = 24;
inline constexpr int kO3dgcMaxLevels = 30;
inline constexpr int kO3dgcMinEscape = 1;
inline constexpr int kO3dgcMaxEscape = static_cast<int>(kMaxUegCutoff);
// Largest |value| the lifting may produce at any level, forward or inverse.
// Real trajectories stay near 2^(q+1); the encoder refuses (and the decoder
// reports as corrupt) anything beyond, so int32 coding and int64 lifting can
// never overflow whatever the input.
inline constexpr int64_t kO3dgcMaxCoefficient = int64_t{1} << 30;
// Subbands a trajectory can have: the low band (0) and one high band per
// level (1 = finest).
inline constexpr int kO3dgcMaxBands = kO3dgcMaxLevels + 1;

struct O3dgcOptions {
  int q = 10;       // grid bits per axis over the whole sequence's box [bits], [1, 24]
  int levels = 0;   // 5/3 lifting levels along time [levels], 0 = down to length 1, [0, 30]
  int escape = 32;  // unary prefix bins before the Exp-Golomb escape [bins], [1, 32]
  Status Validate() const;
};

// The binarization of every coded value (the layout above).
UegConfig O3dgcUegConfig(const O3dgcOptions& options);

// Levels actually applied to a signal of length n: halve (rounding up) while
// the length is above 1, at most `levels` times (0: no cap).
int Lift53Levels(int n, int levels);

// In-place integer 5/3 lifting of x over Lift53Levels(x.size(), levels)
// levels; `scratch` is resized as needed. Afterwards x holds the low band
// (length n_J) then the high bands of levels J, J−1, ..., 1, where
// n_0 = n and n_{j+1} = ceil(n_j / 2); the high band of level j occupies
// [n_j, n_{j−1}). Returns false (x then unspecified) when a value at any
// stage exceeds kO3dgcMaxCoefficient in magnitude.
[[nodiscard]] bool Lift53Forward(std::span<int64_t> x, int levels, std::vector<int64_t>* scratch);
// The exact inverse of Lift53Forward (same `levels`). Returns false when a
// value at any stage exceeds kO3dgcMaxCoefficient (a corrupt stream).
[[nodiscard]] bool Lift53Inverse(std::span<int64_t> x, int levels, std::vector<int64_t>* scratch);

// The subband of every position of a transformed signal of length n:
// 0 for the low band, j for the high band of level j.
std::vector<uint8_t> Lift53Bands(int n, int levels);

}  // namespace famc
