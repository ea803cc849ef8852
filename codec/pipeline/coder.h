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
// To add a coder: define `struct XOptions { ...; Status Validate() const; }`,
// a parameter table (ParamField list), an encode and a decode function, and
// register `MakeCoder(CoderDefinition<XOptions>{...})` in registry.cc.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/pipeline/container.h"
#include "codec/segmentation/motion_segmentation.h"
#include "codec/pipeline/stream_ids.h"

namespace famc {

// Description of one coder parameter (for --help, tables and errors).
struct ParamInfo {
  std::string key;             // as typed after --set, e.g. "qCoord"
  std::string unit;            // e.g. "bits", "kbps", "frames"
  std::string help;            // one line
  bool integer = false;        // integer-valued (parsed without a fraction)
  double default_value = 0;    // the Options struct's in-class default
  double min_value = 0;        // allowed range, inclusive
  double max_value = 0;
};

// Binds a parameter key to a field of a coder's Options struct. The default
// is read from `Options{}`, so it is stated once, in the struct.
template <class Options>
struct ParamField {
  const char* key;
  const char* unit;
  const char* help;
  double min_value;  // inclusive
  double max_value;  // inclusive
  std::variant<int Options::*, double Options::*> member;
};

// Parses `text` as the value of parameter `info` (integer syntax for integer
// parameters; finite; inside [min_value, max_value]). Errors name the coder,
// the key, the value and the allowed range.
StatusOr<double> ParseParamValue(const std::string& coder, const ParamInfo& info,
                                 std::string_view text);
// Canonical text of a value: integers without a fraction, doubles in the
// shortest form that parses back to the same double.
std::string FormatParamValue(double value, bool integer);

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
};

// What a decoder may leave out (scalable streams; DESIGN.md §5 `ld`). The
// default decodes everything; coders without the scalability refuse any
// other value (kInvalidArgument naming the option).
struct DecodeInputs {
  int ld_layers = -1;       // decode only the first n spatial layers (base = 1), n >= 1; -1 all
  bool ld_ip_only = false;  // decode only the I/P frames; B frames interpolated in time
  bool is_default() const { return ld_layers == -1 && !ld_ip_only; }
};

// What an encoder produces: the chunks (any order the coder's decoder
// accepts) and the decoder-side reconstruction (F x V positions and the
// triangles, as Decode() will return them).
struct EncoderOutput {
  std::vector<Chunk> chunks;
  Animation reconstruction;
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
  // naming the key and listing this coder's keys; a bad value names the key,
  // the value and the allowed range. Cross-field checks are in Validate().
  virtual Status Set(std::string_view key, std::string_view value) = 0;
  // Every parameter, in table order, in canonical text form.
  virtual std::vector<CoderParamValue> Values() const = 0;
  // The options' own Validate() (names the bad field and its range).
  virtual Status Validate() const = 0;

  // Precondition for both: Validate() is OK. Encode also requires a valid
  // animation (Animation::Validate). Decode reads only `stream`'s header and
  // chunks and checks every chunk size against the header before allocating.
  // A given partition (inputs.partition) is refused with kInvalidArgument by
  // coders whose UsesPartition() is false.
  virtual StatusOr<EncoderOutput> Encode(const Animation& animation,
                                         const EncodeInputs& inputs = {}) const = 0;
  virtual StatusOr<Animation> Decode(const ParsedStream& stream, const DecodeInputs& inputs = {}) const = 0;

  virtual std::unique_ptr<Coder> Clone() const = 0;

  // Whether the coder has a motion partition that EncodeInputs may give.
  virtual bool UsesPartition() const = 0;

  // "name" when the coder has no parameters, else "name:k1=v1,k2=v2,...".
  std::string Descriptor() const;
};

// Everything that defines a coder with options struct `Options`.
template <class Options>
struct CoderDefinition {
  std::string name;
  CoderId id = CoderId::kNone;
  std::string summary;
  std::vector<ParamField<Options>> params;
  bool uses_partition = false;  // accepts EncodeInputs::partition
  std::function<StatusOr<EncoderOutput>(const Animation&, const Options&, const EncodeInputs&)> encode;
  std::function<StatusOr<Animation>(const ParsedStream&, const Options&)> decode;
  // A partial decode (DecodeInputs not default); empty: the coder has none.
  std::function<StatusOr<Animation>(const ParsedStream&, const Options&, const DecodeInputs&)> decode_partial;
};

