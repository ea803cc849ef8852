#include "codec/ld/ld_coder.h"

#include <algorithm>
#include <cmath>

#include "codec/ld/ld_decoder.h"
#include "codec/ld/ld_encoder.h"
#include "codec/ld/ld_layers.h"

namespace famc {
namespace {

class LdResidualEncoder final : public QuantizedResidualEncoder {
 public:
  explicit LdResidualEncoder(const LdOptions& options) : options_(options) {}
  bool UsesMotionModel() const override { return options_.skinning; }

 private:
  int MatchedQat() const override { return LdMatchedQat(options_.params.qLD); }
  double QuantizerStep(const SignalBlock& residual) const override {
    double sum = 0;
    for (int j = 0; j < 3; ++j) {
      const double* d = residual.data();  // row-major: value k is coordinate k % 3
      double lo = d[j], hi = d[j];
      for (Eigen::Index k = j; k < residual.size(); k += 3) lo = std::min(lo, d[k]), hi = std::max(hi, d[k]);
      const double bin = std::ldexp(hi - lo, -options_.params.qLD);
      sum += bin * bin / 3.0;
    }
    return std::sqrt(sum);
  }
  StatusOr<ResidualEncoding> EncodeBlock(const SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeLdResidual(residual, *ctx.triangles, options_.params);
  }
  StatusOr<ResidualEncoding> EncodeBlockInPlace(SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeLdResidualInPlace(&residual, *ctx.triangles, options_.params);
  }
  LdOptions options_;
};

class LdResidualDecoder final : public ResidualDecoder {
 public:
  explicit LdResidualDecoder(bool skinning) : skinning_(skinning) {}
  bool UsesMotionModel() const override { return skinning_; }
  bool DecodesPartially() const override { return true; }
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode& partial) const override {
    LdDecodeOptions ld;
    ld.max_layers = partial.ld_layers;
    ld.ip_only = partial.ld_ip_only;
    return DecodeLdResidual(payload, ctx.num_frames - 1, 3 * ctx.num_vertices, *ctx.triangles, where, ld);
  }

 private:
  bool skinning_;
};

}  // namespace

Status LdOptions::Validate() const {
  if (params.p_distance > (1 << std::clamp(params.b_levels, 0, 30)))
    return InvalidArgumentError(
        "famc options: ldP = " + std::to_string(params.p_distance) +
        " needs ldB >= " + std::to_string(static_cast<int>(std::ceil(std::log2(params.p_distance)))) +
        " (B frames between two P frames fit ldB bisection levels), ldB = " + std::to_string(params.b_levels));
  return Status::Ok();
}

int LdMatchedQat(int q_ld) { return std::clamp(q_ld + 7, 12, 18); }

std::vector<ParamField<LdOptions>> LdCoderSpec::Params() {
  using O = LdOptions;
  std::vector<ParamField<LdParams>> ld = {
      IntParam<LdParams>("qLD", "bits", "residual quantization bin: component range / 2^qLD", kMinLdBits, kMaxLdBits,
                         &LdParams::qLD),
      IntParam<LdParams>("ldLayers", "layers", "spatial layers, base included", 1, kMaxLdLayers, &LdParams::layers),
      IntParam<LdParams>("ldP", "frames", "distance between I/P frames (1: all P)", 1, kMaxLdP, &LdParams::p_distance),
      IntParam<LdParams>("ldB", "levels", "hierarchical B levels between P frames (ldP <= 2^ldB)", 0, kMaxLdBLevels,
                         &LdParams::b_levels),
      EnumParam<LdParams>("ldPred", "predictor", {{"delta", 0}, {"linear", 1}, {"rotation-invariant", 2}},
                          &LdParams::predictor),
  };
  std::vector<ParamField<O>> out;
  for (auto& f : ld) out.push_back(Rebase<O, LdParams>(std::move(f), [](O& o) -> LdParams& { return o.params; }));
  out.push_back(
      BoolParam<O>("skinning", "1: on the skinning residuals, 0: no motion model (x_t - frame 0)", &O::skinning));
  return out;
}

std::unique_ptr<ResidualEncoder> LdCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<LdResidualEncoder>(options);
}

std::unique_ptr<ResidualDecoder> LdCoderSpec::MakeDecoder(const Options& options) {
  return std::make_unique<LdResidualDecoder>(options.skinning);
}

}  // namespace famc
