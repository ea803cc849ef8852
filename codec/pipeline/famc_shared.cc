#include "codec/pipeline/famc_shared.h"

#include <algorithm>

#include "codec/residual/dct_shared.h"
#include "codec/residual/lift_shared.h"

namespace famc {
namespace {

Status RangeError(const char* key, double v, double lo, double hi) {
  return InvalidArgumentError(std::string("famc options: ") + key + " = " + std::to_string(v) +
                              " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace

Status FamcOptions::Validate() const {
  if (qCoord < kMinLiftBits || qCoord > kMaxLiftBits) return RangeError("qCoord", qCoord, kMinLiftBits, kMaxLiftBits);
  if (qDCT < kMinDctBits || qDCT > kMaxDctBits) return RangeError("qDCT", qDCT, kMinDctBits, kMaxDctBits);
  if (qAT != 0 && (qAT < 4 || qAT > 24)) return RangeError("qAT (0 = matched)", qAT, 4, 24);
  if (clusters < 0 || clusters > 1000000) return RangeError("clusters", clusters, 0, 1000000);
  if (!(globalRMSE > 0 && globalRMSE < 1)) return RangeError("globalRMSE", globalRMSE, 0, 1);
  if (!(ratioWeights >= 0 && ratioWeights <= 1)) return RangeError("ratioWeights", ratioWeights, 0, 1);
  if (qWeights < 1 || qWeights > 31) return RangeError("qWeights", qWeights, 1, 31);
  if (qFrame0 < 4 || qFrame0 > 24) return RangeError("qFrame0", qFrame0, 4, 24);
  if (qGlobal < 4 || qGlobal > 24) return RangeError("qGlobal", qGlobal, 4, 24);
  return Status::Ok();
}

int EffectiveQat(const FamcOptions& options, FamcResidualMode mode) {
  if (options.qAT != 0) return options.qAT;
  return mode == FamcResidualMode::kLift ? std::clamp(options.qCoord + 7, 12, 18)
                                         : std::clamp(options.qDCT + 7, 10, 16);
}

VertexPositions FamcReferenceFrame(const VertexPositions& frame0,
                                   const BarycenterTrajectory& barycenters) {
  VertexPositions r = frame0;
  r.rowwise() -= barycenters.row(0);
  return r;
}

Animation AssembleFamcReconstruction(const VertexPositions& frame0, const PositionMatrix& prediction,
                                     const SignalBlock& residual,
                                     const BarycenterTrajectory& barycenters) {
  const int f_count = static_cast<int>(prediction.rows());
  const int v_count = static_cast<int>(frame0.rows());
  Animation out(f_count, v_count);
  out.frame(0) = frame0;
  for (int t = 1; t < f_count; ++t) {
    double* dst = out.mutable_positions().row(t).data();
    const double* p = prediction.row(t).data();
    const double* e = residual.row(t - 1).data();
    for (int v = 0; v < v_count; ++v)
      for (int j = 0; j < 3; ++j) {
        const size_t i = static_cast<size_t>(3 * v + j);
        dst[i] = (p[i] + e[i]) + barycenters(t, j);
      }
  }
  return out;
}

}  // namespace famc
