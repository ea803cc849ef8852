// The (4,2) lifting wavelet along time of the FAMC `lift` residual coder and
// of `lift-opt` (DESIGN.md §5.1; Calderbank, Daubechies, Sweldens, Yeo 1998,
// "Wavelet transforms that map integers to integers"; the reference's
// LiftScheme). Unnormalized: no scaling of the bands.
//
// One level on a signal x of length L >= 7 (ne = ceil(L/2) evens, no =
// floor(L/2) odds; ne >= 4 is what the border rules need):
//   1. split:   e[k] = x[2k] (k < ne), d[k] = x[2k+1] (k < no); the level's
//               output is [e | d], evens first.
//   2. predict: d[k] -= P_k, a cubic Lagrange prediction of x[2k+1] from the
//               four evens e[w..w+3] with w = clamp(k-1, 0, ne-4). In weights:
//                 k = 0                      (5, 15, -5, 1)/16    on e[0..3]
//                 1 <= k <= ne-3 (interior)  (-1, 9, 9, -1)/16    on e[k-1..k+2]
//                 k = ne-2                   (1, -5, 15, 5)/16    on e[ne-4..ne-1]
//                 k = ne-1 (even L only)     (-5, 21, -35, 35)/16 on e[ne-4..ne-1]
//               The last one extrapolates: for even L the last odd sample
//               lies after the last even. For odd L the last odd is k = no-1
//               = ne-2, between the last two evens, and uses the k = ne-2 row.
//               At ne = 4 there is one interior odd (k = 1, on e[0..3]).
//   3. update:  e[k] += (d[k-1] + d[k])/4 for the inner evens 1 <= k <= ne-2
//               only (e[0] and e[ne-1] are not updated), with the predicted d.
// Recursion: the next level runs on the low band e (length ceil(L/2)) while
// that length is >= 7; a signal shorter than 7 is left as it is (0 levels).
//
// Levels: J(N) = the number of j >= 0 with 6·2^j < N, i.e. 0 for N <= 6 and
// floor(log2((N-1)/6)) + 1 otherwise (N = 48: 3, 70: 4, 175: 5, 201: 6,
// 204: 6, 400: 7). With L_j = ceil(N/2^j) the output layout is
//   rows [0, L_J)          low band A_J (length 4..6 when J >= 1)
//   rows [L_j, L_{j-1})    detail band H_j, j = J (coarsest) .. 1 (finest),
// so H_1 is the last floor(N/2) rows.
//
// Integer version (lossless, FAMC Lift): P_k and the update are rounded to the
// nearest integer, halves away from zero (the reference's Round; unlike the
// textbook floor(v + 1/2) it keeps the transform odd: T(-x) = -T(x)). The
// inverse undoes the same rounded values in reverse order, so it is exact for
// every length. Levels run in 32-bit arithmetic while their inputs are below
// 2^23 in magnitude (then no intermediate can overflow), else in 64-bit.
// Values must stay within ±(2^31 - 1): a level whose input or output leaves
// that range (coefficients grow at most 7·4.5^(J-1) times the largest input,
// so only inputs far beyond any quantized residual can) is an InvalidArgument
// (forward) or CorruptStream (inverse) error, never a wrap-around.
// Real-valued version (lift-opt): the same steps without rounding.
//
// Shape: blocks are N x C, row t = time t, one signal per column
// (codec/signal/signal_block.h; the F x 3V residual matrix as it is). Work
// is O(N·C), spread over OpenMP threads by fixed column groups; every column
// is computed independently, so results do not depend on the thread count.
#pragma once

#include <vector>

#include "codec/core/status.h"
#include "codec/signal/signal_block.h"

namespace famc {

// J(n) above; 0 for n <= 6.
int LiftingLevels(int n);

// One band of the transformed signal.
struct LiftingSubband {
  int level = 0;   // 0: low band A_J; j >= 1: detail band H_j (1 = finest)
  int offset = 0;  // first row of the band
  int length = 0;  // rows in the band
};

// The bands of a length-n transform in row order: A_J, H_J, ..., H_1
// (J + 1 bands; a single band {0, 0, n} when J = 0). n >= 1.
std::vector<LiftingSubband> LiftingSubbands(int n);

// In place, along the rows of every column; block.rows() >= 1 (0 rows:
// InvalidArgument).
Status ForwardLiftingInt(IntSignalBlockRef block);
Status InverseLiftingInt(IntSignalBlockRef block);
Status ForwardLiftingReal(SignalBlockRef block);
Status InverseLiftingReal(SignalBlockRef block);

// Synthesis-basis energies of the real-valued transform of length n (the
// weights w_i of paper eq. 6, DESIGN.md §5.2): coefficient i's energy is the
// squared norm of InverseLiftingReal applied to the unit impulse at row i,
// so the distortion of a time signal is Σ_i w_i·(coefficient error)² when
// errors are uncorrelated. Interior coefficients tend to DESIGN.md §5.1's
// values (H1 0.6733, H2 0.9760, H3 1.8781, ..., doubling per level); the
// borders differ. (An interior low-band coefficient after J levels, which
// the full recursion never has, is 1.6406 for J = 1 but ≈ 1.602·2^(J-1)
// beyond: DESIGN.md's 1.6406·2^(J-1) is 2.4 % high.)
struct LiftingEnergies {
  std::vector<double> per_coefficient;  // n values, row order
  std::vector<double> per_subband;      // mean over each band, LiftingSubbands(n) order
};
// O(n²): 1 <= n <= kMaxEnergyLength, else InvalidArgument.
inline constexpr int kMaxEnergyLength = 1 << 14;
StatusOr<LiftingEnergies> ComputeLiftingEnergies(int n);

}  // namespace famc
