// Parameter tables: the one place a coder states its parameters (STYLE.md
// lessons 5 and 6).
//
// A coder keeps its options in a typed struct. Its table binds every key a
// user may type (`--set key=value`, a config's `params`) to a field of that
// struct, with the field's kind, unit, help line and allowed values. The
// table is the single source of the ranges: parsing a value, validating an
// options struct filled in code, --help, configs and error messages all
// read it; an options struct's own Validate() keeps only the rules that
// relate several fields.
//
// Kinds and their text forms (canonical form first; every listed form parses):
//   integer   "12"                      within [min, max], or the sentinel
//   real      shortest round-trip text  finite, within [min, max], or the sentinel
//   boolean   "0" / "1"; "false" / "true"
//   enum      the numeric code, "1"; the name, "linear"
//   string    the text itself, without control characters (a descriptor
//             escapes its '%' and ',' as %25 and %2C: coder.h Descriptor)
// Booleans and enumerations keep their numeric canonical form because a
// descriptor is written into every stream header: "ldPred=1" in a stream
// written by an earlier build must keep its bytes and still parse.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// One parameter setting in text form ("qCoord", "8"): what users type and
// what a stream header records (canonical form).
struct CoderParamValue {
  std::string key;
  std::string value;
  bool operator==(const CoderParamValue&) const = default;
};

enum class ParamKind { kInteger, kReal, kBoolean, kEnum, kString };

// One named value of an enumeration parameter.
struct EnumName {
  std::string name;  // "linear"
  int code = 0;      // 1
};

// A parameter's value: `number` for every kind but kString (booleans 0/1,
// enumerations their code), `text` for kString.
struct ParamValue {
  double number = 0;
  std::string text;
  bool operator==(const ParamValue&) const = default;
};

// Description of one parameter (for --help, configs and errors).
struct ParamInfo {
  std::string key;   // as typed after --set, e.g. "qCoord"
  std::string unit;  // e.g. "bits", "kbps", "frames"; empty for booleans and strings
  std::string help;  // one line
  ParamKind kind = ParamKind::kInteger;
  ParamValue default_value;  // the options struct's in-class default
  double min_value = 0;      // kInteger, kReal: allowed range, inclusive
  double max_value = 0;
  // kInteger, kReal: a value outside [min, max] that is allowed too, with
  // its meaning ("matched", "none"); e.g. qAT = 0 or [4, 24].
  std::optional<double> sentinel;
  std::string sentinel_meaning;
  std::vector<EnumName> enum_names;  // kEnum: every allowed value
  // A parameter added after streams and results were written with the
  // coder: Coder::Values() (the stream header, the descriptor) leaves it out
  // while it has its default, so every earlier setting keeps its bytes and
  // its descriptor; a stream without it decodes with the default.
  bool recorded_only_when_set = false;

  bool numeric() const { return kind != ParamKind::kString; }
  bool integer() const { return kind != ParamKind::kReal && kind != ParamKind::kString; }
  // "[4, 24] bits or 0 (matched)", "0/1", "delta (0), linear (1), ..."
  std::string AllowedText() const;
};

// Parses `text` as a value of `info` and checks it against the allowed
// values. Errors (kInvalidArgument) name the coder, the key, the value and
// the allowed values.
StatusOr<ParamValue> ParseParamValue(const std::string& coder, const ParamInfo& info, std::string_view text);
// Checks a value already in typed form (an options struct filled in code).
Status CheckParamValue(const std::string& coder, const ParamInfo& info, const ParamValue& value);
// The canonical text of a value of `info` (the header comment).
std::string FormatParamValue(const ParamInfo& info, const ParamValue& value);
// Canonical text of a number: integers without a fraction, doubles in the
// shortest form that parses back to the same double.
std::string FormatParamValue(double value, bool integer);

// Binds a parameter to a field of options struct `Options` (a field of a
// base class of Options works too, see Rebase).
template <class Options>
struct ParamField {
  ParamInfo info;  // default_value is filled from Options{} by ParamTable
  std::function<ParamValue(const Options&)> get;
  std::function<void(Options&, const ParamValue&)> set;
};

