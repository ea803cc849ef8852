// The `kg-pca` baseline (issue 6): Karni & Gotsman 2004, "Compression of
// soft-body animation sequences" (Computers & Graphics 28): PCA of the whole
// animation (the trajectory matrix), r principal components kept, the
// components' coefficient series coded over time with linear prediction
// (LPC), everything quantized and arithmetic coded (codec/entropy).
//
// Model. Frame 0 is a key frame of its own (below). Frames t = 1..F−1 (N = F−1
// of them, D = 3V values each, x y z per vertex) are the rows of the N x D
// trajectory matrix X; with M̂ the quantized mean shape (the mean of the rows)
// and b̂_i the quantized unit basis vectors (principal directions of X − 1Mᵀ),
//   x̂_t = M̂ + Σ_{i<r} ĉ_i(t) b̂_i                                  (1)
// where ĉ_i(t) are the decoded coefficients. The PCA goes through the Gram
// matrix of the smaller side (N x N or D x D; the eigen-solve and the sign
// convention of codec/linalg/pca_decomposition.h, largest |entry| of
// b_i > 0). The encoder projects X − 1M̂ᵀ on the QUANTIZED basis
// (least squares, (B̂B̂ᵀ)⁻¹B̂x), then codes each coefficient series with
// closed-loop LPC of order m: prediction p(t) = Σ_{k=1..m} â_k ĉ(t−k) from the
// DECODED past (samples before t = 1 count as 0), â_k = a_k / 2^12 fitted by
// least squares on the unquantized series and transmitted, residual level
// round((c(t) − p(t)) / Δ_c), ĉ(t) = p(t) + level·Δ_c. The decoder runs the
// same recursion (shared functions below), so it matches the encoder bit for
// bit and quantization errors do not accumulate.
//
// Steps: one knob q [bits]. Δ_q = diag0 · 2^−q (diag0: frame 0's bounding-box
// diagonal; the whole sequence's if that is 0; 1 if both are). The error
// budget is that of a q-bit grid, E_q = N·D·Δ_q²/12 (squared error over
// frames 1..F−1), a share σ = kKgPcaTruncationShare for the truncation, the
// rest for the quantization:
//   r = 0 (auto): the smallest r with Σ_{i≥r} s_i² <= σ·E_q;
//   Δ_c = Δ_q · sqrt((1−σ)·N·D / (max(r,1)·(N+D))): the r coefficient series
//         and r basis vectors quantized at "weighted step" Δ_c cost (1−σ)·E_q;
//   every value is quantized at Δ_c divided by the norm of what multiplies it
//   in (1) (equal RD slope for uniform quantizers): coefficients Δ_c (basis
//   unit vectors), basis vector i Δ_c / s_i (coefficient series of norm s_i),
//   mean shape Δ_m = Δ_c / sqrt(N) (repeated in N frames).
// Basis steps are sent as indices g on the grid 2^(g/8); Δ_c as f64.
//
// Frame 0 (kFrame0, rate category frame0, so the FAMC-comparable rate leaves
// it out, DESIGN.md §4.7/§7): quantized positions on the Δ_q grid of frame
// 0's box (min + k·Δ_q), coded independently of the PCA, which covers frames
// 1..F−1 only; frame 0 is not a row of X and its error is at most Δ_q/2 per
// coordinate.
//
// Chunks (little-endian; rate categories in brackets, stream_ids.h):
//   kConnectivity [frame0]   codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]   f64 min_x min_y min_z (frame 0's box), f64 Δ_q,
//                            then a stream (u32 length L, L bytes of an
//                            arithmetic stream, to the payload's end) of one
//                            level series (below) of D values:
//                            k − P (MeshDeltas below), k = frame-0 grid
//                            levels (>= 0)
//   kResidual     [residual] (absent when F = 1)
//                            f64 Δ_c, u32 r, u8 m (LPC order), u8 mean mode,
//                            then a stream (u32 length, bytes) of the mean's
//                            level series (D values):
//                              mode 0: M̂ = min0 + k·Δ_m, levels differenced
//                                      over the mesh as frame 0's;
//                              mode 1: M̂ = x̂_0 + k·Δ_m, levels k as they are
//                            (the encoder keeps the smaller), then a stream
//                            (u32 length, bytes, to the payload's end), per
//                            component i < r:
//                              g_i − g_{i−1} (g_{−1} = 0)   signed, step ctx
//                              m LPC integers a_k·2^12      signed, lpc ctx
//                              flag (1 bin): basis levels differenced over
//                                the mesh (as frame 0's)
//                              level series of D basis levels (b̂ = k·2^(g_i/8))
//                              level series of N LPC residual levels
// A level series: its Rice split (UEG, <= kKgPcaMaxRice), then each level
// signed (binarization.h) with contexts chosen by kind (frame 0, mean, basis,
// coefficient; basis and coefficient per component class min(i, 3)) and by
// min(|previous level of the series|, 2). The encoder sets a basis vector's
// flag when the differences look cheaper (sum of log2(1 + |level|)).
//
// Measured (Release, whole sequences, bpvf without frame 0, same error):
//   basis levels                    Cow q=8   Chicken q=10   Dance q=9
//   as they are                      4.85       3.29            -
//   vertex-order differences         3.36       2.76           1.99
//   mesh differences (above)         2.60       2.13           1.50
// The basis holds most of the bits (r·3V values against r·(F−1)
// coefficients), so LPC gains little: Chicken q=10, orders 0..4 (basis as
// they are) 3.319 3.289 3.287 3.287 3.288; order 2 is the default.
// Truncation share σ (q ladders 9..11 on Chicken, 7..9 on Cow): 0.5 -> 0.25
// gives Chicken −4 % bpvf at 1 % less error, Cow the same bpvf at 2-3 % less
// error; 0.1 moves along the same curve (more bits, less error).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"
#include "codec/mesh/adjacency.h"

