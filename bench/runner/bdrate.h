// Bjøntegaard delta metrics between an anchor and a test RD curve
// (DESIGN.md §8; G. Bjøntegaard, VCEG-M33, 2001; JCTVC-L1100 for PCHIP).
//
// BD-rate: fit x = log10(rate) as a function of the quality Q (the value, or
// Q = -10 log10(err) for an error metric) per curve, integrate both over the
// overlapping Q range: BD-rate = (10^(mean x_test - x_anchor) - 1) * 100 %;
// negative = the test needs fewer bits. BD-quality: Q as a function of
// log10(rate), mean Q_test - Q_anchor over the log-rate overlap; positive =
// the test is better; in Q units (dB for PSNR, "dB of -10 log10(err)" for an
// error: +1 = 0.794x the error). Both are invariant under Q -> a + b Q, b > 0.
// Goldens (tests pin them): PCHIP -4.4175 %, cubic -4.4205 %, Akima
// -4.4252 %, BD-PSNR PCHIP +0.1197 dB.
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

// "pchip" / "cubic" / "akima", and back (unknown names are refused).
const char* BdMethodName(BdMethod method);
StatusOr<BdMethod> ParseBdMethod(std::string_view name);

// Fewest points per curve: cubic 4 (4 coefficients), PCHIP and Akima 2 (then
// the straight line; 4 or more are advised).
size_t MinPointsFor(BdMethod method);

struct BdOptions {
  std::string anchor_name = "anchor";  // names the anchor curve in messages (e.g. its CSV path)
  std::string test_name = "test";      // names the test curve in messages
  double warn_overlap_below = 0.75;    // overlap fraction (0..1) under which a warning is added
  Status Validate() const;
};

struct BdResult {
  double bd_rate_percent = 0;  // %, (10^mean dlog10(rate) - 1) * 100 over the Q overlap
  // Mean Q_test - Q_anchor over the log10(rate) overlap, in Q units; NaN and
  // a warning when the rate ranges do not overlap (large gains).
  double bd_quality = 0;
  // Length of the Q ranges' overlap / length of their union (0..1).
  double overlap_fraction = 0;
  // The same on the log10(rate) axis (BD-quality's range); 0 if disjoint.
  double rate_overlap_fraction = 0;
  // Overlap below warn_overlap_below, a fit not monotone on the overlap
  // (cubic, Akima), undefined BD-quality.
  std::vector<std::string> warnings;
};

// BD figures of `test` against `anchor`; points in any order (sorted by
// rate). Refused, naming curve, line (or index), rate and value: fewer than
// MinPointsFor(method) points; non-finite numbers, rate <= 0, error <= 0;
// duplicates, equal rates, or points not strictly monotone together (higher
// rate = strictly higher quality / lower error); disjoint Q ranges.
StatusOr<BdResult> ComputeBdRate(std::span<const RdPoint> anchor, std::span<const RdPoint> test, ValueKind kind,
                                 BdMethod method, const BdOptions& options = {});

// One sequence's BD figures, for averaging.
struct SequenceBdResult {
  std::string sequence;  // sequence name, unique within one average
  BdResult result;       // from ComputeBdRate on that sequence's two curves
};

struct BdAverage {
  double bd_rate_percent = 0;         // %, arithmetic mean of the per-sequence BD-rates
  double bd_quality = 0;              // mean of the per-sequence BD-qualities; NaN if any is NaN
  size_t sequences = 0;               // how many sequences were averaged
  std::vector<std::string> warnings;  // every sequence's warnings, "<sequence>: <warning>"
};

// Arithmetic mean of per-sequence BD figures (JCT-VC/JVET practice); points of
// different sequences are never pooled into one curve. Refuses an empty list
// and repeated sequence names.
StatusOr<BdAverage> AverageBdRates(std::span<const SequenceBdResult> per_sequence);

}  // namespace famc
