#include "codec/residual/lift_coder.h"

#include <algorithm>
#include <cmath>

#include "codec/residual/lift_decoder.h"
#include "codec/residual/lift_encoder.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {
namespace {

class LiftResidualEncoder final : public QuantizedResidualEncoder {
 public:
  explicit LiftResidualEncoder(const LiftOptions& options) : options_(options) {}

 private:
  int MatchedQat() const override { return LiftMatchedQat(options_.qCoord); }
  double QuantizerStep(const SignalBlock& residual) const override {
    double sum = 0;
    for (int j = 0; j < 3; ++j) {
      auto q = FamcLiftQuantizer::FitZeroOnGrid(ComponentValues(residual, j), options_.qCoord);
      if (!q.ok()) return 0;
      sum += q->step() * q->step() / 3.0;
    }
    return std::sqrt(sum);
  }
  StatusOr<ResidualEncoding> EncodeBlock(const SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeLiftResidual(residual, options_.qCoord, ctx.vertex_adjacency);
  }
  StatusOr<ResidualEncoding> EncodeBlockInPlace(SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeLiftResidualInPlace(&residual, options_.qCoord, ctx.vertex_adjacency);
  }
  LiftOptions options_;
};

class LiftResidualDecoder final : public ResidualDecoder {
 public:
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode&) const override {
    return DecodeLiftResidual(payload, ctx.num_frames - 1, 3 * ctx.num_vertices, where, ctx.vertex_adjacency);
  }
};

}  // namespace

int LiftMatchedQat(int q_coord) { return std::clamp(q_coord + 7, 12, 18); }

std::vector<ParamField<LiftOptions>> LiftCoderSpec::Params() {
  return {IntParam<LiftOptions>("qCoord", "bits", "residual quantization per component range", kMinLiftBits,
                                kMaxLiftBits, &LiftOptions::qCoord)};
}

std::unique_ptr<ResidualEncoder> LiftCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<LiftResidualEncoder>(options);
}

std::unique_ptr<ResidualDecoder> LiftCoderSpec::MakeDecoder(const Options&) {
  return std::make_unique<LiftResidualDecoder>();
}

}  // namespace famc
