#include "tests/conformance/zero_residual_coder.h"

namespace famc::testing {
namespace {

class ZeroResidualEncoder final : public QuantizedResidualEncoder {
 public:
  explicit ZeroResidualEncoder(const ZeroResidualOptions& options) : options_(options) {}

 private:
  int MatchedQat() const override { return options_.qat; }
  StatusOr<ResidualEncoding> EncodeBlock(const SignalBlock& residual, const ResidualContext&) const override {
    return ResidualEncoding{{}, SignalBlock::Zero(residual.rows(), residual.cols())};
  }
  ZeroResidualOptions options_;
};

class ZeroResidualDecoder final : public ResidualDecoder {
 public:
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode&) const override {
    if (!payload.empty())
      return CorruptStreamError(where + ": " + std::to_string(payload.size()) + " bytes in an empty residual");
    return SignalBlock(SignalBlock::Zero(ctx.num_frames - 1, 3 * ctx.num_vertices));
  }
};

}  // namespace

std::vector<ParamField<ZeroResidualOptions>> ZeroResidualCoderSpec::Params() {
  return {
      IntParam<ZeroResidualOptions>("zqAT", "bits", "qAT asked of the motion model", 4, 24, &ZeroResidualOptions::qat)};
}

std::unique_ptr<ResidualEncoder> ZeroResidualCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<ZeroResidualEncoder>(options);
}

std::unique_ptr<ResidualDecoder> ZeroResidualCoderSpec::MakeDecoder(const Options&) {
  return std::make_unique<ZeroResidualDecoder>();
}

}  // namespace famc::testing
