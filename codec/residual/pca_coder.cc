#include "codec/residual/pca_coder.h"

#include <utility>

#include "codec/residual/pca_decoder.h"
#include "codec/residual/pca_encoder.h"

namespace famc {
namespace {

class PcaResidualCoder final : public RateTargetedResidualEncoder {
 public:
  explicit PcaResidualCoder(const PcaOptions& options)
      : RateTargetedResidualEncoder(PcaCoderSpec::kName, options),
        predict_levels_(options.prediction == PcaPrediction::kLevels) {}

 private:
  bool MeasuresError() const override { return true; }

  StatusOr<RateTargetedResult> CodeAt(MotionCandidate& candidate, const ResidualContext& ctx, int64_t budget_bytes,
                                      bool, bool consume, bool measure_error, bool reconstruct) const override {
    const Partition& partition = *ctx.partition;
    // The floor first: a shortfall leaves the candidate's residual as it was.
    const int64_t floor_bytes = PcaResidualEncoder::SideInfoBytes(partition.num_clusters);
    if (budget_bytes < floor_bytes)
      return RateTargetedResult(BudgetShortfall{budget_bytes, floor_bytes,
                                                "pca residual: budget " + std::to_string(budget_bytes) +
                                                    " bytes below the " + std::to_string(floor_bytes) +
                                                    " bytes its side information needs"});
    const PcaLayout layout{.predict_levels = predict_levels_, .adjacency = ctx.vertex_adjacency};
    ASSIGN_OR_RETURN(PcaResidualEncoder encoder,
                     consume ? PcaResidualEncoder::Create(std::move(candidate.residual), partition.cluster_of_vertex,
                                                          partition.num_clusters, layout)
                             : PcaResidualEncoder::Create(candidate.residual, partition.cluster_of_vertex,
                                                          partition.num_clusters, layout));
    PcaParams params;
    params.budget_bytes = budget_bytes;
    params.reconstruction = reconstruct;
    params.release = true;  // one Encode per encoder
    double squared_error = 0;
    if (measure_error) params.squared_error = &squared_error;
    RateTargetedCoding coding;
    ASSIGN_OR_RETURN(coding.encoding, encoder.Encode(params));
    if (measure_error) coding.squared_error = squared_error;
    return RateTargetedResult(std::move(coding));
  }

  bool predict_levels_;
};

class PcaResidualDecoder final : public ResidualDecoder {
 public:
  StatusOr<SignalBlock> Decode(std::span<const uint8_t> payload, const ResidualContext& ctx, const std::string& where,
                               const PartialDecode&) const override {
    if (!ctx.partition) return InternalError(where + ": pca needs the motion partition");
    return DecodePcaResidual(payload, ctx.num_frames - 1, 3 * ctx.num_vertices, ctx.partition->cluster_of_vertex,
                             ctx.partition->num_clusters, where, ctx.vertex_adjacency);
  }
};

}  // namespace

std::vector<ParamField<PcaOptions>> PcaCoderSpec::Params() {
  std::vector<ParamField<PcaOptions>> params = RateTargetParams<PcaOptions>();
  // Added after streams were written: left out of headers and descriptors
  // while it is `none`, so every earlier stream keeps its bytes.
  params.push_back(RecordedOnlyWhenSet(EnumParam<PcaOptions>(
      "prediction",
      "level arrays coded raw (none, the paper's layout) or as the residual of each array's cheapest predictor "
      "(levels: previous vertex or mesh neighbours / previous frames)",
      {{"none", 0}, {"levels", 1}}, &PcaOptions::prediction)));
  return params;
}

std::unique_ptr<ResidualEncoder> PcaCoderSpec::MakeEncoder(const Options& options) {
  return std::make_unique<PcaResidualCoder>(options);
}

std::unique_ptr<ResidualDecoder> PcaCoderSpec::MakeDecoder(const Options&) {
  return std::make_unique<PcaResidualDecoder>();
}

}  // namespace famc
