// `famcbench compare`: the BD-rate table of results files (DESIGN.md §8 and
// §10 "Analysis"). Per sequence, the BD-rate of every label's curve against
// the anchor label's curve on that sequence (bench/runner/bdrate.h; the error
// metric is mapped to Q = -10 log10(err)), with the Q-overlap fraction; per
// label, the arithmetic mean over sequences (points are never pooled across
// sequences). A cell that cannot be computed is "n/a" with its reason (no
// overlap, too few points, metric not computed, anchor missing, ...): that is
// a result, not an error.
#pragma once

#include <string>
#include <vector>

#include "bench/runner/bdrate.h"
#include "bench/runner/figures_json.h"
#include "bench/runner/rd_table.h"
#include "codec/core/status.h"

namespace famc {

struct CompareOptions {
  // The anchor curve's label; "" = the results' config "anchor" (then
  // required). Must be a label present in the results.
  std::string anchor;
  ErrorMetric metric = ErrorMetric::kDaVertex;  // error axis of every curve
  RateAxis rate = RateAxis::kKbps;              // rate axis of every curve
  BdMethod method = BdMethod::kPchip;           // curve fit (DESIGN.md §8 default)
  double warn_overlap_below = 0.75;             // overlap fraction (0..1) under which a cell warns
  Status Validate() const;
};

// Why a cell has no BD-rate.
enum class BdUnavailable {
  kNone,           // computed
  kNoOverlap,      // the two curves' Q ranges are disjoint
  kTooFewPoints,   // fewer points than MinPointsFor(method), on either curve
  kNoAnchor,       // the anchor has no points on this sequence
  kNoPoints,       // this label has no points on this sequence
  kMissingFigure,  // a point lacks the rate or metric figure (e.g. da_surface null)
  kRefused,        // ComputeBdRate refused the curves (not monotone, duplicate rates, ...)
};

// "no overlap", "too few points", ... (the short cell text).
const char* BdUnavailableName(BdUnavailable why);

// One (sequence, label) cell.
struct BdCell {
  std::string sequence;
  std::string label;
  BdUnavailable unavailable = BdUnavailable::kNone;
  std::string reason;  // the full message when unavailable ("" otherwise)
  BdResult result;     // valid when unavailable == kNone
  size_t points = 0;   // points on this label's curve
  bool ok() const { return unavailable == BdUnavailable::kNone; }
};

// One label's mean over sequences; only when every sequence's cell is
// available, so two labels' averages cover the same sequences.
struct LabelAverage {
  std::string label;
  bool ok = false;
  std::string reason;  // when !ok: which sequences are n/a
  BdAverage average;   // valid when ok
};

struct CompareReport {
  std::string source;                  // the results file(s)
  std::string anchor;                  // the anchor label used
  CompareOptions options;              // as used (anchor filled in)
  std::vector<std::string> sequences;  // row order (the results' sequence order)
  std::vector<std::string> labels;     // column order: every label but the anchor
  std::vector<BdCell> cells;           // sequences x labels, row-major
  std::vector<LabelAverage> averages;  // one per label, in column order

  const BdCell& cell(size_t sequence, size_t label) const { return cells[sequence * labels.size() + label]; }
};

// The table for `table`. Errors (kInvalidArgument): invalid options, no
// anchor given nor in the config, an anchor label absent from every
// sequence, no other label.
StatusOr<CompareReport> Compare(const ResultsTable& table, const CompareOptions& options);

// Aligned console table: a header naming anchor, metric, rate axis and
// method; one row per sequence and an "average" row; one column per label;
// cells "-7.0 % (31 %)" = BD-rate (overlap of the Q ranges), "n/a (no
// overlap)" otherwise; then a note per n/a cell and per warning.
std::string CompareText(const CompareReport& report);

// The same through FiguresJson: {anchor, metric, rate, method, sequences:
// [{sequence, results: [{label, bd_rate_percent, bd_quality,
// overlap_fraction, rate_overlap_fraction, points, warnings} or {label,
// unavailable, reason}]}], averages: [{label, bd_rate_percent, sequences} or
// {label, unavailable, reason}]}. NaN is written as null.
FiguresJson ToJson(const CompareReport& report);

}  // namespace famc
