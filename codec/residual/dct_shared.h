// What the FAMC `dct` residual encoder and decoder agree on (DESIGN.md §5
// "dct" row; ref DCTEncoder).
//
// Input: the residual block N x 3V (signal_block.h; row r = one frame,
// column 3v + j = coordinate j of vertex v). In the FAMC coder N = F - 1:
// the residuals of frames 1..F-1 (frame 0 is sent by the key-frame coder).
//
// Steps:
//   1. orthonormal DCT-II along time of every column (DctPlan, length N);
//   2. per component j: one FamcDctQuantizer over all vertices and
//      frequencies, q = round(c (2^bits - 1) / max|c|), max|c| sent;
//   3. coefficients entropy coded with contexts per frequency band (bit
//      width of the frequency index) and coordinate (coefficient_coding.h,
//      DctBands).
// The decoder dequantizes and runs the inverse DCT on the whole N x 3V block
// (the encoder computes its reconstruction the same way, so both agree bit
// for bit; dct_transform.h: equal block widths give equal results).
//
// Payload (little-endian): u8 bits; 3 x f64 max|c|_j; coefficient payload.
#pragma once

#include <cstddef>

namespace famc {

inline constexpr int kMinDctBits = 1;
inline constexpr int kMaxDctBits = 24;
// Bytes before the coefficient payload: bits + 3 doubles.
inline constexpr size_t kDctHeaderBytes = 1 + 3 * 8;

}  // namespace famc
