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

// Reads a curve from a CSV file:
//   - the first non-blank line is a header (e.g. "rate,value"; it must not be
//     two numbers, so a file that forgot its header is refused rather than
//     losing a point);
//   - then one point a line: "rate,value", exactly two comma-separated
//     fields, surrounding spaces and a trailing '\r' allowed;
//   - blank lines are ignored anywhere.
// Any other line, a field that is not a whole number, NaN or infinity, a rate
// <= 0, or (kind == kError) an error value <= 0 is refused with a message
// naming the file and line. A file with a header and no point is refused.
// Points keep file order (ComputeBdRate sorts them by rate) and carry their
// line numbers for later messages.
StatusOr<std::vector<RdPoint>> ReadRdCsv(const std::string& path,
                                         ValueKind kind = ValueKind::kQuality);

// The same parser on text already in memory; `source` names it in messages.
StatusOr<std::vector<RdPoint>> ParseRdCsv(const std::string& text, const std::string& source,
                                          ValueKind kind = ValueKind::kQuality);

// The quality axis value of a point: `value` for kQuality, -10 log10(value)
// (in dB) for kError. DESIGN.md §8: any a - b log10(err), b > 0, gives the same
// BD-rate; plain negation of the error would not.
double QualityOf(double value, ValueKind kind);

// "<source> line 4: (rate 2486.44, value 36.845)", or without a line
// "<source> point #3: (...)" (0-based index), for messages about one point.
std::string DescribePoint(const std::string& source, std::span<const RdPoint> points,
                          size_t index);

}  // namespace famc