// Unknown-key error shared by every coder: lists the known keys.
Status UnknownParamError(const std::string& coder, std::string_view key,
                         const std::vector<ParamInfo>& params);

// The Coder built from a CoderDefinition: holds typed options and maps the
// text boundary onto them through the parameter table.
template <class Options>
class TypedCoder final : public Coder {
 public:
  explicit TypedCoder(std::shared_ptr<const CoderDefinition<Options>> def) : def_(std::move(def)) {}

  const std::string& name() const override { return def_->name; }
  CoderId id() const override { return def_->id; }
  const std::string& summary() const override { return def_->summary; }

  std::vector<ParamInfo> Params() const override {
    std::vector<ParamInfo> out;
    for (const auto& f : def_->params) out.push_back(Info(f, Defaults()));
    return out;
  }

  Status Set(std::string_view key, std::string_view value) override {
    for (const auto& f : def_->params) {
      if (key != f.key) continue;
      ASSIGN_OR_RETURN(const double v, ParseParamValue(def_->name, Info(f, Defaults()), value));
      if constexpr (!std::is_empty_v<Options>) {
        if (auto p = std::get_if<int Options::*>(&f.member)) options_.*(*p) = static_cast<int>(v);
        else options_.*std::get<double Options::*>(f.member) = v;
      }
      return Status::Ok();
    }
    return UnknownParamError(def_->name, key, Params());
  }

  std::vector<CoderParamValue> Values() const override {
    std::vector<CoderParamValue> out;
    for (const auto& f : def_->params) {
      const bool integer = std::holds_alternative<int Options::*>(f.member);
      out.push_back({f.key, FormatParamValue(Get(f, options_), integer)});
    }
    return out;
  }

  Status Validate() const override { return options_.Validate(); }

  StatusOr<EncoderOutput> Encode(const Animation& animation,
                                 const EncodeInputs& inputs = {}) const override {
    if (inputs.partition && !def_->uses_partition)
      return InvalidArgumentError("coder '" + def_->name + "' has no motion partition to give");
    return def_->encode(animation, options_, inputs);
  }
  bool UsesPartition() const override { return def_->uses_partition; }
  StatusOr<Animation> Decode(const ParsedStream& stream, const DecodeInputs& inputs = {}) const override {
    if (inputs.is_default()) return def_->decode(stream, options_);
    if (!def_->decode_partial)
      return InvalidArgumentError("coder '" + def_->name +
                                  "' has no spatial layers or B frames to leave out (--ld-layers and "
                                  "--ld-ip-only are for ld streams)");
    return def_->decode_partial(stream, options_, inputs);
  }
  std::unique_ptr<Coder> Clone() const override { return std::make_unique<TypedCoder>(*this); }

  const Options& options() const { return options_; }
  Options& mutable_options() { return options_; }

 private:
  // Static storage: GCC cannot then mistake the defaults for uninitialized
  // memory when it inlines Get() for an options struct without double fields.
  static const Options& Defaults() {
    static const Options defaults{};
    return defaults;
  }
  static double Get(const ParamField<Options>& f, const Options& o) {
    // An options struct without fields has an empty table: nothing to read
    // (and GCC's -Warray-bounds would flag the dead member access).
    if constexpr (std::is_empty_v<Options>) {
      return 0;
    } else {
      if (auto p = std::get_if<int Options::*>(&f.member)) return o.*(*p);
      return o.*std::get<double Options::*>(f.member);
    }
  }
  static ParamInfo Info(const ParamField<Options>& f, const Options& defaults) {
    return ParamInfo{f.key, f.unit, f.help, std::holds_alternative<int Options::*>(f.member),
                     Get(f, defaults), f.min_value, f.max_value};
  }

  std::shared_ptr<const CoderDefinition<Options>> def_;
  Options options_{};
};

// A default-configured coder from its definition.
template <class Options>
std::unique_ptr<Coder> MakeCoder(CoderDefinition<Options> def) {
  return std::make_unique<TypedCoder<Options>>(
      std::make_shared<const CoderDefinition<Options>>(std::move(def)));
}

}  // namespace famc
