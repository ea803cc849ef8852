// Bjøntegaard delta metrics between an anchor and a test RD curve
// (DESIGN.md §8; G. Bjøntegaard, VCEG-M33, 2001; JCTVC-L1100 for PCHIP).
//
// BD-rate: on the quality axis Q (the value itself for a quality metric,
// Q = -10 log10(err) for an error metric), fit x = log10(rate) as a function
// of Q for each curve, integrate both fits over the Q range where the curves
// overlap, and report
//   BD-rate = (10^(mean of x_test - x_anchor) - 1) * 100 %.
// Negative means the test coder needs fewer bits for the same quality.
// BD-quality: the other integral, Q as a function of log10(rate), averaged
// over the overlapping log-rate range: mean (Q_test - Q_anchor), positive
// means the test coder is better. It is in the units of Q: dB for PSNR, and
// for an error metric "dB of -10 log10(err)" (so +1 means 10^-0.1 = 0.794x
// the error). Both are invariant under Q -> a + b Q with b > 0.
//
// Golden values (x265 presets, DESIGN.md §8): PCHIP -4.4175 %, cubic
// -4.4205 %, Akima -4.4252 %, BD-PSNR PCHIP +0.1197 dB; tests pin them.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/runner/curve.h"
#include "codec/core/status.h"

namespace famc {

// How each curve is fitted (bench/runner/interpolation.h).
enum class BdMethod {
  kPchip,  // piecewise cubic Hermite, shape preserving (JCT-VC/JVET sheets); the default
  kCubic,  // least-squares cubic polynomial, integrated analytically (VCEG-M33)
  kAkima,  // Akima 1970 piecewise cubic
};

// "pchip" / "cubic" / "akima", and back (an unknown name is an error that
// lists the valid ones).
const char* BdMethodName(BdMethod method);
StatusOr<BdMethod> ParseBdMethod(std::string_view name);

// Fewest points a curve needs for `method`: cubic 4 (a cubic has 4
// coefficients; with exactly 4 it interpolates), PCHIP and Akima 2 (with 2
// points both are the straight line through them; 4 or more are advised).
size_t MinPointsFor(BdMethod method);

struct BdOptions {
  std::string anchor_name = "anchor";  // names the anchor curve in messages (e.g. its CSV path)
  std::string test_name = "test";      // names the test curve in messages
  double warn_overlap_below = 0.75;    // overlap fraction (0..1) under which a warning is added
  Status Validate() const;
};

struct BdResult {
  double bd_rate_percent = 0;  // %, (10^mean dlog10(rate) - 1) * 100 over the Q overlap
  // Mean Q_test - Q_anchor over the log10(rate) overlap, in Q units (see the
  // file comment); NaN (with a warning) when the rate ranges do not overlap,
  // which happens with large gains although BD-rate is still defined.
  double bd_quality = 0;
  // Overlap of the two curves' Q ranges divided by the length of their union
  // (0..1; 1 = same range), on the axis BD-rate integrates over.
  double overlap_fraction = 0;
  // The same on the log10(rate) axis, the range BD-quality integrates over
  // (0 when they do not overlap).
  double rate_overlap_fraction = 0;
  // Human-readable: an overlap below BdOptions::warn_overlap_below, a fit that
  // is not monotone on the overlap (possible for cubic and Akima), NaN BD-quality.
  std::vector<std::string> warnings;
};

// Computes BD-rate and BD-quality of `test` against `anchor`. Points may come
// in any order (they are sorted by rate). Refused, with a message naming the
// curve, the point's line (or index) and its rate and value:
//   - fewer than MinPointsFor(method) points;
//   - a non-finite number, a rate <= 0, an error value <= 0 (kind kError);
//   - duplicate points, two points with the same rate, and points that are
//     not strictly monotone together (a higher rate must give a strictly
//     higher quality, i.e. a strictly lower error);
//   - Q ranges that do not overlap (BD-rate undefined).
StatusOr<BdResult> ComputeBdRate(std::span<const RdPoint> anchor, std::span<const RdPoint> test,
                                 ValueKind kind, BdMethod method,
                                 const BdOptions& options = {});

// One sequence's BD figures, for averaging.
struct SequenceBdResult {
  std::string sequence;  // sequence name, unique within one average
  BdResult result;       // from ComputeBdRate on that sequence's two curves
};

struct BdAverage {
  double bd_rate_percent = 0;  // %, arithmetic mean of the per-sequence BD-rates
  double bd_quality = 0;       // mean of the per-sequence BD-qualities; NaN if any is NaN
  size_t sequences = 0;        // how many sequences were averaged
  std::vector<std::string> warnings;  // every sequence's warnings, "<sequence>: <warning>"
};

// Averages per-sequence BD figures the way the JCT-VC/JVET common test
// conditions do: one BD-rate per sequence, then their arithmetic mean. Points
// of different sequences are never pooled into one curve (that would mix
// unrelated rate scales). Refuses an empty list and repeated sequence names.
StatusOr<BdAverage> AverageBdRates(std::span<const SequenceBdResult> per_sequence);

}  // namespace famc
