#include "codec/pipeline/registry.h"

#include <cstdlib>

#include "codec/baselines/draco_decoder.h"
#include "codec/baselines/draco_encoder.h"
#include "codec/baselines/kg_pca_decoder.h"
#include "codec/baselines/kg_pca_encoder.h"
#include "codec/baselines/o3dgc_decoder.h"
#include "codec/baselines/o3dgc_encoder.h"
#include "codec/baselines/quant_zstd_decoder.h"
#include "codec/baselines/quant_zstd_encoder.h"
#include "codec/pipeline/famc_decoder.h"
#include "codec/pipeline/famc_encoder.h"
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

// The parameters both FAMC coders share, after their residual parameter.
void AddFamcMotionParams(std::vector<ParamField<FamcOptions>>* p) {
  p->push_back({"qAT", "bits", "control-point trajectory DCT quantization (0: matched to the residual step)", 0, 24,
                &FamcOptions::qAT});
  p->push_back({"clusters", "count", "target cluster count K (0: stop by globalRMSE)", 0, 1000000,
                &FamcOptions::clusters});
  p->push_back({"globalRMSE", "fraction of diag0", "segmentation RMSE threshold when clusters=0", 1e-9,
                0.999999, &FamcOptions::globalRMSE});
  p->push_back({"ratioWeights", "ratio", "skinning-weight pruning ratio", 0, 1, &FamcOptions::ratioWeights});
  p->push_back({"qWeights", "bits", "skinning-weight quantization (0: matched to the residual step)", 0, 31, &FamcOptions::qWeights});
  p->push_back({"qFrame0", "bits", "frame-0 quantization per coordinate", 4, 24, &FamcOptions::qFrame0});
  p->push_back({"qGlobal", "bits", "global-motion DCT quantization", 4, 24, &FamcOptions::qGlobal});
}

std::unique_ptr<Coder> MakeLiftCoder() {
  CoderDefinition<FamcOptions> def;
  def.name = "lift";
  def.id = CoderId::kLift;
  def.summary = "FAMC Lift: skinning motion model + residuals quantized to qCoord bits, integer (4,2) lifting";
  def.params.push_back({"qCoord", "bits", "residual quantization per component range", 1, 24, &FamcOptions::qCoord});
  AddFamcMotionParams(&def.params);
  def.uses_partition = true;
  def.encode = [](const Animation& a, const FamcOptions& o, const EncodeInputs& in) {
    return EncodeFamc(a, o, FamcResidualMode::kLift, in);
  };
  def.decode = [](const ParsedStream& s, const FamcOptions&) { return DecodeFamc(s, FamcResidualMode::kLift); };
  return MakeCoder(std::move(def));
}

std::unique_ptr<Coder> MakeDctCoder() {
  CoderDefinition<FamcOptions> def;
  def.name = "dct";
  def.id = CoderId::kDct;
  def.summary = "FAMC DCT: skinning motion model + orthonormal temporal DCT of the residuals at qDCT bits";
  def.params.push_back({"qDCT", "bits", "DCT coefficient quantization per component", 1, 24, &FamcOptions::qDCT});
  AddFamcMotionParams(&def.params);
  def.uses_partition = true;
  def.encode = [](const Animation& a, const FamcOptions& o, const EncodeInputs& in) {
    return EncodeFamc(a, o, FamcResidualMode::kDct, in);
  };
  def.decode = [](const ParsedStream& s, const FamcOptions&) { return DecodeFamc(s, FamcResidualMode::kDct); };
  return MakeCoder(std::move(def));
}

// The rate target of pca and lift-opt (famc_shared.h TargetBytes).
void AddRateTargetParams(std::vector<ParamField<FamcOptions>>* p) {
  p->push_back({"target_kbps", "kbps", "rate target without frame 0 at 25 fps, 1024-bit kilobits (0: use target_bpvf)",
                0, 1e9, &FamcOptions::target_kbps});
  p->push_back({"target_bpvf", "bpvf", "rate target without frame 0 (0 and target_kbps 0: 2 bpvf)", 0, 1e4,
                &FamcOptions::target_bpvf});
}

// The two rate-targeted FAMC coders of the paper (§3.1, §3.2).
std::unique_ptr<Coder> MakeRateTargetedCoder(const char* name, CoderId id, const char* summary,
                                             FamcResidualMode mode) {
  CoderDefinition<FamcOptions> def;
  def.name = name;
  def.id = id;
  def.summary = summary;
  AddRateTargetParams(&def.params);
  if (mode == FamcResidualMode::kLiftOpt)
    def.params.push_back({"allocate", "0/1", "1: model-based step per subband, 0: one common step (ablation)", 0, 1,
                          &FamcOptions::allocate});
  AddFamcMotionParams(&def.params);
  def.uses_partition = true;
  def.encode = [mode](const Animation& a, const FamcOptions& o, const EncodeInputs& in) {
    return EncodeFamc(a, o, mode, in);
  };
  def.decode = [mode](const ParsedStream& s, const FamcOptions&) { return DecodeFamc(s, mode); };
  return MakeCoder(std::move(def));
}

