// Entropy coding of a block of integer transform coefficients, shared by the
// residual coders (dct, lift, lift-opt; ld binarizes as they do) and by the
// motion side information (DESIGN.md §5, §6): one routine, so every coder
// uses the same binarization.
//
// A block is N x C (signal_block.h: row r = coefficient r along time, column
// c = one signal; coordinate = c % 3, since the F x 3V layout interleaves
// x y z). Every row belongs to a band (frequency band of the DCT, or lifting
// level). Values are coded row by row (row order = band order), each as a
// significance bin, UEG of |v| - 1 (RiceLevelConfig) and a sign bin, with
// three context sets, all from values already coded:
//   - magnitude: per (band, coordinate, neighbourhood class), the class the
//     bit width of the summed magnitudes of (r-1, c) (same band), the mean of
//     the earlier mesh neighbours at row r (else (r, c-3)), the lifting
//     parent row and the vertex's coordinates coded before;
//   - significance: per (band, coordinate), the non-zero counts of (r-1, c)
//     with the parent (0..2), of the vertex's earlier coordinates (0..2), of
//     its earlier mesh neighbours at row r (0..3) and of all its mesh
//     neighbours at row r-1 (0..4; row r-1 is complete);
//   - sign: per band, the signs of the earlier neighbours' sum at row r, of
//     (r, c-1) and of (r-1, c). Coarse residual levels of a skinning model
//     are spatially coherent: on Cow at qDCT 3 (qAT 10) these contexts take
//     the residual payload from 60.0 to 54.7 KB, 50.9 KB with the
//     unpredicted candidate below (the sign bins were bypass before).
// Without an adjacency, (r, c-3) and (r-1, c±3) stand in for the mesh
// neighbours.
//
// Spatial prediction (optional, when the caller gives the vertex adjacency;
// both sides must agree): before coding, column 3v + j of every row r is
// replaced by its difference from w·(mean of the same row and coordinate
// over v's neighbours u < v), w = k/4 with k in [0, 4] chosen per (band,
// coordinate) by the encoder (the bit width of the differences as cost) and
// sent as num_bands x 3 bytes before everything else. Lossless: the decoder
// decodes the differences, then adds the predictions back in vertex order.
// Residuals of a skinning model are spatially smooth (the quantization noise
// of a cluster's affine motion moves all its vertices together), so this
// takes 6-13 % off the dct and 2-7 % off the lift payload on Chicken and Cow
// at fine steps. In sparse bands (levels mostly 0 and ±1) prediction turns
// coherent ±1 into scattered ±1/∓1 and the contexts above do better
// without it, which the bit-width cost cannot see: the encoder also codes
// the block with the weights of bands >= B set to 0, B = num_bands - 1 down
// while the payload shrinks, and with all weights 0, and keeps the shortest
// payload (Cow dct residual: qDCT 3 (qAT 10) 54.7 -> 50.9 KB, all 0; qDCT 5 249.7 ->
// 243.6 KB, qDCT 6 416.6 -> 408.8 KB, top bands 0; qDCT 8 keeps them all).
//
// Payload: (num_bands x 3 x 8) bytes, the Rice split b of each (band,
// coordinate, neighbourhood) class, chosen by the encoder from the mean magnitude; u32 LE
// length of the arithmetic stream (checked: a cut or padded payload is an
// error); then the arithmetic coded values. The decoder needs N, C and the bands from its own side.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/entropy/binarization.h"
#include "codec/mesh/adjacency.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Band of every row (size N, each in [0, num_bands)); num_bands >= 1.
struct CoefficientBands {
  std::vector<int> band_of_row;
  int num_bands = 1;
  // Row of the same-time coefficient one level coarser, coded earlier
  // (lifting: H_j index i -> H_{j+1} index i/2, H_J -> A_J); -1 for none.
  // Empty: no row has one (DCT).
  std::vector<int> parent_of_row;
};

// Bands of a length-n DCT: band of frequency k = bit width of k (0, 1, 2-3,
// 4-7, ...), so low frequencies get their own contexts.
CoefficientBands DctBands(int n);
// Bands of a length-n (4,2) lifting transform: 0 = low band A_J, j = H_j
// (lifting_transform.h LiftingSubbands).
CoefficientBands LiftingBands(int n);

// Largest Rice split the coder writes or accepts [bits].
inline constexpr int kMaxCoefficientOrder = 24;

