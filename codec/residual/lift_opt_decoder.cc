#include "codec/residual/lift_opt_decoder.h"

#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/signal/coefficient_coding.h"
#include "codec/signal/lifting_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {

StatusOr<SignalBlock> ReconstructLiftOpt(const IntSignalBlock& levels, const LiftOptCodedRows& coded,
                                         const std::vector<double>& steps, int rows, int cols,
                                         const std::string& name) {
  if (levels.rows() != static_cast<Eigen::Index>(coded.rows.size()) || levels.cols() != cols)
    return InternalError(name + ": lift-opt residual: level block has the wrong shape");
  std::vector<DeadZoneQuantizer> quant;
  for (double step : steps) {
    DeadZoneParams p;
    p.step = step > 0 ? step : 1.0;  // a skipped subband's quantizer is never used
    p.dead_zone = kLiftOptDeadZone;
    p.reconstruction = kLiftOptReconstruction;
    auto q = DeadZoneQuantizer::Create(p);
    if (!q.ok()) return CorruptStreamError(name + ": lift-opt residual: " + q.status().message());
    quant.push_back(*q);
  }
  // Rows of skipped bands are 0; each coded row is written once (no zero
  // fill of the whole block first).
  SignalBlock out(rows, cols);
  std::vector<bool> written(static_cast<size_t>(rows), false);
  for (size_t k = 0; k < coded.rows.size(); ++k) {
    const Eigen::Index t = coded.rows[k];
    written[static_cast<size_t>(t)] = true;
    const int32_t* in = levels.row(static_cast<Eigen::Index>(k)).data();
    double* row = out.row(t).data();
    const size_t base = static_cast<size_t>(3 * coded.band_index[k]);
    for (int j = 0; j < 3; ++j) {
      const size_t s = base + static_cast<size_t>(j);
      if (steps[s] > 0) {
        for (Eigen::Index c = j; c < cols; c += 3) row[c] = quant[s].DequantizeValue(in[c]);
        continue;
      }
      for (Eigen::Index c = j; c < cols; c += 3) {
        if (in[c] != 0)
          return CorruptStreamError(name + ": lift-opt residual: subband " + std::to_string(s) +
                                    " is skipped but row " + std::to_string(t) + ", signal " + std::to_string(c) +
                                    " has level " + std::to_string(in[c]));
        row[c] = 0.0;
      }
    }
  }
  for (int t = 0; t < rows; ++t)
    if (!written[static_cast<size_t>(t)]) out.row(t).setZero();
  RETURN_IF_ERROR(InverseLiftingReal(out));
  // Huge steps with huge levels can overflow to infinity; never hand that on.
  if (!out.allFinite()) return CorruptStreamError(name + ": lift-opt residual: reconstruction is not finite");
  return out;
}

StatusOr<SignalBlock> DecodeLiftOptResidual(std::span<const uint8_t> bytes, int rows, int cols, const std::string& name,
                                            const CsrAdjacency* spatial) {
  if (rows < 1 || cols < 3 || cols % 3 != 0) return InternalError(name + ": lift-opt residual: bad block shape");
  const int num_subbands = LiftOptNumSubbands(rows);
  if (bytes.size() < LiftOptHeaderBytes(rows))
    return CorruptStreamError(name + ": lift-opt residual: " + std::to_string(bytes.size()) +
                              " bytes, fewer than the " + std::to_string(LiftOptHeaderBytes(rows)) +
                              " of its step table");
  ByteReader r(bytes, name);
  std::vector<double> steps;
  std::vector<bool> band_coded(static_cast<size_t>(num_subbands / 3), false);
  for (int s = 0; s < num_subbands; ++s) {
    const size_t at = r.position();
    float f = 0;
    RETURN_IF_ERROR(r.GetF32LE(&f));
    const double step = f;
    // The encoder clamps to the range, then rounds to f32: the bounds as f32
    // (float(1e30) is above 1e30).
    if (!(step == 0 || (f >= static_cast<float>(kLiftOptMinStep) && f <= static_cast<float>(kLiftOptMaxStep))))
      return CorruptStreamError(name + ": byte " + std::to_string(at) + ": lift-opt subband " + std::to_string(s) +
                                ": step " + std::to_string(step) + " is neither 0 (skipped) nor in [1e-30, 1e30]");
    steps.push_back(step);
    if (step > 0) band_coded[static_cast<size_t>(s / 3)] = true;
  }
  // The coded rows' levels must fit in the payload before anything of their
  // number is built (skipped bands cost nothing: their rows are not counted).
  const std::vector<LiftingSubband> subbands = LiftingSubbands(rows);
  int64_t coded_rows = 0;
  for (size_t b = 0; b < subbands.size(); ++b)
    if (band_coded[b]) coded_rows += subbands[b].length;
  RETURN_IF_ERROR(CheckCoefficientCount(bytes.subspan(r.position()), coded_rows, cols, name));
  const LiftOptCodedRows coded = LiftingCodedBands(rows, band_coded);
  IntSignalBlock levels;
  if (spatial && 3 * spatial->size() != cols) return InternalError(name + ": lift-opt residual: adjacency size");
  RETURN_IF_ERROR(DecodeCoefficients(bytes.subspan(r.position()), coded.bands, cols, name, &levels, spatial));
  return ReconstructLiftOpt(levels, coded, steps, rows, cols, name);
}

}  // namespace famc