std::unique_ptr<Coder> MakePcaCoder() {
  return MakeRateTargetedCoder("pca", CoderId::kPca,
                               "PCA-FAMC (paper §3.1): skinning motion model + per-cluster PCA of the residuals, "
                               "RD-optimised to a rate target",
                               FamcResidualMode::kPca);
}

std::unique_ptr<Coder> MakeLiftOptCoder() {
  return MakeRateTargetedCoder("lift-opt", CoderId::kLiftOpt,
                               "optimized lifting (paper §3.2): skinning motion model + real (4,2) lifting, "
                               "model-based step per subband for a rate target",
                               FamcResidualMode::kLiftOpt);
}

std::unique_ptr<Coder> MakeLdCoder() {
  CoderDefinition<FamcOptions> def;
  def.name = "ld";
  def.id = CoderId::kLd;
  def.summary =
      "FAMC LD: skinning motion model + layered decomposition of the residuals (spatial layers, I/P/B "
      "frames, delta/linear/rotation-invariant prediction); skinning=0 codes x_t - frame 0 without motion model";
  def.params.push_back({"qLD", "bits", "residual quantization bin: component range / 2^qLD", 1, 24, &FamcOptions::qLD});
  def.params.push_back({"ldLayers", "layers", "spatial layers, base included", 1, 16, &FamcOptions::ldLayers});
  def.params.push_back({"ldP", "frames", "distance between I/P frames (1: all P)", 1, 65536, &FamcOptions::ldP});
  def.params.push_back({"ldB", "levels", "hierarchical B levels between P frames (ldP <= 2^ldB)", 0, 16,
                        &FamcOptions::ldB});
  def.params.push_back({"ldPred", "0/1/2", "predictor: 0 delta, 1 linear, 2 rotation-invariant", 0, 2,
                        &FamcOptions::ldPred});
  def.params.push_back({"skinning", "0/1", "1: on the skinning residuals, 0: no motion model (x_t - frame 0)", 0, 1,
                        &FamcOptions::skinning});
  AddFamcMotionParams(&def.params);
  def.uses_partition = true;
  def.encode = [](const Animation& a, const FamcOptions& o, const EncodeInputs& in) {
    if (in.partition && o.skinning == 0)
      return StatusOr<EncoderOutput>(InvalidArgumentError("coder 'ld' with skinning=0 has no motion partition to give"));
    return EncodeFamc(a, o, FamcResidualMode::kLd, in);
  };
  def.decode = [](const ParsedStream& s, const FamcOptions& o) { return DecodeFamc(s, FamcResidualMode::kLd, o); };
  def.decode_partial = [](const ParsedStream& s, const FamcOptions& o, const DecodeInputs& in) {
    return DecodeFamc(s, FamcResidualMode::kLd, o, in);
  };
  return MakeCoder(std::move(def));
}

// The baselines (codec/baselines) hand over plain payloads (baseline_stream.h)
// so that famc_baselines needs no famc_pipeline; these two functions are where
// they meet the container's chunks.
StatusOr<EncoderOutput> BaselineOutput(StatusOr<BaselineEncoded> encoded) {
  if (!encoded.ok()) return encoded.status();
  EncoderOutput out;
  out.chunks.push_back({ChunkType::kConnectivity, std::move(encoded->connectivity)});
  out.chunks.push_back({ChunkType::kFrame0, std::move(encoded->frame0)});
  if (encoded->reconstruction.num_frames() > 1)
    out.chunks.push_back({ChunkType::kResidual, std::move(encoded->residual)});
  out.reconstruction = std::move(encoded->reconstruction);
  return out;
}

