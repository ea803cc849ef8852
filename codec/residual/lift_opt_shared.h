// What the `lift-opt` residual encoder and decoder agree on (DESIGN.md §5
// "lift-opt" row, §5.1, §5.2; paper §3.2).
//
// Input: the residual block N x 3V (signal_block.h; row r = one frame,
// column 3v + j = coordinate j of vertex v), real-valued.
//
// Steps:
//   1. real-valued (4,2) lifting along time (ForwardLiftingReal), J =
//      LiftingLevels(N) levels, bands A_J, H_J, ..., H_1;
//   2. subband s = 3·b + j for band b of LiftingSubbands(N) (row order) and
//      coordinate j: S = 3·(J + 1) subbands;
//   3. each subband quantized by its own DeadZoneQuantizer, step Δ_s, with
//      the frozen dead zone kLiftOptDeadZone and offset kLiftOptReconstruction
//      (chosen on the GG model curves: over shapes 0.6-1.5 and rates 0.05-2
//      bits per coefficient this pair is within 0.1 dB of the best of z in
//      {0.5 .. 1}, g in {0.3, 0.4, 0.5}; plain rounding z = g = 0.5 loses
//      0.3-0.6 dB). Δ_s = 0 marks a skipped subband: all its coefficients
//      are 0 and nothing of it is coded;
//   4. the levels of the rows of every band that has at least one coded
//      subband are entropy coded with EncodeCoefficients and
//      LiftingCodedBands (the shared coder, contexts per level and
//      coordinate); rows of bands whose three subbands are skipped are not
//      coded at all;
//   5. decoder: levels -> x̂ = DequantizeValue -> InverseLiftingReal.
//
// Payload (little-endian):
//   S x f32 Δ_s (0 = skipped, else finite and in [kLiftOptMinStep,
//   kLiftOptMaxStep]); then the coefficient payload (coefficient_coding.h)
//   of the coded rows. Nothing else: N and V come from the container.
#pragma once

#include <cstddef>
#include <vector>

#include "codec/signal/coefficient_coding.h"
#include "codec/signal/lifting_transform.h"

namespace famc {

// Dead-zone quantizer of every subband (residual_quantizer.h DeadZoneParams):
// zero-bin half-width [steps] and reconstruction offset [bins].
inline constexpr double kLiftOptDeadZone = 0.75;
inline constexpr double kLiftOptReconstruction = 0.4;

// Range of a step [signal units]: the encoder clamps to it, then stores the
// step as f32; the decoder rejects a step outside the f32 values of the bounds.
inline constexpr double kLiftOptMinStep = 1e-30;
inline constexpr double kLiftOptMaxStep = 1e30;

// Subbands of a length-n transform: 3 per band.
inline int LiftOptNumSubbands(int n) { return 3 * static_cast<int>(LiftingSubbands(n).size()); }

// Bytes of the step table.
inline size_t LiftOptHeaderBytes(int n) { return 4 * static_cast<size_t>(LiftOptNumSubbands(n)); }

// The rows that are coded and their bands: LiftingBands(n) restricted to the
// rows of the bands b with coded[b] (coded.size() = number of bands) and,
// given `keep` (n entries), to the rows r with keep[r] (the encoder's rate
// search codes such subsets). A parent row that is not coded becomes -1.
// rows[k] = original row of coded row k, band_index[k] its band's index in
// LiftingSubbands(n) (subband of column c: 3·band_index[k] + c % 3).
struct LiftOptCodedRows {
  std::vector<int> rows;
  std::vector<int> band_index;
  CoefficientBands bands;
};
inline LiftOptCodedRows LiftingCodedBands(int n, const std::vector<bool>& coded,
                                          const std::vector<char>* keep = nullptr) {
  const CoefficientBands all = LiftingBands(n);
  const std::vector<LiftingSubband> subbands = LiftingSubbands(n);
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  LiftOptCodedRows out;
  out.bands.num_bands = all.num_bands;
  for (size_t b = 0; b < subbands.size(); ++b) {
    if (!coded[b]) continue;
    for (int r = subbands[b].offset; r < subbands[b].offset + subbands[b].length; ++r) {
      if (keep && !(*keep)[static_cast<size_t>(r)]) continue;
      new_index[static_cast<size_t>(r)] = static_cast<int>(out.rows.size());
      out.rows.push_back(r);
      out.band_index.push_back(static_cast<int>(b));
    }
  }
  for (int r : out.rows) {
    out.bands.band_of_row.push_back(all.band_of_row[static_cast<size_t>(r)]);
    const int parent = all.parent_of_row[static_cast<size_t>(r)];
    out.bands.parent_of_row.push_back(parent >= 0 ? new_index[static_cast<size_t>(parent)] : -1);
  }
  return out;
}

}  // namespace famc
