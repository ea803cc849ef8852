#include "codec/pipeline/external_coder.h"

#include <charconv>
#include <cmath>

#include "codec/external/command_line.h"
#include "codec/pipeline/builtin_coders.h"

namespace famc {
namespace {

const std::string kName = "external";

// The fixed parameters, in descriptor order.
const std::vector<ParamInfo>& FixedParams() {
  static const std::vector<ParamInfo> params = [] {
    const ExternalCodecOptions defaults;
    std::vector<ParamInfo> p(4);
    p[0] = {"name", "", "how the codec appears in tables and plots", ParamKind::kString, {0, defaults.name}};
    p[1] = {"encode", "", "encoder command line ({input} {mesh} {stream} {frames} {vertices} {fps} {KEY})",
            ParamKind::kString};
    p[2] = {"decode", "", "decoder command line ({stream} {output} {KEY})", ParamKind::kString};
    p[3] = {"timeout_s", "s", "wall-clock limit of each command", ParamKind::kReal, {defaults.timeout_s, {}},
            1e-3,        1e6};
    return p;
  }();
  return params;
}

// A user parameter's entry: its text is substituted as given, and results
// type it by that text (a whole number an integer, a number a real, else a
// string), so a ladder over it is numeric.
ParamInfo UserParamInfo(const std::string& key, const std::string& value) {
  ParamInfo info{key, "", "user parameter, substituted as {" + key + "}", ParamKind::kString, {0, value}};
  constexpr double kBound = 9007199254740992.0;  // 2^53: every integer below it is exact
  double number = 0;
  const auto r = std::from_chars(value.data(), value.data() + value.size(), number);
  if (value.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(number))
    return info;
  const bool whole =
      number == std::floor(number) && std::fabs(number) < kBound && value.find_first_of(".eE") == std::string::npos;
  info.kind = whole ? ParamKind::kInteger : ParamKind::kReal;
  info.default_value = {number, {}};
  info.min_value = -kBound;
  info.max_value = kBound;
  return info;
}

}  // namespace

ExternalCoder::ExternalCoder() = default;

const std::string& ExternalCoder::name() const { return kName; }

const std::string& ExternalCoder::summary() const {
  static const std::string s =
      "any codec with a command line: encode and decode commands run without a shell, the stream file measured";
  return s;
}

std::vector<ParamInfo> ExternalCoder::Params() const {
  std::vector<ParamInfo> params = FixedParams();
  for (const auto& [key, value] : options_.user) params.push_back(UserParamInfo(key, value));
  return params;
}

Status ExternalCoder::Set(std::string_view key, std::string_view value) {
  const std::vector<ParamInfo>& fixed = FixedParams();
  for (const ParamInfo& info : fixed) {
    if (key != info.key) continue;
    ASSIGN_OR_RETURN(const ParamValue v, ParseParamValue(kName, info, value));
    if (key == "name") options_.name = v.text;
    if (key == "encode") options_.encode = v.text;
    if (key == "decode") options_.decode = v.text;
    if (key == "timeout_s") options_.timeout_s = v.number;
    return Status::Ok();
  }
  if (!ValidPlaceholderName(key))
    return InvalidArgumentError("coder 'external': '" + std::string(key) +
                                "' is neither one of its parameters (name, encode, decode, timeout_s) nor a user "
                                "parameter name (letters, digits, _; not starting with a digit)");
  ParamInfo user{std::string(key), "", "user parameter", ParamKind::kString};
  ASSIGN_OR_RETURN(const ParamValue v, ParseParamValue(kName, user, value));
  options_.user[std::string(key)] = v.text;
  return Status::Ok();
}

std::vector<CoderParamValue> ExternalCoder::Values() const {
  std::vector<CoderParamValue> out = {{"name", options_.name},
                                      {"encode", options_.encode},
                                      {"decode", options_.decode},
                                      {"timeout_s", FormatParamValue(options_.timeout_s, false)}};
  for (const auto& [key, value] : options_.user) out.push_back({key, value});
  return out;
}

Status ExternalCoder::Validate() const {
  for (const ParamInfo& info : FixedParams()) {
    ParamValue v;
    if (info.key == "timeout_s") v.number = options_.timeout_s;
    if (info.key == "name") v.text = options_.name;
    if (info.key == "encode") v.text = options_.encode;
    if (info.key == "decode") v.text = options_.decode;
    RETURN_IF_ERROR(CheckParamValue(kName, info, v));
  }
  return options_.Validate();
}

StatusOr<EncoderOutput> ExternalCoder::Encode(const Animation&, const EncodeInputs&) const {
  return InvalidArgumentError("coder 'external' (" + options_.name +
                              ") writes its own stream files, not .famc streams: run it in a sweep "
                              "(famcbench sweep CONFIG), which measures the file its encoder writes");
}

StatusOr<Animation> ExternalCoder::Decode(const ParsedStream& stream, const PartialDecode&) const {
  return CorruptStreamError(stream.name +
                            ": header: coder 'external' writes no .famc streams, and famcbench "
                            "never runs a command read from a file");
}

std::vector<CoderFactory> ExternalCoderFactories() {
  return {[] { return std::make_unique<ExternalCoder>(); }};
}

}  // namespace famc