StatusOr<BaselineChunks> BaselineInput(const ParsedStream& stream) {
  static constexpr ChunkType kAllowed[] = {ChunkType::kConnectivity, ChunkType::kFrame0,
                                           ChunkType::kResidual};
  RETURN_IF_ERROR(CheckChunkTypes(stream, kAllowed));
  const StreamHeader& h = stream.header;
  ASSIGN_OR_RETURN(const ParsedChunk* conn, FindChunk(stream, ChunkType::kConnectivity, true));
  ASSIGN_OR_RETURN(const ParsedChunk* frame0, FindChunk(stream, ChunkType::kFrame0, true));
  ASSIGN_OR_RETURN(const ParsedChunk* res, FindChunk(stream, ChunkType::kResidual, h.num_frames > 1));
  if (h.num_frames == 1 && res)
    return CorruptStreamError(stream.Where(*res) + ": unexpected for a 1-frame stream");
  BaselineChunks c;
  c.num_vertices = h.num_vertices;
  c.num_frames = h.num_frames;
  c.num_triangles = h.num_triangles;
  c.fps = h.fps;
  c.connectivity = conn->payload;
  c.where_connectivity = stream.Where(*conn);
  c.frame0 = frame0->payload;
  c.where_frame0 = stream.Where(*frame0);
  if (res) {
    c.residual = res->payload;
    c.where_residual = stream.Where(*res);
  }
  return c;
}

// A baseline coder from its definition and its plain-type encode/decode.
template <class Options>
std::unique_ptr<Coder> MakeBaselineCoder(
    CoderDefinition<Options> def,
    StatusOr<BaselineEncoded> (*encode)(const Animation&, const Options&),
    StatusOr<Animation> (*decode)(const BaselineChunks&, const Options&)) {
  def.encode = [encode](const Animation& a, const Options& o, const EncodeInputs&) {
    return BaselineOutput(encode(a, o));
  };
  def.decode = [decode](const ParsedStream& s, const Options& o) -> StatusOr<Animation> {
    ASSIGN_OR_RETURN(const BaselineChunks c, BaselineInput(s));
    return decode(c, o);
  };
  return MakeCoder(std::move(def));
}

std::unique_ptr<Coder> MakeQuantZstdCoder() {
  CoderDefinition<QuantZstdOptions> def;
  def.name = "quant-zstd";
  def.id = CoderId::kQuantZstd;
  def.summary = "baseline: q-bit grid over the sequence's box, per-vertex temporal differences, zstd";
  def.params.push_back({"q", "bits", "grid bits per axis over the whole sequence's bounding box",
                        kQuantZstdMinBits, kQuantZstdMaxBits, &QuantZstdOptions::q});
  def.params.push_back({"level", "zstd level", "ZSTD_compress level", kQuantZstdMinLevel,
                        kQuantZstdMaxLevel, &QuantZstdOptions::level});
  return MakeBaselineCoder(std::move(def), &EncodeQuantZstd, &DecodeQuantZstd);
}

std::unique_ptr<Coder> MakeDracoCoder() {
  CoderDefinition<DracoOptions> def;
  def.name = "draco";
  def.id = CoderId::kDraco;
  def.summary = "baseline: every frame a Draco point cloud (order-preserving sequential method)";
  def.params.push_back({"qp", "bits", "Draco position quantization over each frame's bounding cube",
                        kDracoMinBits, kDracoMaxBits, &DracoOptions::qp});
  def.params.push_back({"cl", "level", "Draco compression level (speed = 10 - cl)", kDracoMinLevel,
                        kDracoMaxLevel, &DracoOptions::cl});
  return MakeBaselineCoder(std::move(def), &EncodeDraco, &DecodeDraco);
}

std::unique_ptr<Coder> MakeKgPcaCoder() {
  CoderDefinition<KgPcaOptions> def;
  def.name = "kg-pca";
  def.id = CoderId::kKgPca;
  def.summary = "baseline: Karni & Gotsman 2004, PCA of frames 1..F-1 + closed-loop LPC of the coefficients";
  def.params.push_back({"q", "bits", "error budget of a q-bit grid over frame 0's diagonal (sets every step)",
                        kKgPcaMinBits, kKgPcaMaxBits, &KgPcaOptions::q});
  def.params.push_back({"r", "components", "principal components kept (0: fewest whose truncation fits the budget)",
                        0, kKgPcaMaxComponents, &KgPcaOptions::r});
  def.params.push_back({"order", "taps", "LPC order of the coefficient series (0: no prediction)", 0,
                        kKgPcaMaxOrder, &KgPcaOptions::order});
  return MakeBaselineCoder(std::move(def), &EncodeKgPca, &DecodeKgPca);
}

std::unique_ptr<Coder> MakeO3dgcCoder() {
  CoderDefinition<O3dgcOptions> def;
  def.name = "o3dgc";
  def.id = CoderId::kO3dgc;
  def.summary = "baseline: Open3DGC dynamic vectors: q-bit grid, integer 5/3 lifting along time, "
                "adaptive arithmetic coding with an Exp-Golomb escape";
  def.params.push_back({"q", "bits", "grid bits per axis over the whole sequence's bounding box",
                        kO3dgcMinBits, kO3dgcMaxBits, &O3dgcOptions::q});
  def.params.push_back({"levels", "levels", "5/3 lifting levels along time (0: down to length 1)", 0,
                        kO3dgcMaxLevels, &O3dgcOptions::levels});
  def.params.push_back({"escape", "bins", "unary prefix bins before the Exp-Golomb escape",
                        kO3dgcMinEscape, kO3dgcMaxEscape, &O3dgcOptions::escape});
  return MakeBaselineCoder(std::move(def), &EncodeO3dgc, &DecodeO3dgc);
}