// The binarization of a level's |v| - 1 with a Rice split of b bits: 16
// context-coded unary bins of (|v| - 1) >> b, an Exp-Golomb-0 escape, the b
// low bits in bypass. One definition for every coder of quantized levels
// (this file, the `ld` coder).
UegConfig RiceLevelConfig(int rice_bits);
// The spatial prediction above, for other coders of levels on a mesh (the
// pca coder's eigenvectors): v's neighbours u < v, the ones decoded before
// it (CSR, vertex order), and the prediction at weight k/4 from the sum of
// their values and their count n >= 1: k·sum / (4·n), rounded to nearest,
// halves away from zero (exact integers; |sum| below 2^60).
CsrAdjacency EarlierNeighbours(const CsrAdjacency& a);
int64_t SpatialPrediction(int64_t sum, int n, int k);

// The Rice split for levels whose mean |v| - 1 is `mean`: a b-bit suffix is
// cheapest when 2^b is about half the typical magnitude, so
// floor(log2(mean)) - 1 (0 for mean <= 2), clamped to [0, max_split].
int RiceSplitForMean(double mean, int max_split);

// Codes `block` (N x C, N = bands.band_of_row.size()). With `spatial` (the
// vertex adjacency of the C / 3 vertices; precondition: C = 3·spatial->size()),
// spatial prediction as above (a weight whose differences would leave int32
// is never chosen). `try_weights`: also code the block with the other
// weight sets above and keep the shortest payload (2-5 codings of the block
// instead of 1, taken by up to two OpenMP threads, the same bytes on any
// number of threads; a trial stops coding once its bytes so far show it
// cannot be chosen); false keeps the bit-width choice (the
// rate search of lift-opt, which codes its block several times, and must see
// the same coder in every pass). `scratch`, when it has room for
// block.size() values, holds the spatially predicted copy of the block
// (memory the caller no longer needs, whose pages are resident:
// LevelsInPlace::spare); else the copy is a fresh block. The same bytes.
std::vector<uint8_t> EncodeCoefficients(IntSignalBlockConstRef block, const CoefficientBands& bands,
                                        const CsrAdjacency* spatial = nullptr, bool try_weights = true,
                                        std::span<int32_t> scratch = {});

// The payload of one of EncodeCoefficients' trials, coded in full: the
// bands below `predicted_bands` (clamped to 0..num_bands) predicted with the
// chosen weights, the others not at all. EncodeCoefficients returns the
// trial its rule picks from these (for tests of that rule, whose trials may
// stop early, and for analysis).
std::vector<uint8_t> EncodeCoefficientTrial(IntSignalBlockConstRef block, const CoefficientBands& bands,
                                            const CsrAdjacency& spatial, int predicted_bands);

// EncodeCoefficients(*block, bands, spatial, /*try_weights=*/false), the
// same bytes, with the spatial prediction formed in the block's own storage
// instead of a copy of it: afterwards *block holds the differences, not the
// levels (for a caller that codes its levels once and then drops them:
// lift-opt's rate search).
std::vector<uint8_t> EncodeCoefficientsInPlace(IntSignalBlock* block, const CoefficientBands& bands,
                                               const CsrAdjacency* spatial = nullptr);

// Decodes an N x C block (N = bands.band_of_row.size(), C = `cols`) into
// `out`, which it sizes only once the arithmetic stream is known to be long
// enough for N·C levels (every level takes at least its significance bin:
// MaxBinsInStream, arithmetic_decoder.h), so a hostile N or C never drives
// an allocation. kCorruptStream, prefixed with `name`, on a short payload,
// too many levels for it, a Rice split above kMaxCoefficientOrder or a bad
// arithmetic stream (truncated, trailing bytes, impossible value).
// `spatial` must be what the encoder was given (nullptr or the same adjacency).
Status DecodeCoefficients(std::span<const uint8_t> bytes, const CoefficientBands& bands, Eigen::Index cols,
                          const std::string& name, IntSignalBlock* out, const CsrAdjacency* spatial = nullptr);

// The same count check on a whole payload that ends with a coefficient
// payload, for a decoder to make before it builds anything of the block's
// size (the bands of N rows, say): kCorruptStream unless `bytes` can hold
// rows x cols levels.
Status CheckCoefficientCount(std::span<const uint8_t> bytes, int64_t rows, int64_t cols, const std::string& name);

}  // namespace famc
