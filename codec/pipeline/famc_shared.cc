#include "codec/pipeline/famc_shared.h"

#include <algorithm>
#include <cmath>

namespace famc {

std::vector<ParamField<FamcMotionOptions>> FamcMotionParams() {
  using O = FamcMotionOptions;
  return {
      WithSentinel(
          IntParam<O>("qAT", "bits", "control-point trajectory DCT quantization (0: chosen by the residual coder)",
                      kMinQat, kMaxQat, &O::qAT),
          0, "matched"),
      IntParam<O>("clusters", "count", "target cluster count K (0: stop by globalRMSE)", 0, kMaxClusters, &O::clusters),
      RealParam<O>("globalRMSE", "fraction of diag0", "segmentation RMSE threshold when clusters=0", 1e-9, 0.999999,
                   &O::globalRMSE),
      RealParam<O>("ratioWeights", "ratio", "skinning-weight pruning ratio", 0, 1, &O::ratioWeights),
      WithSentinel(IntParam<O>("qWeights", "bits", "skinning-weight quantization (0: matched to the residual step)", 1,
                               31, &O::qWeights),
                   0, "matched"),
      IntParam<O>("qFrame0", "bits", "frame-0 quantization per coordinate", 4, 24, &O::qFrame0),
      IntParam<O>("qGlobal", "bits", "global-motion DCT quantization", 4, 24, &O::qGlobal),
      RecordedOnlyWhenSet(EnumParam<O>("motion",
                                       "motion side information: famc (the standard's rules) or rdo (chosen by "
                                       "rate-distortion cost, docs/motion.md)",
                                       {{"famc", 0}, {"rdo", 1}}, &O::motion)),
  };
}

PositionMatrix StaticPrediction(const VertexPositions& frame0, int num_frames) {
  PositionMatrix p(num_frames, 3 * frame0.rows());
  for (int t = 0; t < num_frames; ++t)
    for (Eigen::Index v = 0; v < frame0.rows(); ++v) p.row(t).segment<3>(3 * v) = frame0.row(v);
  return p;
}

VertexPositions FamcReferenceFrame(const VertexPositions& frame0, const BarycenterTrajectory& barycenters) {
  VertexPositions r = frame0;
  r.rowwise() -= barycenters.row(0);
  return r;
}

Animation AssembleFamcReconstruction(const VertexPositions& frame0, PositionMatrix&& prediction,
                                     const SignalBlock& residual, const BarycenterTrajectory& barycenters) {
  const int f_count = static_cast<int>(prediction.rows());
  const int v_count = static_cast<int>(frame0.rows());
  // In the prediction's own storage: one fresh V x F buffer fewer (touching
  // one costs more than the sums here), the same operations per value.
  PositionMatrix positions = std::move(prediction);
  for (int v = 0; v < v_count; ++v) positions.row(0).segment<3>(3 * v) = frame0.row(v);
  for (int t = 1; t < f_count; ++t) {
    double* dst = positions.row(t).data();
    const double* e = residual.row(t - 1).data();
    for (int v = 0; v < v_count; ++v)
      for (int j = 0; j < 3; ++j) {
        const size_t i = static_cast<size_t>(3 * v + j);
        dst[i] = (dst[i] + e[i]) + barycenters(t, j);
      }
  }
  return Animation(std::move(positions), TriangleMatrix());
}

}  // namespace famc