CoderRegistry MakeBuiltin() {
  CoderRegistry r;
  // Built-in registrations cannot collide; a failure here is a programming error.
  for (CoderFactory f : {CoderFactory(&MakeNoneCoder), CoderFactory(&MakeDctCoder),
                         CoderFactory(&MakeLiftCoder), CoderFactory(&MakePcaCoder),
                         CoderFactory(&MakeLiftOptCoder), CoderFactory(&MakeLdCoder),
                         CoderFactory(&MakeQuantZstdCoder), CoderFactory(&MakeDracoCoder),
                         CoderFactory(&MakeKgPcaCoder), CoderFactory(&MakeO3dgcCoder)}) {
    Status s = r.Register(std::move(f));
    if (!s.ok()) std::abort();
  }
  return r;
}

}  // namespace

const CoderRegistry& CoderRegistry::Builtin() {
  static const CoderRegistry registry = MakeBuiltin();
  return registry;
}

Status CoderRegistry::Register(CoderFactory factory) {
  std::unique_ptr<Coder> probe = factory();
  if (!probe) return InvalidArgumentError("coder registry: factory returned no coder");
  for (const Entry& e : entries_) {
    if (e.name == probe->name())
      return InvalidArgumentError("coder registry: name '" + e.name + "' registered twice");
    if (e.id == probe->id())
      return InvalidArgumentError("coder registry: coder id " +
                                  std::to_string(static_cast<int>(e.id)) + " of '" +
                                  probe->name() + "' already used by '" + e.name + "'");
  }
  entries_.push_back({probe->name(), probe->id(), std::move(factory)});
  return Status::Ok();
}

std::vector<std::string> CoderRegistry::Names() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_) names.push_back(e.name);
  return names;
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::Create(std::string_view name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.factory();
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  return InvalidArgumentError("unknown coder '" + std::string(name) + "' (known coders: " +
                              known + ")");
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::Create(
    std::string_view name, const std::vector<CoderParamValue>& settings) const {
  ASSIGN_OR_RETURN(std::unique_ptr<Coder> coder, Create(name));
  for (const CoderParamValue& s : settings) RETURN_IF_ERROR(coder->Set(s.key, s.value));
  RETURN_IF_ERROR(coder->Validate());
  return coder;
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::CreateById(CoderId id) const {
  for (const Entry& e : entries_)
    if (e.id == id) return e.factory();
  return CorruptStreamError("coder id " + std::to_string(static_cast<int>(id)) +
                            " is reserved but not built in this version");
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::FromDescriptor(std::string_view descriptor) const {
  const size_t colon = descriptor.find(':');
  const std::string_view name = descriptor.substr(0, colon);
  std::vector<CoderParamValue> settings;
  if (colon != std::string_view::npos) {
    std::string_view rest = descriptor.substr(colon + 1);
    while (true) {
      const size_t comma = rest.find(',');
      auto kv = ParseKeyValue(rest.substr(0, comma));
      if (!kv.ok()) return kv.status().WithPrefix("coder descriptor '" + std::string(descriptor) + "'");
      settings.push_back(std::move(kv).value());
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  return Create(name, settings);
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::FromStreamHeader(const ParsedStream& stream) const {
  const StreamHeader& h = stream.header;
  auto coder = CreateById(h.coder_id);
  if (!coder.ok()) return CorruptStreamError(stream.name + ": header: " + coder.status().message());
  if ((*coder)->name() != h.coder_name)
    return CorruptStreamError(stream.name + ": header: coder id " +
                              std::to_string(static_cast<int>(h.coder_id)) + " is '" +
                              (*coder)->name() + "' but the recorded name is '" + h.coder_name + "'");
  for (const CoderParamValue& p : h.coder_params) {
    const Status s = (*coder)->Set(p.key, p.value);
    if (!s.ok()) return CorruptStreamError(stream.name + ": header: " + s.message());
  }
  const Status s = (*coder)->Validate();
  if (!s.ok()) return CorruptStreamError(stream.name + ": header: " + s.message());
  return std::move(coder).value();
}

StatusOr<CoderParamValue> ParseKeyValue(std::string_view text) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return InvalidArgumentError("setting '" + std::string(text) + "' is not of the form key=value");
  return CoderParamValue{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

}  // namespace famc
