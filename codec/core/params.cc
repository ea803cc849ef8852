#include "codec/core/params.h"

#include <charconv>
#include <cmath>

namespace famc {
namespace {

bool HasControlCharacter(std::string_view text) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  return false;
}

bool InRange(const ParamInfo& info, double v) {
  return (v >= info.min_value && v <= info.max_value) || (info.sentinel && v == *info.sentinel);
}

std::string Where(const std::string& coder, const ParamInfo& info) {
  return "coder '" + coder + "': parameter '" + info.key + "'";
}

}  // namespace

std::string ParamInfo::AllowedText() const {
  switch (kind) {
    case ParamKind::kBoolean:
      return "0/1 (or false/true)";
    case ParamKind::kString:
      return "any text without control characters";
    case ParamKind::kEnum: {
      std::string s;
      for (const EnumName& e : enum_names) s += (s.empty() ? "" : ", ") + e.name + " (" + std::to_string(e.code) + ")";
      return s;
    }
    case ParamKind::kInteger:
    case ParamKind::kReal:
      break;
  }
  // Appended piecewise: `"[" + std::string` trips GCC 12's -Wrestrict false positive.
  std::string s = "[";
  s += FormatParamValue(min_value, integer());
  s += ", ";
  s += FormatParamValue(max_value, integer());
  s += "]";
  if (!unit.empty()) s += " " + unit;
  if (sentinel) s += " or " + FormatParamValue(*sentinel, integer()) + " (" + sentinel_meaning + ")";
  return s;
}

StatusOr<ParamValue> ParseParamValue(const std::string& coder, const ParamInfo& info, std::string_view text) {
  const auto bad = [&](const std::string& what) {
    return InvalidArgumentError(Where(coder, info) + ": value '" + std::string(text) + "' " + what + " (allowed " +
                                info.AllowedText() + ")");
  };
  const auto outside = [&]() {
    return InvalidArgumentError(Where(coder, info) + ": value '" + std::string(text) + "' is outside " +
                                info.AllowedText());
  };
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  switch (info.kind) {
    case ParamKind::kString:
      if (HasControlCharacter(text)) return bad("holds a control character");
      return ParamValue{0, std::string(text)};
    case ParamKind::kBoolean:
      if (text == "1" || text == "true") return ParamValue{1, {}};
      if (text == "0" || text == "false") return ParamValue{0, {}};
      return bad("is not a boolean");
    case ParamKind::kEnum: {
      for (const EnumName& e : info.enum_names)
        if (text == e.name || text == std::to_string(e.code)) return ParamValue{double(e.code), {}};
      return bad("is not one of the values");
    }
    case ParamKind::kInteger: {
      long long i = 0;
      const auto r = std::from_chars(begin, end, i);
      // All digits but beyond 64 bits: outside the range, as written.
      if (!text.empty() && r.ec == std::errc::result_out_of_range && r.ptr == end) return outside();
      if (text.empty() || r.ec != std::errc() || r.ptr != end) return bad("is not an integer");
      if (!InRange(info, static_cast<double>(i))) return outside();
      return ParamValue{static_cast<double>(i), {}};
    }
    case ParamKind::kReal: {
      double v = 0;
      const auto r = std::from_chars(begin, end, v);
      if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        return bad("is not a finite number");
      if (!InRange(info, v)) return outside();
      return ParamValue{v, {}};
    }
  }
  return bad("has an unknown kind");
}

Status CheckParamValue(const std::string& coder, const ParamInfo& info, const ParamValue& value) {
  bool ok = true;
  switch (info.kind) {
    case ParamKind::kString:
      ok = !HasControlCharacter(value.text);
      break;
    case ParamKind::kBoolean:
      ok = value.number == 0 || value.number == 1;
      break;
    case ParamKind::kEnum:
      ok = false;
      for (const EnumName& e : info.enum_names) ok = ok || value.number == e.code;
      break;
    case ParamKind::kInteger:
    case ParamKind::kReal:
      ok = std::isfinite(value.number) && InRange(info, value.number);
      break;
  }
  if (ok) return Status::Ok();
  return InvalidArgumentError(Where(coder, info) + ": value '" + FormatParamValue(info, value) + "' is outside " +
                              info.AllowedText());
}

std::string FormatParamValue(const ParamInfo& info, const ParamValue& value) {
  if (info.kind == ParamKind::kString) return value.text;
  return FormatParamValue(value.number, info.integer());
}

std::string FormatParamValue(double value, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(value));
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

}  // namespace famc
