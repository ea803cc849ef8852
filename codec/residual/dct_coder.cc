#include "codec/residual/dct_coder.h"

#include <algorithm>
#include <cmath>

#include "codec/residual/dct_decoder.h"
#include "codec/residual/dct_encoder.h"
#include "codec/signal/dct_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {
namespace {

class DctResidualEncoder final : public QuantizedResidualEncoder {
 public:
  explicit DctResidualEncoder(const DctOptions& options) : options_(options) {}
  int MatchedQweights() const override { return DctMatchedQweights(options_.qDCT); }

 private:
  int MatchedQat() const override { return DctMatchedQat(options_.qDCT); }
  double QuantizerStep(const SignalBlock& residual) const override {
    auto plan = DctPlan::Create(static_cast<int>(residual.rows()));
    if (!plan.ok()) return 0;
    SignalBlock coeff = residual;
    if (!plan->Forward(coeff).ok()) return 0;
    double sum = 0;
    for (int j = 0; j < 3; ++j) {
      auto q = FamcDctQuantizer::Fit(ComponentValues(coeff, j), options_.qDCT);
      if (!q.ok()) return 0;
      sum += q->step() * q->step() / 3.0;
    }
    return std::sqrt(sum);
  }
  StatusOr<ResidualEncoding> EncodeBlock(const SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeDctResidual(residual, options_.qDCT, ctx.vertex_adjacency);
  }
  StatusOr<ResidualEncoding> EncodeBlockInPlace(SignalBlock& residual, const ResidualContext& ctx) const override {
    return EncodeDctResidualInPlace(&residual, options_.qDCT, ctx.vertex_adjacency);
  }
  DctOptions options_;
};

class DctResidualDecoder final : public ResidualDecoder {
 public:
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode&) const override {
    return DecodeDctResidual(payload, ctx.num_frames - 1, 3 * ctx.num_vertices, where, ctx.vertex_adjacency);
  }
};

}  // namespace

int DctMatchedQat(int q_dct) { return std::clamp(q_dct + 8, 10, 13); }
int DctMatchedQweights(int q_dct) { return std::clamp(q_dct + 7, 10, 12); }

std::vector<ParamField<DctOptions>> DctCoderSpec::Params() {
  return {IntParam<DctOptions>("qDCT", "bits", "DCT coefficient quantization per component", kMinDctBits, kMaxDctBits,
                               &DctOptions::qDCT)};
}

std::unique_ptr<ResidualEncoder> DctCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<DctResidualEncoder>(options);
}

std::unique_ptr<ResidualDecoder> DctCoderSpec::MakeDecoder(const Options&) {
  return std::make_unique<DctResidualDecoder>();
}

}  // namespace famc
