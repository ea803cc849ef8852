// The registry entries of the `none` coder and the baselines
// (codec/baselines): one Make function each, listed in BaselineCoderFactories.
#include "codec/baselines/draco_decoder.h"
#include "codec/baselines/draco_encoder.h"
#include "codec/baselines/kg_pca_decoder.h"
#include "codec/baselines/kg_pca_encoder.h"
#include "codec/baselines/o3dgc_decoder.h"
#include "codec/baselines/o3dgc_encoder.h"
#include "codec/baselines/quant_zstd_decoder.h"
#include "codec/baselines/quant_zstd_encoder.h"
#include "codec/pipeline/baseline_adapter.h"
#include "codec/pipeline/builtin_coders.h"
#include "codec/pipeline/none_decoder.h"
#include "codec/pipeline/none_encoder.h"

namespace famc {
namespace {

std::unique_ptr<Coder> MakeNoneCoder() {
  CoderDefinition<NoneOptions> def;
  def.name = "none";
  def.id = CoderId::kNone;
  def.summary = "raw float32 positions of every frame (harness overhead, no loss but float32 rounding)";
  def.encode = [](const Animation& a, const NoneOptions& o, const EncodeInputs&) { return EncodeNone(a, o); };
  def.decode = &DecodeNone;
  return MakeCoder(std::move(def));
}

std::unique_ptr<Coder> MakeQuantZstdCoder() {
  CoderDefinition<QuantZstdOptions> def;
  def.name = "quant-zstd";
  def.id = CoderId::kQuantZstd;
  def.summary = "baseline: q-bit grid over the sequence's box, per-vertex temporal differences, zstd";
  def.params.push_back(IntParam<QuantZstdOptions>("q", "bits",
                                                  "grid bits per axis over the whole sequence's bounding box",
                                                  kQuantZstdMinBits, kQuantZstdMaxBits, &QuantZstdOptions::q));
  def.params.push_back(IntParam<QuantZstdOptions>("level", "zstd level", "ZSTD_compress level", kQuantZstdMinLevel,
                                                  kQuantZstdMaxLevel, &QuantZstdOptions::level));
  return MakeBaselineCoder(std::move(def), &EncodeQuantZstd, &DecodeQuantZstd);
}

std::unique_ptr<Coder> MakeDracoCoder() {
  CoderDefinition<DracoOptions> def;
  def.name = "draco";
  def.id = CoderId::kDraco;
  def.summary = "baseline: every frame a Draco point cloud (order-preserving sequential method)";
  def.params.push_back(IntParam<DracoOptions>("qp", "bits",
                                              "Draco position quantization over each frame's bounding cube",
                                              kDracoMinBits, kDracoMaxBits, &DracoOptions::qp));
  def.params.push_back(IntParam<DracoOptions>("cl", "level", "Draco compression level (speed = 10 - cl)",
                                              kDracoMinLevel, kDracoMaxLevel, &DracoOptions::cl));
  return MakeBaselineCoder(std::move(def), &EncodeDraco, &DecodeDraco);
}

std::unique_ptr<Coder> MakeKgPcaCoder() {
  CoderDefinition<KgPcaOptions> def;
  def.name = "kg-pca";
  def.id = CoderId::kKgPca;
  def.summary = "baseline: Karni & Gotsman 2004, PCA of frames 1..F-1 + closed-loop LPC of the coefficients";
  def.params.push_back(IntParam<KgPcaOptions>("q", "bits",
                                              "error budget of a q-bit grid over frame 0's diagonal (sets every step)",
                                              kKgPcaMinBits, kKgPcaMaxBits, &KgPcaOptions::q));
  def.params.push_back(IntParam<KgPcaOptions>("r", "components",
                                              "principal components kept (0: fewest whose truncation fits the budget)",
                                              0, kKgPcaMaxComponents, &KgPcaOptions::r));
  def.params.push_back(IntParam<KgPcaOptions>("order", "taps", "LPC order of the coefficient series (0: no prediction)",
                                              0, kKgPcaMaxOrder, &KgPcaOptions::order));
  return MakeBaselineCoder(std::move(def), &EncodeKgPca, &DecodeKgPca);
}

std::unique_ptr<Coder> MakeO3dgcCoder() {
  CoderDefinition<O3dgcOptions> def;
  def.name = "o3dgc";
  def.id = CoderId::kO3dgc;
  def.summary =
      "baseline: Open3DGC dynamic vectors: q-bit grid, integer 5/3 lifting along time, "
      "adaptive arithmetic coding with an Exp-Golomb escape";
  def.params.push_back(IntParam<O3dgcOptions>("q", "bits", "grid bits per axis over the whole sequence's bounding box",
                                              kO3dgcMinBits, kO3dgcMaxBits, &O3dgcOptions::q));
  def.params.push_back(IntParam<O3dgcOptions>("levels", "levels", "5/3 lifting levels along time (0: down to length 1)",
                                              0, kO3dgcMaxLevels, &O3dgcOptions::levels));
  def.params.push_back(IntParam<O3dgcOptions>("escape", "bins", "unary prefix bins before the Exp-Golomb escape",
                                              kO3dgcMinEscape, kO3dgcMaxEscape, &O3dgcOptions::escape));
  return MakeBaselineCoder(std::move(def), &EncodeO3dgc, &DecodeO3dgc);
}

}  // namespace

std::vector<CoderFactory> NoneCoderFactories() { return {&MakeNoneCoder}; }

std::vector<CoderFactory> BaselineCoderFactories() {
  return {&MakeQuantZstdCoder, &MakeDracoCoder, &MakeKgPcaCoder, &MakeO3dgcCoder};
}

}  // namespace famc
