// The coder interface (STYLE.md lessons 2, 4-6; DESIGN.md §1, §5).
//
// A coder turns an Animation into a list of typed chunks and back. It never
// sees the container's framing (container.h), so every coder (none, dct,
// lift, ld, pca, lift-opt) plugs in without changing the stream format:
//
//   encoder:  Encode(animation)  -> EncoderOutput {chunks, reconstruction}
//   decoder:  Decode(parsed stream) -> Animation
//
// Closed-loop contract (DESIGN.md §4.5): `reconstruction` is exactly what
// Decode() returns for the serialized chunks, bit for bit. Tests check it for
// every coder.
//
// Options are typed structs (lesson 5). The text form of a coder, used only at
// the CLI/JSON boundary and in the stream header, is its descriptor
// (lesson 6): "none", or "lift:qCoord=8,qAT=12" listing EVERY parameter in
// table order. Parsing a descriptor back (registry.h) reproduces the coder.
//
// To add a coder: CONTRIBUTING.md. In short, a typed options struct with a
// Validate() for its cross-field rules, a parameter table (core/params.h:
// the single source of every range), an encode and a decode function, and
// one registry line (famc_coders.cc for a FAMC residual coder,
// baseline_coders.cc for a baseline).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/mesh/partition.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/stream_ids.h"
#include "codec/residual/residual_coder.h"

namespace famc {

// One timed stage of an encoder, in seconds of wall time.
struct StageTime {
  std::string name;
  double seconds = 0;
};

// What an encoder may be given besides the animation and its options.
struct EncodeInputs {
  // A motion partition to use instead of the coder's own segmentation
  // (`--partition FILE`), one cluster per vertex; nullptr = segment. Only
  // coders whose UsesPartition() is true accept one (others refuse it).
  const Partition* partition = nullptr;
  // Bytes of the container header the stream will have (container.h: magic,
  // version, sizes, coder name and parameters, CRC), set by Encode
  // (pipeline.h) before it calls the coder, so that rate-targeted coders
  // count every byte of the stream; 0 when a caller encodes on its own.
  size_t container_header_bytes = 0;
  // Whether the caller wants EncoderOutput::reconstruction. A caller that
  // only writes or decodes the stream (`famcbench encode`, the sweep) says
  // false: the FAMC coders then build none and keep no prediction or
  // reconstructed residual for it, which lowers the encoder's peak memory
  // by one to three copies of the animation; the bytes are the same. Other
  // coders may fill it anyway (Encode of pipeline.h drops it then).
  bool reconstruction = true;
  // The animation being encoded, when its owner gave it up (Encode of
  // pipeline.h with an rvalue): the coder may then change or free it once
  // it has read what it needs (the FAMC coders make it their motion
  // model's target instead of a copy). nullptr: the animation is the
  // caller's and stays as it is.
  Animation* consumable = nullptr;
};

// The decoded-size limit (docs/hostile_input.md, "Decoding limits"). A
// header's V, F and T are claims, and not every format pays for them in
// bytes: a stream of a few hundred bytes may declare V = 1, F = 2^28 and
// decode to that many positions where frames legitimately cost nothing
// (kg-pca without components, a static sequence under quant-zstd).
// Decode (pipeline.h) refuses a stream whose header declares more than
// max_vertex_frames vertex positions (V·F) or triangles (T) before any coder
// allocates anything; what a coder allocates after that is a small multiple
// of the declared size, or checked against the bytes present (STYLE.md
// lesson 19). One number, raised by `--max-vertex-frames` on the commands
// that decode a file; the sweep, which decodes its own streams, raises it to
// each sequence's own size (Admitting).
struct DecodeLimits {
  // 2^25 = 33.5 million positions (800 MB of decoded float64 coordinates):
  // 19 times the largest sequence here (Crane, 10002 x 175 = 1.75 million).
  static constexpr int64_t kDefaultMaxVertexFrames = int64_t{1} << 25;
  int64_t max_vertex_frames = kDefaultMaxVertexFrames;  // [1, kMaxStreamVertexFrames] (animation.h)

