// What the `pca` residual encoder and decoder agree on (paper §3.1, DESIGN.md
// §5 "pca" row): the payload layout, the step grid, the quantizer, the
// context layout of the arithmetic stream and the reconstruction (one
// function, so the encoder's reconstruction is bit for bit the decoder's).
//
// Input: the residual block N x 3V (signal_block.h; row t = frame t, column
// 3v + j = coordinate j of vertex v) and a partition of the V vertices into K
// clusters. Cluster k owns the D_k = 3·V_k columns 3v + j of its vertices, in
// ascending vertex order, j = 0, 1, 2 (PcaClusterColumns).
//
// Model of cluster k with r_k components (r_k <= min(D_k, N)):
//   X̂_k = Σ_i ĉ_i ê_iᵀ,  ê_i (D_k values, the quantized eigenvector),
//                         ĉ_i (N values, the quantized projection coefficients),
// both quantized with the dead-zone quantizer below at their own steps
// 2^(g/8) (g = a step index on the grid, one for ê_i and one for ĉ_i).
//
// Payload (little-endian):
//   u8  kPcaFormatVersion
//   u32 L, the length of the arithmetic stream; exactly L bytes follow
//   arithmetic stream (codec/entropy), for k = 0..K-1:
//     r_k                         UEG, count contexts
//     per component i < r_k:
//       g_e(i) - g_e(previous)    signed, step contexts (previous: the last
//       g_c(i) - g_c(previous)      component coded in any cluster, initially
//                                   kPcaInitialEigenStep / kPcaInitialCoefStep)
//       rice bits of ê_i, of ĉ_i  UEG, rice contexts, each <= kPcaMaxRiceBits
//       D_k levels of ê_i         signed UEG (significance, UEG of |q|-1, sign)
//       N levels of ĉ_i           with contexts per kind (eigenvector /
//                                   coefficient) x component class x
//                                   neighbourhood (PcaLevelContext)
//
// Version 2 (kPcaPredictedFormatVersion, the coder's prediction=levels)
// codes each level array as the residual of a predictor chosen per array:
// after the two Rice splits, the predictor of ê_i (UEG, predictor contexts,
// <= kPcaMaxEigenPredictor) and that of ĉ_i (<= kPcaMaxCoefPredictor); the
// levels that follow, and the Rice splits, are those of the residuals
// (PcaPredictionResidual). Version 1, the paper's layout, is the same
// without the two predictors (every array raw); both are decoded.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"
#include "codec/signal/residual_quantizer.h"
#include "codec/signal/signal_block.h"

