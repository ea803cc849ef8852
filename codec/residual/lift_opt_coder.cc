#include "codec/residual/lift_opt_coder.h"

#include "codec/residual/lift_opt_decoder.h"
#include "codec/residual/lift_opt_encoder.h"

namespace famc {
namespace {

class LiftOptResidualEncoder final : public RateTargetedResidualEncoder {
 public:
  explicit LiftOptResidualEncoder(const LiftOptOptions& options)
      : RateTargetedResidualEncoder(LiftOptCoderSpec::kName, options), allocate_(options.allocate) {}

 private:
  bool Previews() const override { return true; }
  bool ConsumesRestorableProbe() const override { return true; }

  StatusOr<RateTargetedResult> CodeAt(MotionCandidate& candidate, const ResidualContext& ctx, int64_t budget_bytes,
                                      bool may_preview, bool consume, bool /*measure_error: never asked*/,
                                      bool reconstruct) const override {
    const int rows = static_cast<int>(candidate.residual.rows());
    const int64_t minimum = LiftOptMinimumBytes(rows, ctx.vertex_adjacency != nullptr);
    if (budget_bytes < minimum)
      return RateTargetedResult(BudgetShortfall{budget_bytes, minimum,
                                                "lift-opt residual: budget " + std::to_string(budget_bytes) +
                                                    " bytes below the " + std::to_string(minimum) +
                                                    " bytes its header needs"});
    LiftOptParams params;
    params.budget_bytes = budget_bytes;
    params.allocate = allocate_;
    params.spatial = ctx.vertex_adjacency;
    params.preview = may_preview;
    params.reconstruction = reconstruct;
    LiftOptReport report;
    RateTargetedCoding coding;
    ASSIGN_OR_RETURN(coding.encoding, consume ? EncodeLiftOptResidual(std::move(candidate.residual), params, &report)
                                              : EncodeLiftOptResidual(candidate.residual, params, &report));
    if (!report.complete) {
      // The preview stopped before its pass: finishing resumes its search.
      params.preview = false;
      params.hint = report.hint;
      params.reconstruction = ctx.reconstruction;  // only the caller reads the finish's
      coding.finish = [&candidate, params]() {
        LiftOptReport finished;
        return EncodeLiftOptResidual(std::move(candidate.residual), params, &finished);
      };
    }
    return RateTargetedResult(std::move(coding));
  }

  bool allocate_;
};

class LiftOptResidualDecoder final : public ResidualDecoder {
 public:
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode&) const override {
    return DecodeLiftOptResidual(payload, ctx.num_frames - 1, 3 * ctx.num_vertices, where, ctx.vertex_adjacency);
  }
};

}  // namespace

std::vector<ParamField<LiftOptOptions>> LiftOptCoderSpec::Params() {
  std::vector<ParamField<LiftOptOptions>> out = RateTargetParams<LiftOptOptions>();
  out.push_back(BoolParam<LiftOptOptions>("allocate", "1: model-based step per subband, 0: one common step (ablation)",
                                          &LiftOptOptions::allocate));
  return out;
}

std::unique_ptr<ResidualEncoder> LiftOptCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<LiftOptResidualEncoder>(options);
}

std::unique_ptr<ResidualDecoder> LiftOptCoderSpec::MakeDecoder(const Options&) {
  return std::make_unique<LiftOptResidualDecoder>();
}

}  // namespace famc
