// Rate-distortion curves: the points a BD-rate compares (DESIGN.md §8), and
// the two-column CSV they are exchanged in.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// What the value column of a curve measures.
enum class ValueKind {
  kQuality,  // higher is better, used as is (PSNR in dB, ...)
  kError,    // lower is better, > 0 (KG, RMSE, Da); mapped to Q = -10 log10(err)
};

// "quality" / "error".
const char* ValueKindName(ValueKind kind);

// One operating point of a coder.
struct RdPoint {
  double rate = 0;   // any rate unit (kbps, bpvf, bytes), the same on both curves; > 0
  double value = 0;  // quality or error, per ValueKind; finite (an error is > 0)
  int line = 0;      // 1-based line of the CSV it came from; 0 when not from a file
};

// Reads a CSV curve: a header line (refused if it is two numbers, so a
// missing header does not lose a point), then "rate,value" lines (spaces and
// CRLF allowed); blank lines ignored. A bad line, NaN/inf, rate <= 0, error
// <= 0 (kError) or no point at all is refused naming file and line. Points
// keep file order and their line numbers.
StatusOr<std::vector<RdPoint>> ReadRdCsv(const std::string& path, ValueKind kind = ValueKind::kQuality);

// The same parser on text already in memory; `source` names it in messages.
StatusOr<std::vector<RdPoint>> ParseRdCsv(const std::string& text, const std::string& source,
                                          ValueKind kind = ValueKind::kQuality);

// How a curve's value moves with its rate, sorted by rate: +1 when it rises
// strictly from point to point (as a quality does), -1 when it falls strictly
// (as an error does), 0 otherwise (fewer than 2 points, two equal rates, or
// both directions).
int ValueTrend(std::span<const RdPoint> points);

// Q of a value: itself (kQuality) or -10 log10(value) dB (kError; §8: any
// a - b log10(err), b > 0, gives the same BD-rate, negation would not).
double QualityOf(double value, ValueKind kind);

// "<source> line 4: (rate 2486.44, value 36.845)", or "<source> point #3: ..."
// (0-based index) for a point without a line.
std::string DescribePoint(const std::string& source, std::span<const RdPoint> points, size_t index);

}  // namespace famc