// Builders, one per kind. `member` may point into Options or one of its bases.
template <class Options, class Owner>
ParamField<Options> IntParam(std::string key, std::string unit, std::string help, int min_value, int max_value,
                             int Owner::*member) {
  ParamField<Options> f;
  f.info = {std::move(key),    std::move(unit),  std::move(help), ParamKind::kInteger, {},
            double(min_value), double(max_value)};
  f.get = [member](const Options& o) { return ParamValue{double(o.*member), {}}; };
  f.set = [member](Options& o, const ParamValue& v) { o.*member = static_cast<int>(v.number); };
  return f;
}
template <class Options, class Owner>
ParamField<Options> RealParam(std::string key, std::string unit, std::string help, double min_value, double max_value,
                              double Owner::*member) {
  ParamField<Options> f;
  f.info = {std::move(key), std::move(unit), std::move(help), ParamKind::kReal, {}, min_value, max_value};
  f.get = [member](const Options& o) { return ParamValue{o.*member, {}}; };
  f.set = [member](Options& o, const ParamValue& v) { o.*member = v.number; };
  return f;
}
template <class Options, class Owner>
ParamField<Options> BoolParam(std::string key, std::string help, bool Owner::*member) {
  ParamField<Options> f;
  f.info = {std::move(key), "", std::move(help), ParamKind::kBoolean, {}, 0, 1};
  f.get = [member](const Options& o) { return ParamValue{o.*member ? 1.0 : 0.0, {}}; };
  f.set = [member](Options& o, const ParamValue& v) { o.*member = v.number != 0; };
  return f;
}
// Enum: an enum class field; `names` lists every value with its code.
template <class Options, class Owner, class E>
ParamField<Options> EnumParam(std::string key, std::string help, std::vector<EnumName> names, E Owner::*member) {
  ParamField<Options> f;
  f.info = {std::move(key), "", std::move(help), ParamKind::kEnum, {}, 0, 0};
  f.info.enum_names = std::move(names);
  f.get = [member](const Options& o) { return ParamValue{double(static_cast<int>(o.*member)), {}}; };
  f.set = [member](Options& o, const ParamValue& v) { o.*member = static_cast<E>(static_cast<int>(v.number)); };
  return f;
}
template <class Options, class Owner>
ParamField<Options> StringParam(std::string key, std::string help, std::string Owner::*member) {
  ParamField<Options> f;
  f.info = {std::move(key), "", std::move(help), ParamKind::kString, {}, 0, 0};
  f.get = [member](const Options& o) { return ParamValue{0, o.*member}; };
  f.set = [member](Options& o, const ParamValue& v) { o.*member = v.text; };
  return f;
}

// Marks a field ParamInfo::recorded_only_when_set.
template <class Options>
ParamField<Options> RecordedOnlyWhenSet(ParamField<Options> f) {
  f.info.recorded_only_when_set = true;
  return f;
}

// Adds a sentinel (a value outside the range with a meaning) to a numeric field.
template <class Options>
ParamField<Options> WithSentinel(ParamField<Options> f, double value, std::string meaning) {
  f.info.sentinel = value;
  f.info.sentinel_meaning = std::move(meaning);
  return f;
}

// The same field seen through an options struct `Derived` that holds the
// original one as the sub-object `part` (a base class, or a member).
template <class Derived, class Part>
ParamField<Derived> Rebase(ParamField<Part> f, Part& (*part)(Derived&)) {
  ParamField<Derived> out;
  out.info = std::move(f.info);
  out.get = [get = std::move(f.get), part](const Derived& d) { return get(part(const_cast<Derived&>(d))); };
  out.set = [set = std::move(f.set), part](Derived& d, const ParamValue& v) { set(part(d), v); };
  return out;
}

// A coder's whole table: the fields in order, their defaults read from
// Options{} (so a default is stated once, in the struct).
template <class Options>
class ParamTable {
 public:
  ParamTable() = default;
  explicit ParamTable(std::vector<ParamField<Options>> fields) : fields_(std::move(fields)) {
    const Options defaults{};
    for (auto& f : fields_) f.info.default_value = f.get(defaults);
  }
  const std::vector<ParamField<Options>>& fields() const { return fields_; }
  std::vector<ParamInfo> Infos() const {
    std::vector<ParamInfo> out;
    for (const auto& f : fields_) out.push_back(f.info);
    return out;
  }
  // Every field of `options` against its allowed values (names the coder,
  // key, value and range of the first bad one).
  Status Check(const std::string& coder, const Options& options) const {
    for (const auto& f : fields_) RETURN_IF_ERROR(CheckParamValue(coder, f.info, f.get(options)));
    return Status::Ok();
  }

 private:
  std::vector<ParamField<Options>> fields_;
};

}  // namespace famc
