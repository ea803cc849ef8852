#include "codec/pipeline/famc_shared.h"

#include <algorithm>
#include <cmath>

#include "codec/residual/dct_shared.h"
#include "codec/residual/lift_shared.h"
#include "codec/ld/ld_shared.h"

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
  if (qWeights != 0 && (qWeights < 1 || qWeights > 31)) return RangeError("qWeights (0 = matched)", qWeights, 1, 31);
  if (qFrame0 < 4 || qFrame0 > 24) return RangeError("qFrame0", qFrame0, 4, 24);
  if (qGlobal < 4 || qGlobal > 24) return RangeError("qGlobal", qGlobal, 4, 24);
  if (!(target_kbps >= 0 && target_kbps <= 1e9)) return RangeError("target_kbps", target_kbps, 0, 1e9);
  if (!(target_bpvf >= 0 && target_bpvf <= 1e4)) return RangeError("target_bpvf", target_bpvf, 0, 1e4);
  if (target_kbps > 0 && target_bpvf > 0)
    return InvalidArgumentError("famc options: target_kbps = " + std::to_string(target_kbps) +
                                " and target_bpvf = " + std::to_string(target_bpvf) +
                                " are both set; give one rate target");
  if (allocate != 0 && allocate != 1) return RangeError("allocate", allocate, 0, 1);
  if (qLD < kMinLdBits || qLD > kMaxLdBits) return RangeError("qLD", qLD, kMinLdBits, kMaxLdBits);
  if (ldLayers < 1 || ldLayers > kMaxLdLayers) return RangeError("ldLayers", ldLayers, 1, kMaxLdLayers);
  if (ldP < 1 || ldP > 65536) return RangeError("ldP", ldP, 1, 65536);
  if (ldB < 0 || ldB > kMaxLdBLevels) return RangeError("ldB", ldB, 0, kMaxLdBLevels);
  if (ldP > (1 << ldB))
    return InvalidArgumentError("famc options: ldP = " + std::to_string(ldP) + " needs ldB >= " +
                                std::to_string(static_cast<int>(std::ceil(std::log2(ldP)))) +
                                " (B frames between two P frames fit ldB bisection levels), ldB = " +
                                std::to_string(ldB));
  if (ldPred < 0 || ldPred > 2) return RangeError("ldPred", ldPred, 0, 2);
  if (skinning != 0 && skinning != 1) return RangeError("skinning", skinning, 0, 1);
  return Status::Ok();
}

int MatchedQatForError(double residual_range, double rms_error) {
  if (!(residual_range > 0) || !(rms_error > 0)) return 18;  // nothing left to match: finest
  const double q = std::log2(residual_range / (rms_error * std::sqrt(12.0)));
  return std::clamp(static_cast<int>(std::lround(q)) + 7, 12, 18);
}

double TargetBytes(const FamcOptions& options, int num_vertices, int num_frames) {
  if (options.target_kbps > 0) return options.target_kbps * 1024.0 * num_frames / (8.0 * kTargetFps);
  const double bpvf = options.target_bpvf > 0 ? options.target_bpvf : kDefaultTargetBpvf;
  return bpvf * num_vertices * static_cast<double>(num_frames) / 8.0;
}

int EffectiveQat(const FamcOptions& options, FamcResidualMode mode) {
  if (options.qAT != 0) return options.qAT;
  switch (mode) {
    case FamcResidualMode::kLift: return std::clamp(options.qCoord + 7, 12, 18);
    case FamcResidualMode::kDct: return std::clamp(options.qDCT + 8, 10, 13);
    case FamcResidualMode::kLd: return std::clamp(options.qLD + 7, 12, 18);
    case FamcResidualMode::kPca:
    case FamcResidualMode::kLiftOpt: return kProbeQat;
  }
  return kProbeQat;
}

int EffectiveQweights(const FamcOptions& options, FamcResidualMode mode) {
  if (options.qWeights != 0) return options.qWeights;
  return mode == FamcResidualMode::kDct ? std::clamp(options.qDCT + 7, 10, 12) : 16;
}

PositionMatrix StaticPrediction(const VertexPositions& frame0, int num_frames) {
  PositionMatrix p(num_frames, 3 * frame0.rows());
  for (int t = 0; t < num_frames; ++t)
    for (Eigen::Index v = 0; v < frame0.rows(); ++v) p.row(t).segment<3>(3 * v) = frame0.row(v);
  return p;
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
