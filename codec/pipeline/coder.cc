#include "codec/pipeline/coder.h"

#include <charconv>
#include <cmath>

namespace famc {

StatusOr<double> ParseParamValue(const std::string& coder, const ParamInfo& info,
                                 std::string_view text) {
  const std::string where = "coder '" + coder + "': parameter '" + info.key + "'";
  // Appended piecewise: `"[" + std::string` trips GCC 12's -Wrestrict false positive.
  std::string range = "[";
  range += FormatParamValue(info.min_value, info.integer);
  range += ", ";
  range += FormatParamValue(info.max_value, info.integer);
  range += "]";
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  double v = 0;
  bool parsed = false;
  if (info.integer) {
    long long i = 0;
    const auto r = std::from_chars(begin, end, i);
    parsed = !text.empty() && r.ec == std::errc() && r.ptr == end;
    v = static_cast<double>(i);
  } else {
    const auto r = std::from_chars(begin, end, v);
    parsed = !text.empty() && r.ec == std::errc() && r.ptr == end && std::isfinite(v);
  }
  if (!parsed) {
    return InvalidArgumentError(where + ": value '" + std::string(text) + "' is not " +
                                (info.integer ? "an integer" : "a finite number") +
                                " (allowed " + range + (info.unit.empty() ? "" : " " + info.unit) + ")");
  }
  if (v < info.min_value || v > info.max_value) {
    return InvalidArgumentError(where + ": value '" + std::string(text) + "' is outside " +
                                range + (info.unit.empty() ? "" : " " + info.unit));
  }
  return v;
}

std::string FormatParamValue(double value, bool integer) {
  if (integer) return std::to_string(static_cast<long long>(value));
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

Status UnknownParamError(const std::string& coder, std::string_view key,
                         const std::vector<ParamInfo>& params) {
  std::string known;
  for (const auto& p : params) known += (known.empty() ? "" : ", ") + p.key;
  return InvalidArgumentError("coder '" + coder + "': unknown parameter '" + std::string(key) +
                              "' (" + (known.empty() ? "this coder has no parameters"
                                                     : "known parameters: " + known) + ")");
}

std::string Coder::Descriptor() const {
  std::string d = name();
  const auto values = Values();
  for (size_t i = 0; i < values.size(); ++i)
    d += (i == 0 ? ":" : ",") + values[i].key + "=" + values[i].value;
  return d;
}

}  // namespace famc