namespace famc {

inline constexpr uint8_t kPcaFormatVersion = 1;
inline constexpr uint8_t kPcaPredictedFormatVersion = 2;
// Bytes before the arithmetic stream: version + length.
inline constexpr size_t kPcaHeaderBytes = 1 + 4;

// Step grid: step(g) = 2^(g / kPcaStepsPerOctave), g in [kPcaMinStepIndex,
// kPcaMaxStepIndex] (2^-100 .. 2^100 in the residual's units).
inline constexpr int kPcaStepsPerOctave = 8;
inline constexpr int kPcaMinStepIndex = -800;
inline constexpr int kPcaMaxStepIndex = 800;
// Start of the step-index prediction chains: eigenvector steps are about
// 1/s_i of the coefficient steps, unit vectors; 2^-6 and 2^-4 are typical.
inline constexpr int kPcaInitialEigenStep = -48;
inline constexpr int kPcaInitialCoefStep = -32;
// Largest Rice split of a level array [bits].
inline constexpr int kPcaMaxRiceBits = 24;
// Dead-zone quantizer of every level (residual_quantizer.h): zero bin
// half-width 0.6 steps, reconstruction |q|·step (0.4 into bins of width 1
// starting at 0.6): a slightly wider zero bin pays at low rates.
inline constexpr double kPcaDeadZone = 0.6;
inline constexpr double kPcaReconstruction = 0.4;

inline double PcaStep(int index) { return std::exp2(static_cast<double>(index) / kPcaStepsPerOctave); }
inline bool PcaStepIndexValid(int64_t index) { return index >= kPcaMinStepIndex && index <= kPcaMaxStepIndex; }
// The quantizer at grid index `index` (precondition: PcaStepIndexValid).
DeadZoneQuantizer PcaQuantizer(int index);

// Level predictors (version 2). A level array x is coded as the residual
//   r[j] = x[j] - p[j],  p = 0 (order 0), x[j - s] (order 1),
//   2 x[j - s] - x[j - 2s] (order 2; order 1 where j < 2s, 0 where j < s)
// with stride s: 3 for an eigenvector (the same coordinate of the previous
// vertex of the cluster), 1 for a coefficient series (the previous frames).
// Eigenvectors take orders 0-1, coefficient series 0-2.
inline constexpr int kPcaMaxEigenPredictor = 1;
inline constexpr int kPcaMaxCoefPredictor = 2;
inline constexpr int kPcaEigenPredictorStride = 3;
inline constexpr int kPcaCoefPredictorStride = 1;
// The residual of `levels` under predictor `order` with `stride`, in *out.
// Every |level| < 2^28 keeps every residual within int32.
void PcaPredictionResidual(std::span<const int32_t> levels, int order, int stride, std::vector<int32_t>* out);
// The inverse, in place (the decoder): false when a level would leave int32
// (a corrupt stream).
bool PcaUndoPrediction(std::span<int32_t> residual, int order, int stride);

// One coded component of a cluster.
struct PcaComponentCode {
  int eigen_step = 0;                 // grid index g_e of ê_i's step
  int coef_step = 0;                  // grid index g_c of ĉ_i's step
  int eigen_rice = 0;                 // Rice split of the coded eigenvector array (the residual in version 2) [bits]
  int coef_rice = 0;                  // Rice split of the coded coefficient array [bits]
  int eigen_predictor = 0;            // version 2: predictor order of ê_i's levels (0 in version 1)
  int coef_predictor = 0;             // version 2: predictor order of ĉ_i's levels
  std::vector<int32_t> eigen_levels;  // D_k levels of ê_i
  std::vector<int32_t> coef_levels;   // N levels of ĉ_i (one per frame)
};
struct PcaClusterCode {
  std::vector<PcaComponentCode> components;  // r_k of them, most significant first
};

// Columns of each cluster (ascending 3v + j), from cluster_of_vertex (V
// entries in [0, num_clusters), every cluster non-empty; V = cols / 3).
// InvalidArgument naming the vertex or the empty cluster, prefixed `name`.
StatusOr<std::vector<std::vector<int>>> PcaClusterColumns(std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                                          int cols, const std::string& name);

// Writes X̂_k into the columns `columns` of every row of *out (rows x cols,
// the caller sized it): out(t, columns[c]) = Σ_i ĉ_i(t)·ê_i(c), summed in
// the order i = 0, 1, ... (zero for r_k = 0). False when some value written
// is not finite.
bool ReconstructPcaCluster(const PcaClusterCode& code, std::span<const int> columns, SignalBlock* out);

// ---- arithmetic stream layout (encoder and decoder mirror each other) ----

// The Rice split a level array is coded with, from its mean magnitude
// (RiceSplitForMean of coefficient_coding.h, capped at kPcaMaxRiceBits).
// Levels are coded with RiceLevelConfig(rice) of the same file.
int PcaRiceBitsFor(std::span<const int32_t> levels);

// Contexts of one payload.
struct PcaContexts {
  // Component classes: index i -> bit_width(i) capped (0, 1, 2-3, 4-7, 8-15, 16+).
  static constexpr int kComponentClasses = 6;
  // Neighbourhood classes of the two previous levels' magnitude.
  static constexpr int kNeighbourhoods = 4;
  ValueContexts count;      // r_k
  ValueContexts step;       // step-index differences
  ValueContexts rice;       // Rice splits
  ValueContexts predictor;  // predictor orders (version 2)
  std::vector<ValueContexts> levels = std::vector<ValueContexts>(2 * kComponentClasses * kNeighbourhoods);
};
// Binarization of the side information (counts, step differences, splits).
UegConfig PcaSideConfig();
// Context of level j of an array (kind 0 = eigenvector, 1 = coefficients) of
// component i, from the two levels before it in the same array.
ValueContexts& PcaLevelContext(PcaContexts& ctx, int kind, int component, int rice_bits,
                               std::span<const int32_t> levels, size_t j);

}  // namespace famc
