// What the FAMC `lift` residual encoder and decoder agree on (DESIGN.md §5
// "lift" row, §5.1; ref LiftCodec).
//
// Input: the residual block N x 3V (signal_block.h; row r = one frame,
// column 3v + j = coordinate j of vertex v). In the FAMC coder N = F - 1:
// the residuals of frames 1..F-1 (frame 0 is sent by the key-frame coder).
//
// Steps (all distortion comes from step 1; the rest is lossless):
//   1. per component j (x, y, z): FamcLiftQuantizer over the component's
//      range [min_j, max_j] at `bits`, q in [0, 2^bits - 1];
//   2. q -= z_j, z_j = the level of 0.0 (so the low band is centred on 0;
//      both sides compute z_j from min_j, max_j, bits);
//   3. integer (4,2) lifting along time (ForwardLiftingInt);
//   4. coefficients entropy coded with contexts per level and coordinate
//      (coefficient_coding.h, LiftingBands).
//
// Payload (little-endian):
//   u8 bits; 3 x (f64 min_j, f64 max_j); then the coefficient payload.
#pragma once

#include <cstddef>

namespace famc {

// Bits per quantized residual accepted by the lift coder.
inline constexpr int kMinLiftBits = 1;
inline constexpr int kMaxLiftBits = 24;
// Bytes before the coefficient payload: bits + 6 doubles.
inline constexpr size_t kLiftHeaderBytes = 1 + 6 * 8;

}  // namespace famc