  // kInvalidArgument naming the field and its range.
  Status Validate() const;
  // OK when the header's V·F and T are at most max_vertex_frames, else
  // kInvalidArgument starting with `name` that gives the counts, the limit
  // and how to raise it.
  Status Check(const StreamHeader& header, const std::string& name) const;
  // The default, raised to admit `vertex_frames` (V·F) and `triangles` (at
  // most kMaxStreamVertexFrames): for a caller that decodes what it encoded.
  static DecodeLimits Admitting(int64_t vertex_frames, int64_t triangles);
};

// What Decode (pipeline.h) may be given besides the bytes.
struct DecodeInputs {
  // What a decoder may leave out (residual_coder.h PartialDecode): coders
  // without the scalability refuse any other value (kInvalidArgument naming
  // the option).
  PartialDecode partial;
  DecodeLimits limits;
};

// What an encoder produces: the chunks (any order the coder's decoder
// accepts) and the decoder-side reconstruction (F x V positions and the
// triangles, as Decode() will return them).
struct EncoderOutput {
  std::vector<Chunk> chunks;
  Animation reconstruction;  // empty when EncodeInputs::reconstruction is false
  // Wall time of the encoder's stages in the order they ran ("segmentation",
  // "affine", "weights", "residual", ...); a coder without stages leaves it
  // empty. The runner reports them next to the whole encode time.
  std::vector<StageTime> stages;
};

class Coder {
 public:
  virtual ~Coder() = default;

  virtual const std::string& name() const = 0;  // registry name, "none"
  virtual CoderId id() const = 0;               // frozen stream id
  virtual const std::string& summary() const = 0;
  virtual std::vector<ParamInfo> Params() const = 0;

  // Sets one parameter from its text form. Unknown key -> kInvalidArgument
  // naming the key and listing this coder's keys; a bad value names the
  // coder, the key, the value and the allowed values (ParseParamValue).
  virtual Status Set(std::string_view key, std::string_view value) = 0;
  // Every parameter, in table order, in canonical text form (but one
  // marked ParamInfo::recorded_only_when_set while it has its default).
  virtual std::vector<CoderParamValue> Values() const = 0;
  // Every parameter against its table entry (options changed in code may
  // break a range), then the options' own cross-field Validate().
  virtual Status Validate() const = 0;

  // Precondition for both: Validate() is OK. Encode also requires a valid
  // animation (Animation::Validate). Decode reads only `stream`'s header and
  // chunks and checks every chunk size against the header before allocating;
  // the header's own counts are its caller's to bound (Decode in pipeline.h
  // checks them against DecodeLimits first).
  // A given partition (inputs.partition) is refused with kInvalidArgument by
  // coders whose UsesPartition() is false.
  virtual StatusOr<EncoderOutput> Encode(const Animation& animation, const EncodeInputs& inputs = {}) const = 0;
  virtual StatusOr<Animation> Decode(const ParsedStream& stream, const PartialDecode& partial = {}) const = 0;

  virtual std::unique_ptr<Coder> Clone() const = 0;

  // Whether the coder has a motion partition that EncodeInputs may give.
  virtual bool UsesPartition() const = 0;

  // Settings that suit a short test clip (a few hundred vertices, a dozen
  // frames): what the conformance suite and the golden streams
  // (tests/conformance) encode with. Empty: the defaults suit it.
  virtual std::vector<CoderParamValue> TestSettings() const = 0;

  // Whether Set() takes keys beyond Params() (the external coder's user
  // parameters): a config then accepts any key for it.
  virtual bool AcceptsUserParams() const { return false; }
  // Whether the coder writes .famc streams through Encode()/Decode(); the
  // external coder does not (its stream is its own encoder's file, which the
  // sweep measures), so the stream suites (conformance, goldens, fuzzing)
  // leave it out (CoderRegistry::StreamCoderNames).
  virtual bool WritesStreams() const { return true; }
  // The curve name a config gives its points when it names no label: the
  // registry name, or the external coder's `name` parameter.
  virtual std::string DisplayName() const { return name(); }

