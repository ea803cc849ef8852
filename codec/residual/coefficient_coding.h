// Entropy coding of a block of integer transform coefficients, shared by the
// `dct` and `lift` residual coders and by the motion side information
// (DESIGN.md §5, §6): one routine, so every coder uses the same binarization.
//
// A block is N x C (signal_block.h: row r = coefficient r along time, column
// c = one signal; coordinate = c % 3, since the F x 3V layout interleaves
// x y z). Every row belongs to a band (frequency band of the DCT, or lifting
// level); contexts are per (band, coordinate, neighbourhood), where the
// neighbourhood counts the non-zero coefficients among the already coded
// (r-1, c) and (r, c-3) ones (0, 1 or 2). Values are coded row by row (row
// order = band order), each with EncodeSigned (significance, UEG-k of |v|-1,
// sign in bypass).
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
#include "codec/residual/signal_block.h"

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

// Codes `block` (N x C, N = bands.band_of_row.size()).
std::vector<uint8_t> EncodeCoefficients(const IntSignalBlock& block, const CoefficientBands& bands);

// Decodes into `out`, which the caller has sized N x C (N =
// bands.band_of_row.size()). kCorruptStream, prefixed with `name`, on a short
// payload, a Rice split above kMaxCoefficientOrder or a bad arithmetic stream
// (truncated, trailing bytes, impossible value).
Status DecodeCoefficients(std::span<const uint8_t> bytes, const CoefficientBands& bands,
                          const std::string& name, IntSignalBlock* out);

}  // namespace famc