namespace famc {

inline constexpr int kKgPcaMinBits = 1;
inline constexpr int kKgPcaMaxBits = 24;
inline constexpr int kKgPcaMaxComponents = 65535;
inline constexpr int kKgPcaMaxOrder = 8;
// LPC coefficients are integers / 2^kKgPcaLpcFracBits, |integer| <= kKgPcaMaxLpc.
inline constexpr int kKgPcaLpcFracBits = 12;
inline constexpr int32_t kKgPcaMaxLpc = int32_t{1} << 16;
// Basis step grid 2^(g / kKgPcaStepsPerOctave), |g| <= kKgPcaMaxStepIndex.
inline constexpr int kKgPcaStepsPerOctave = 8;
inline constexpr int kKgPcaMaxStepIndex = 800;
// σ: the share of the q-bit error budget E_q left to the truncation (auto r).
inline constexpr double kKgPcaTruncationShare = 0.25;
// Largest |level| (and |accumulated level|) either side accepts; the encoder
// refuses a q so fine that a level would exceed it.
inline constexpr int64_t kKgPcaMaxLevel = int64_t{1} << 30;
inline constexpr uint32_t kKgPcaMaxRice = 24;
// Bytes before each chunk's first arithmetic stream (frame 0: 4 x f64 and
// its length; residual: f64, u32, u8, u8 and the mean stream's length).
inline constexpr size_t kKgPcaFrame0HeaderBytes = 36;
inline constexpr size_t kKgPcaResidualHeaderBytes = 18;

struct KgPcaOptions {
  int q = 10;     // error budget of a q-bit grid over frame 0's diagonal [bits], [1, 24]
  int r = 0;      // principal components kept, at most the numerical rank (0: automatic, see above), [0, 65535]
  int order = 2;  // LPC order m of the coefficient series (0: no prediction), [0, 8]
  Status Validate() const;
};

inline double KgPcaBasisStep(int g) { return std::exp2(static_cast<double>(g) / kKgPcaStepsPerOctave); }

// The LPC prediction of sample n of a coefficient series from its decoded
// samples c[0..n−1] (earlier ones count as 0) with integer coefficients lpc
// (â_k = lpc[k−1] / 2^12). Encoder and decoder both call it (bit identity).
inline double KgPcaPredict(const double* c, int n, std::span<const int32_t> lpc) {
  double p = 0;
  for (size_t k = 1; k <= lpc.size() && static_cast<int64_t>(k) <= n; ++k)
    p += std::ldexp(static_cast<double>(lpc[k - 1]), -kKgPcaLpcFracBits) * c[n - k];
  return p;
}
// ĉ(n) from the prediction and the residual level; also every other
// dequantization (origin + level·step) of both sides.
inline double KgPcaSample(double prediction, int64_t level, double step) {
  return prediction + static_cast<double>(level) * step;
}
// Δ_m, the mean shape's step, from Δ_c and N.
inline double KgPcaMeanStep(double coef_step, int n) { return coef_step / std::sqrt(static_cast<double>(n)); }

// The contexts of one stream (frame 0, mean or components; encoder and
// decoder each build one, all at P = 1/2).
struct KgPcaContexts {
  // basis (levels as they are), basis differenced along the vertex order,
  // coefficients: + component class 0..3
  enum Kind { kFrame0 = 0, kMean = 1, kBasis = 2, kBasisDelta = 6, kCoef = 10 };
  static constexpr int kKinds = 14;
  static constexpr int kNeighbours = 3;
  std::array<ValueContexts, kKinds> rice{};
  std::array<ValueContexts, kKinds * kNeighbours> levels{};
  ValueContexts step{}, lpc{};
  ContextModel basis_delta{};  // the per-component "differenced" flag
};
// The kind of component i's basis (kBasis) or coefficient (kCoef) series.
inline int KgPcaKind(int base, int component) { return base + (component < 3 ? component : 3); }

// The binarization every series uses (the Rice split varies per series).
UegConfig KgPcaUeg(uint32_t rice);

// Codes one level series of `kind` (Rice split, then the levels). Every
// |level| <= kKgPcaMaxLevel (precondition).
void EncodeKgPcaSeries(ArithmeticEncoder& enc, KgPcaContexts& ctx, int kind, std::span<const int64_t> levels);
// Decodes `out.size()` levels; a Rice split above kKgPcaMaxRice or a level
// above kKgPcaMaxLevel is reported through dec.ReportCorrupt (dec.Finish()
// then fails).
void DecodeKgPcaSeries(ArithmeticDecoder& dec, KgPcaContexts& ctx, int kind, std::span<int64_t> out);

// Spatial prediction of a per-vertex field's levels k[3v + c] over the mesh
// ("differenced" series above): d[3v+c] = k[3v+c] − P(v,c) with P(v,c) the
// mean (integer division, towards 0) of k[3u+c] over the neighbours u < v
// of v in `adjacency` (codec/mesh/adjacency.h, built from the triangles);
// with no such neighbour, k[3(v−1)+c]; for v = 0, 0. UndoMeshDeltas (in
// vertex order) fails (false) if a level leaves [−kKgPcaMaxLevel, kKgPcaMaxLevel].
std::vector<int64_t> MeshDeltas(std::span<const int64_t> k, const CsrAdjacency& adjacency);
bool UndoMeshDeltas(std::span<int64_t> d, const CsrAdjacency& adjacency);

// Frames 1..F−1 of eq. (1): rows of `out` (N x D, row-major) from the mean
// (D values), the basis (r x D, row-major) and the coefficient series (r x N,
// row-major: row i = ĉ_i(1..F−1)). Parallel over frames with a fixed summation order, so the
// result does not depend on the thread count; encoder and decoder both call it.
void KgPcaReconstruct(std::span<const double> mean, std::span<const double> basis, std::span<const double> coefs, int n,
                      int d, int r, double* out);

}  // namespace famc
