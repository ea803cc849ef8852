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
// (PcaEigenResidual, PcaCoefResidual). Version 1, the paper's layout, is the
// same without the two predictors (every array raw); both are decoded.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"
#include "codec/mesh/adjacency.h"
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
// r[j] = x[j] - p[j]:
//   coefficient series ĉ_i (PcaCoefResidual): p = 0 (order 0), x[j - 1]
//     (order 1), 2 x[j - 1] - x[j - 2] (order 2; order 1 at j = 1);
//   eigenvector ê_i (PcaEigenResidual; entry 3m + a = coordinate a of the
//     cluster's m-th vertex): p = 0 (order 0), x[j - 3] (order 1: the
//     previous vertex of the cluster), or (order 2) the mean of x[3n + a]
//     over the vertex's mesh neighbours n < m in the same cluster, rounded
//     to nearest, halves away from zero (SpatialPrediction of
//     coefficient_coding.h at full weight; 0 without such neighbours).
// Every |level| < 2^28 keeps every residual within int32.
inline constexpr int kPcaMaxEigenPredictor = 2;
inline constexpr int kPcaMaxCoefPredictor = 2;

// A cluster's earlier mesh neighbours: for its m-th vertex, the positions
// n < m (ascending) of its neighbours in the same cluster.
struct PcaEarlierNeighbours {
  std::vector<int32_t> offsets;    // M + 1
  std::vector<int32_t> positions;  // offsets[M]
};
// Every cluster's, from the columns of PcaClusterColumns and the vertex
// adjacency of the mesh (V = its size; InvalidArgument naming `name` when it
// does not match the columns).
StatusOr<std::vector<PcaEarlierNeighbours>> PcaClusterNeighbours(const std::vector<std::vector<int>>& columns,
                                                                 const CsrAdjacency& adjacency,
                                                                 const std::string& name);

// The residual of `levels` under predictor `order`, in *out.
void PcaCoefResidual(std::span<const int32_t> levels, int order, std::vector<int32_t>* out);
// Order 2 reads `neighbours` (the array's cluster's; precondition: given then).
void PcaEigenResidual(std::span<const int32_t> levels, int order, const PcaEarlierNeighbours* neighbours,
                      std::vector<int32_t>* out);
// The inverses, in place (the decoder): false when a level would leave
// int32 (a corrupt stream).
bool PcaUndoCoefPrediction(std::span<int32_t> residual, int order);
bool PcaUndoEigenPrediction(std::span<int32_t> residual, int order, const PcaEarlierNeighbours* neighbours);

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
