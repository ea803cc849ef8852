// `famcbench check NEW --against REFERENCE`: the RD regression gate (DESIGN.md
// §10 "Analysis", STYLE.md lesson 11: bounds cut both ways).
//
// For each point of REFERENCE also in NEW (identity = (sequence,
// descriptor)):
//   |bytes_new / bytes_ref - 1| <= bytes_rel, and the same with
//   distortion_rel for each listed distortion metric; a figure that dropped
//   by more than its tolerance fails too ("improvement? regenerate the
//   reference"), so the reference stays tight. A reference figure of 0 (the
//   none coder's errors may be) requires exactly 0.
// Points of REFERENCE missing from NEW fail when require_all_points (a point
// NEW holds in "failed_points" is missing, with its message); points only in
// NEW are listed as notes. A sequence whose input_sha256 differs
// fails (different input data).
// Per sequence and label: BD-rate against the anchor (REFERENCE's config
// anchor, else NEW's) in NEW <= the same in REFERENCE + bd_rate_margin_pct
// percentage points (one way: a BD gain is not a failure); a BD-rate the
// reference has and NEW cannot compute fails. The rate axis of both is
// ChooseRateAxis over both files (compare.h): with frame 0 when some point
// of either lacks its frame-0 byte count, with a note.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "bench/runner/bdrate.h"
#include "bench/runner/figures_json.h"
#include "bench/runner/rd_table.h"
#include "codec/core/status.h"

namespace famc {

// The gate's tolerances. File form (JSON, every key optional, an unknown key
// is an error naming it): {"bytes_rel": 0.02, "distortion_rel": 0.02,
// "distortion_metrics": ["kg", "da_vertex"], "bd_rate_margin_pct": 1.0,
// "require_all_points": true, "bd_metric": "da_vertex", "bd_rate_axis":
// "kbps", "bd_method": "pchip"}. The defaults below are those values.
struct CheckTolerances {
  double bytes_rel = 0.02;       // relative, both ways: |bytes_new/bytes_ref - 1| <= 2 %
  double distortion_rel = 0.02;  // relative, both ways, for each of distortion_metrics
  std::vector<ErrorMetric> distortion_metrics = {ErrorMetric::kKg, ErrorMetric::kDaVertex};
  double bd_rate_margin_pct = 1.0;                 // percentage points a BD-rate may lose (new - ref)
  bool require_all_points = true;                  // a reference point missing from NEW fails
  ErrorMetric bd_metric = ErrorMetric::kDaVertex;  // error axis of the BD-rate check
  RateAxis bd_rate_axis = RateAxis::kKbps;         // rate axis of the BD-rate check
  BdMethod bd_method = BdMethod::kPchip;           // curve fit of the BD-rate check
  // Every number finite and >= 0 (the relative ones < 1), metrics not repeated.
  Status Validate() const;
};

// Parses the tolerance JSON; `source` (the file name) prefixes messages,
// which name the key ("tol.json: distortion_metrics[1]: unknown error metric").
StatusOr<CheckTolerances> ParseTolerances(const std::string& text, const std::string& source);
StatusOr<CheckTolerances> ReadTolerances(const std::string& path);

// The file form of `tolerances`, every key written (ParseTolerances reads
// it back to the same values).
FiguresJson TolerancesJson(const CheckTolerances& tolerances);

// One check that fell short.
struct CheckFailure {
  std::string sequence;
  std::string point;      // the descriptor, or "<label> vs <anchor>" for a BD-rate
  std::string figure;     // "rate.bytes", "distortion.kg", "bd_rate.da_vertex", "point", ...
  std::string reference;  // the reference's value as text ("" when absent)
  std::string value;      // NEW's value as text ("missing", "n/a", ...)
  std::string change;     // relative change "+5.00 %", or "+1.30 pp" for a BD-rate
  std::string limit;      // "+-2.00 %", "<= +1.00 pp", ...
  std::string hint;       // "regression", "improvement? regenerate the reference", ...
  // The same as numbers, for CheckJson; NaN where there is none (a missing
  // point, an input hash). `change_value` and `limit_value` are in `unit`:
  // "fraction" (relative checks: +0.05 = 5 % more) or "pp" (BD-rate,
  // percentage points); `unit` is "" when there is no number.
  double reference_value = std::numeric_limits<double>::quiet_NaN();
  double new_value = std::numeric_limits<double>::quiet_NaN();
  double change_value = std::numeric_limits<double>::quiet_NaN();
  double limit_value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;
};

struct CheckReport {
  std::string new_source;        // NEW's file name
  std::string reference_source;  // REFERENCE's file name
  CheckTolerances tolerances;    // as used
  size_t points_checked = 0;     // points present in both
  size_t bd_rates_checked = 0;   // (sequence, label) BD-rates the reference has
  std::vector<CheckFailure> failures;
  std::vector<std::string> notes;  // not failures: points only in NEW, BD check skipped, ...
  // The failed points of NEW, then of REFERENCE (their `file` is "NEW
  // <file>" and "reference <file>"): not measured, so not checked; one of
  // NEW whose identity the reference has is a failure ("point", new "failed").
  std::vector<FailedResultPoint> failed;
  bool ok() const { return failures.empty(); }
};

// Runs every check. Errors (not failures): invalid tolerances, or a BD
// computation error that is not about the curves (invalid options).
StatusOr<CheckReport> Check(const ResultsTable& now, const ResultsTable& reference, const CheckTolerances& tolerances);

// The console form: when ok, "checked 42 points, 6 BD-rates: all within
// tolerances" (and notes); else a table with a row per failure (sequence,
// point, figure, reference, new, change, limit, hint) and a count line.
// Then the failed points of each file (FailedPointLines), when there are any.
std::string CheckText(const CheckReport& report);

// Exit statuses of `famcbench check` (its --help and the README list them).
enum class CheckExit : int {
  kPassed = 0,         // every check within its tolerance
  kRegression = 1,     // some check failed (a regression, or an improvement beyond the tolerance)
  kBadInput = 2,       // unreadable or invalid results or tolerance file, bad option
  kInternalError = 3,  // a bug of famcbench (kInternal status, exception): the gate could not decide
};

// The exit status of a gate run: the report's verdict, or for an error
// kInternalError when its code is kInternal, else kBadInput.
CheckExit CheckExitOf(const StatusOr<CheckReport>& report);

// The machine-readable form (`famcbench check --json`): {new, reference, ok,
// exit_status (0 or 1), points_checked, bd_rates_checked, tolerances (the
// report's, as TolerancesJson), failures: [{sequence, point, figure, reference, new,
// change, limit, unit, hint, reference_text, new_text, change_text,
// limit_text}], notes, and failed_points (FailedPointsJson) only when a
// file has some}. reference/new/change/limit are numbers at full
// precision or null (the *_text fields are the table's cells).
FiguresJson CheckJson(const CheckReport& report);

}  // namespace famc
