#include "bench/runner/curve.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "codec/core/file_io.h"

namespace famc {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Whole-field parse; from_chars also accepts "nan"/"inf", which the caller
// rejects with isfinite.
bool ParseDouble(std::string_view field, double* out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);  // from_chars refuses a leading '+'
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), *out);
  return ec == std::errc() && end == field.data() + field.size();
}

// %.10g keeps the CSV's digits recognisable in messages without the noise
// of a full 17-digit round trip.
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

const char* ValueKindName(ValueKind kind) { return kind == ValueKind::kError ? "error" : "quality"; }

double QualityOf(double value, ValueKind kind) { return kind == ValueKind::kError ? -10.0 * std::log10(value) : value; }

int ValueTrend(std::span<const RdPoint> points) {
  std::vector<RdPoint> sorted(points.begin(), points.end());
  std::sort(sorted.begin(), sorted.end(), [](const RdPoint& a, const RdPoint& b) { return a.rate < b.rate; });
  bool rises = sorted.size() >= 2, falls = rises;
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (!(sorted[i].rate > sorted[i - 1].rate)) return 0;
    rises = rises && sorted[i].value > sorted[i - 1].value;
    falls = falls && sorted[i].value < sorted[i - 1].value;
  }
  return rises ? 1 : falls ? -1 : 0;
}

std::string DescribePoint(const std::string& source, std::span<const RdPoint> points, size_t index) {
  const RdPoint& p = points[index];
  const std::string where = p.line > 0 ? " line " + std::to_string(p.line) : " point #" + std::to_string(index);
  return source + where + ": (rate " + Num(p.rate) + ", value " + Num(p.value) + ")";
}

StatusOr<std::vector<RdPoint>> ParseRdCsv(const std::string& text, const std::string& source, ValueKind kind) {
  std::vector<RdPoint> points;
  bool header_seen = false;
  int line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string_view line = Trim(std::string_view(text).substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::string where = source + " line " + std::to_string(line_no);
    // Parse once; the header check and the point check share the result.
    const size_t comma = line.find(',');
    const bool two_fields = comma != std::string_view::npos && line.find(',', comma + 1) == std::string_view::npos;
    double rate = 0, value = 0;
    const bool numeric = two_fields && ParseDouble(Trim(line.substr(0, comma)), &rate) &&
                         ParseDouble(Trim(line.substr(comma + 1)), &value);
    if (!header_seen) {
      // A numeric first line means the header is missing: skipping it would
      // silently drop a point, so refuse.
      header_seen = true;
      if (numeric) {
        return InvalidArgumentError(where +
                                    ": expected a header line (e.g. \"rate,value\"), got "
                                    "two numbers");
      }
      continue;
    }
    if (!two_fields) {
      return InvalidArgumentError(where + ": expected two comma-separated fields rate,value, got \"" +
                                  std::string(line) + "\"");
    }
    if (!numeric) {
      return InvalidArgumentError(where + ": not a pair of numbers: \"" + std::string(line) + "\"");
    }
    if (!std::isfinite(rate) || !std::isfinite(value)) {
      return InvalidArgumentError(where + ": rate and value must be finite, got \"" + std::string(line) + "\"");
    }
    if (!(rate > 0)) {
      return InvalidArgumentError(where + ": rate must be > 0, got " + Num(rate));
    }
    // Only error values go through a logarithm; a quality may be <= 0.
    if (kind == ValueKind::kError && !(value > 0)) {
      return InvalidArgumentError(where +
                                  ": an error value must be > 0 (it is mapped to "
                                  "-10*log10(error)), got " +
                                  Num(value));
    }
    points.push_back({rate, value, line_no});
  }
  if (!header_seen) return InvalidArgumentError(source + ": empty file (expected a header line)");
  if (points.empty()) return InvalidArgumentError(source + ": header but no RD point");
  return points;
}

StatusOr<std::vector<RdPoint>> ReadRdCsv(const std::string& path, ValueKind kind) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseRdCsv(std::string(bytes.begin(), bytes.end()), path, kind);
}

}  // namespace famc
