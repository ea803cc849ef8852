// `famcbench compare`: the BD-rate table of results files (DESIGN.md §8 and
// §10 "Analysis"). Per sequence, the BD-rate of every label's curve against
// an anchor curve on that sequence (bench/runner/bdrate.h; the error metric
// is mapped to Q = -10 log10(err)), with the Q-overlap fraction; per label,
// the arithmetic mean over sequences (points are never pooled across
// sequences). A cell that cannot be computed is "n/a" with its reason (no
// overlap, too few points, metric not computed, anchor missing, ...): that is
// a result, not an error.
//
// Two modes. Anchor: every label against one label (the config's anchor, or
// --anchor). Against (several results files, bench/runner/results_runs.h):
// every curve "NAME/label" of the other files against its namesake, the curve
// of the same label and sequence in the reference file: the CI question "did
// my change to coder X gain or lose against yesterday's build of X?". A file
// against itself gives exactly 0 for every curve (same fits, same integrals).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "bench/runner/bdrate.h"
#include "bench/runner/figures_json.h"
#include "bench/runner/rd_table.h"
#include "bench/runner/results_runs.h"
#include "codec/core/status.h"

namespace famc {

struct CompareOptions {
  // Anchor mode: the anchor curve's label; "" = the results' config "anchor"
  // (then required). Must be a label present in the results (with several
  // files: "NAME/label").
  std::string anchor;
  // Against mode (several files only): the name of the reference file; ""
  // with several files and no `anchor` = the first file. Exclusive with
  // `anchor`.
  std::string against;
  ErrorMetric metric = ErrorMetric::kDaVertex;  // error axis of every curve
  RateAxis rate = RateAxis::kKbps;              // rate axis of every curve
  BdMethod method = BdMethod::kPchip;           // curve fit (DESIGN.md §8 default)
  double warn_overlap_below = 0.75;             // overlap fraction (0..1) under which a cell warns
  Status Validate() const;
};

// The rate axis the curves are compared on, chosen in this one place for
// compare and check (issue 17, the rate basis): the one asked for, unless
// some point of the table(s) has frame0_known false (an external encoder
// that did not report its frame-0 bytes, so its rates without frame 0 are
// null) and the axis leaves frame 0 out; then every curve goes on the same
// figure with frame 0 (WithFrame0: kbps -> kbps_with_frame0), so that all
// curves count the same bytes, and `reason` says why. An axis that counts
// frame 0 (bytes, *_with_frame0) is always kept.
struct RateBasis {
  RateAxis axis = RateAxis::kKbps;       // the axis of every curve
  RateAxis requested = RateAxis::kKbps;  // the axis asked for
  // When switched: "the frame-0 share of external 'draco-cli' is unknown".
  std::string reason;
  bool switched() const { return axis != requested; }
  // The axis name, and when switched "kbps_with_frame0 (every curve, instead
  // of kbps: the frame-0 share of external 'draco-cli' is unknown)".
  std::string Describe() const;
};

// Why a cell has no BD-rate.
enum class BdUnavailable {
  kNone,           // computed
  kNoOverlap,      // the two curves' Q ranges are disjoint
  kTooFewPoints,   // fewer points than MinPointsFor(method), on either curve
  kNoAnchor,       // the anchor has no points on this sequence
  kNoNamesake,     // against mode: the reference file has no curve of this label on this sequence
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
  std::string anchor;  // the curve it is compared with (the anchor, or the namesake)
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
  std::string anchor;                  // anchor mode: the anchor label used ("" in against mode)
  std::string against;                 // against mode: the reference file's name ("" in anchor mode)
  CompareOptions options;              // as used (anchor or against filled in, rate as chosen)
  RateBasis rate_basis;                // the rate axis asked for and the one used (options.rate), and why
  std::vector<std::string> sequences;  // the results' sequence order
  // The compared curves: anchor mode, every label but the anchor; against
  // mode, per other file, the reference's labels then the file's own others.
  std::vector<std::string> labels;
  std::vector<std::string> anchors;  // per label: the curve it is compared with
  // Per label: its points' descriptors without the swept parameter
  // ("lift:qAT=12 (qCoord swept)"), "; "-joined when sequences differ.
  std::vector<std::string> descriptors;
  std::vector<std::string> anchor_descriptors;  // per label: the same for its anchor
  std::vector<BdCell> cells;                    // sequences x labels, row-major
  std::vector<LabelAverage> averages;           // one per label, in label order
  std::vector<std::string> notes;               // about the inputs (ResultsRuns::notes)
  std::vector<FailedResultPoint> failed;        // the inputs' failed points: in no curve, listed under the table

  const BdCell& cell(size_t sequence, size_t label) const { return cells[sequence * labels.size() + label]; }
};

// The rate basis of the curves of `tables` (RateBasis above); compare and
// check call nothing else to choose it.
RateBasis ChooseRateAxis(std::span<const ResultsTable* const> tables, RateAxis requested);
RateBasis ChooseRateAxis(const ResultsTable& table, RateAxis requested);

// Anchor mode on `table`. Errors (kInvalidArgument): invalid options, a
// non-empty `against`, no anchor given nor in the config, an anchor label
// absent from every sequence, no other label.
StatusOr<CompareReport> Compare(const ResultsTable& table, const CompareOptions& options);

// What `famcbench compare` runs: one file, Compare (anchor mode; `against`
// refused: there is no other file); several, anchor mode when `anchor` is
// given (a "NAME/label"), else against mode against `against` or the first
// file. Errors: `anchor` and `against` both given, `against` not a file's
// name (the names are listed), and those of Compare.
StatusOr<CompareReport> CompareRuns(const ResultsRuns& runs, const CompareOptions& options);

// The widest line of a table CompareText and CompareMarkdown print, in
// bytes: tables wider are split into blocks of sequence columns.
inline constexpr size_t kCompareTableWidth = 100;

// Console form: a header naming the mode, metric, rate axis and method; the
// table with one row per compared curve and one column per sequence, then
// "average" (split into blocks of at most kCompareTableWidth columns, each
// repeating the curve column; a curve name over 24 bytes is shown as a key
// "[3]", a sequence name over 22 as "s2"); cells "-7.0 % (31 %)" = BD-rate
// (overlap of the Q ranges), "n/a (no overlap)" otherwise; then the legend
// (every curve's descriptor, the keys), a note per n/a cell and warning, and
// the failed points of each file (FailedPointLines; only when there are any).
// When the rate axis was switched (RateBasis), the header line says so.
std::string CompareText(const CompareReport& report);

// The same in Markdown: a pipe table (blocks as above, cells padded so the
// source lines up), the legend and the notes as lists.
std::string CompareMarkdown(const CompareReport& report);

// The same through FiguresJson: {mode ("anchor" | "against"), anchor (label
// or null), against (name or null), source, metric, rate (the axis used;
// when switched, then rate_requested and rate_note), method,
// quality_axis, curves: [{label, descriptor, anchor, anchor_descriptor}], sequences:
// [{sequence, results: [{label, anchor, points, bd_rate_percent, bd_quality,
// overlap_fraction, rate_overlap_fraction, warnings} or {label, anchor,
// points, unavailable, reason}]}], averages: [{label, bd_rate_percent,
// bd_quality, sequences} or {label, unavailable, reason}], notes, and
// failed_points (FailedPointsJson) only when some file has failed points}.
// Full precision; NaN is written as null.
FiguresJson ToJson(const CompareReport& report);

}  // namespace famc