  // "name" when the coder has no parameters, else "name:k1=v1,k2=v2,...".
  // In values, '%' and ',' are written %25 and %2C (only string values can
  // hold them), so a descriptor always splits at its commas.
  std::string Descriptor() const;
};

// Everything that defines a coder with options struct `Options`.
template <class Options>
struct CoderDefinition {
  std::string name;
  CoderId id = CoderId::kNone;
  std::string summary;
  std::vector<ParamField<Options>> params;     // in descriptor order
  bool uses_partition = false;                 // accepts EncodeInputs::partition
  std::vector<CoderParamValue> test_settings;  // Coder::TestSettings
  std::function<StatusOr<EncoderOutput>(const Animation&, const Options&, const EncodeInputs&)> encode;
  std::function<StatusOr<Animation>(const ParsedStream&, const Options&)> decode;
  // A partial decode (PartialDecode not default); empty: the coder has none.
  std::function<StatusOr<Animation>(const ParsedStream&, const Options&, const PartialDecode&)> decode_partial;
};

// A descriptor value's escaped form (Coder::Descriptor) and back; Unescape
// fails on a '%' that starts neither %25 nor %2C.
std::string EscapeDescriptorValue(std::string_view value);
StatusOr<std::string> UnescapeDescriptorValue(std::string_view value);

// Unknown-key error shared by every coder: lists the known keys.
Status UnknownParamError(const std::string& coder, std::string_view key, const std::vector<ParamInfo>& params);

// The Coder built from a CoderDefinition: holds typed options and maps the
// text boundary onto them through the parameter table.
template <class Options>
class TypedCoder final : public Coder {
 public:
  struct Shared {
    CoderDefinition<Options> def;
    ParamTable<Options> table;
  };
  explicit TypedCoder(std::shared_ptr<const Shared> shared) : shared_(std::move(shared)) {}

  const std::string& name() const override { return def().name; }
  CoderId id() const override { return def().id; }
  const std::string& summary() const override { return def().summary; }
  std::vector<ParamInfo> Params() const override { return shared_->table.Infos(); }

  Status Set(std::string_view key, std::string_view value) override {
    for (const auto& f : shared_->table.fields()) {
      if (key != f.info.key) continue;
      ASSIGN_OR_RETURN(const ParamValue v, ParseParamValue(def().name, f.info, value));
      f.set(options_, v);
      return Status::Ok();
    }
    return UnknownParamError(def().name, key, Params());
  }

  std::vector<CoderParamValue> Values() const override {
    std::vector<CoderParamValue> out;
    for (const auto& f : shared_->table.fields()) {
      const ParamValue v = f.get(options_);
      if (f.info.recorded_only_when_set && v == f.info.default_value) continue;
      out.push_back({f.info.key, FormatParamValue(f.info, v)});
    }
    return out;
  }

  Status Validate() const override {
    RETURN_IF_ERROR(shared_->table.Check(def().name, options_));
    return options_.Validate();
  }

  StatusOr<EncoderOutput> Encode(const Animation& animation, const EncodeInputs& inputs = {}) const override {
    if (inputs.partition && !def().uses_partition)
      return InvalidArgumentError("coder '" + def().name + "' has no motion partition to give");
    return def().encode(animation, options_, inputs);
  }
  bool UsesPartition() const override { return def().uses_partition; }
  std::vector<CoderParamValue> TestSettings() const override { return def().test_settings; }
  StatusOr<Animation> Decode(const ParsedStream& stream, const PartialDecode& partial = {}) const override {
    if (partial.is_default()) return def().decode(stream, options_);
    if (!def().decode_partial)
      return InvalidArgumentError("coder '" + def().name +
                                  "' has no spatial layers or B frames to leave out (--ld-layers and "
                                  "--ld-ip-only are for ld streams)");
    return def().decode_partial(stream, options_, partial);
  }
  std::unique_ptr<Coder> Clone() const override { return std::make_unique<TypedCoder>(*this); }

  const Options& options() const { return options_; }
  Options& mutable_options() { return options_; }

 private:
  const CoderDefinition<Options>& def() const { return shared_->def; }

  std::shared_ptr<const Shared> shared_;
  Options options_{};
};

// A default-configured coder from its definition.
template <class Options>
std::unique_ptr<Coder> MakeCoder(CoderDefinition<Options> def) {
  ParamTable<Options> table(def.params);
  return std::make_unique<TypedCoder<Options>>(std::make_shared<const typename TypedCoder<Options>::Shared>(
      typename TypedCoder<Options>::Shared{std::move(def), std::move(table)}));
}

}  // namespace famc
