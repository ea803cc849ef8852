#include "bench/runner/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace famc {
namespace {

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Q range of a curve (errors > 0 here; ComputeBdRate refuses the rest). Used
// only to tell "no overlap" apart from other refusals before fitting.
std::pair<double, double> QRange(const std::vector<RdPoint>& curve) {
  double lo = INFINITY, hi = -INFINITY;
  for (const RdPoint& p : curve) {
    const double q = QualityOf(p.value, ValueKind::kError);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  return {lo, hi};
}

// Names a curve in BdRate messages the way a user finds it in the file.
std::string CurveName(const ResultsTable& table, const std::string& sequence, const std::string& label) {
  return table.source + ": sequence \"" + sequence + "\" label \"" + label + "\"";
}

// The anchor's curve on one sequence, or why there is none (`why` set).
struct AnchorCurve {
  std::vector<RdPoint> curve;
  BdUnavailable why = BdUnavailable::kNone;
  std::string reason;
};

// Loaded once per sequence: its problems (no points, a null metric) make
// every cell of the row n/a with the same reason.
AnchorCurve LoadAnchor(const ResultsTable& table, const std::string& sequence, const CompareOptions& o) {
  AnchorCurve a;
  const auto points = table.CurvePoints(sequence, o.anchor);
  if (points.empty()) {
    a.why = BdUnavailable::kNoAnchor;
    a.reason = "anchor \"" + o.anchor + "\" has no points on sequence \"" + sequence + "\"";
    return a;
  }
  auto curve = CurveOf(points, o.rate, o.metric);
  if (!curve.ok()) {
    a.why = BdUnavailable::kMissingFigure;
    a.reason = "anchor: " + curve.status().message();
    return a;
  }
  a.curve = std::move(curve).value();
  if (a.curve.size() < MinPointsFor(o.method)) {
    a.why = BdUnavailable::kTooFewPoints;
    a.reason = "anchor \"" + o.anchor + "\" has " + std::to_string(a.curve.size()) + " point(s) on \"" + sequence +
               "\", " + BdMethodName(o.method) + " needs " + std::to_string(MinPointsFor(o.method));
  }
  return a;
}

// The checks run cheapest-first so the reason names the first real cause:
// anchor, then this curve's points, figures, point count, overlap, fit.
BdCell ComputeCell(const ResultsTable& table, const std::string& sequence, const std::string& label,
                   const AnchorCurve& anchor, const CompareOptions& o) {
  BdCell cell;
  cell.sequence = sequence;
  cell.label = label;
  const auto points = table.CurvePoints(sequence, label);
  cell.points = points.size();
  auto unavailable = [&](BdUnavailable why, std::string reason) {
    cell.unavailable = why;
    cell.reason = std::move(reason);
    return cell;
  };
  if (anchor.why != BdUnavailable::kNone) return unavailable(anchor.why, anchor.reason);
  if (points.empty())
    return unavailable(BdUnavailable::kNoPoints, "\"" + label + "\" has no points on sequence \"" + sequence + "\"");
  auto curve = CurveOf(points, o.rate, o.metric);
  if (!curve.ok()) return unavailable(BdUnavailable::kMissingFigure, curve.status().message());
  if (curve->size() < MinPointsFor(o.method))
    return unavailable(BdUnavailable::kTooFewPoints,
                       "\"" + label + "\" has " + std::to_string(curve->size()) + " point(s) on \"" + sequence +
                           "\", " + BdMethodName(o.method) + " needs " + std::to_string(MinPointsFor(o.method)));
  // Disjoint Q ranges are a finding about the coders (one is far better or
  // worse), so they get their own cell text rather than a refusal message.
  const auto [alo, ahi] = QRange(anchor.curve);
  const auto [tlo, thi] = QRange(*curve);
  if (std::isfinite(alo) && std::isfinite(ahi) && std::isfinite(tlo) && std::isfinite(thi) &&
      std::max(alo, tlo) >= std::min(ahi, thi)) {
    return unavailable(BdUnavailable::kNoOverlap, "Q = -10 log10(" + std::string(ErrorMetricName(o.metric)) +
                                                      ") ranges " + Format("%.2f", alo) + " .. " + Format("%.2f", ahi) +
                                                      " dB (anchor) and " + Format("%.2f", tlo) + " .. " +
                                                      Format("%.2f", thi) + " dB (\"" + label + "\") do not overlap");
  }
  BdOptions bd;
  bd.anchor_name = CurveName(table, sequence, o.anchor);
  bd.test_name = CurveName(table, sequence, label);
  bd.warn_overlap_below = o.warn_overlap_below;
  auto result = ComputeBdRate(anchor.curve, *curve, ValueKind::kError, o.method, bd);
  if (!result.ok()) return unavailable(BdUnavailable::kRefused, result.status().message());
  cell.result = std::move(result).value();
  return cell;
}

// "!" flags a Q overlap under the threshold only: the rate-axis warnings
// concern BD-quality, which the table does not show (they are in the notes).
std::string CellText(const BdCell& c, double warn_overlap_below) {
  if (!c.ok()) return std::string("n/a (") + BdUnavailableName(c.unavailable) + ")";
  return Format("%+.1f %%", c.result.bd_rate_percent) + Format(" (%.0f %%)", 100 * c.result.overlap_fraction) +
         (c.result.overlap_fraction < warn_overlap_below ? " !" : "");
}

std::string Join(const std::vector<std::string>& items) {
  std::string all;
  for (const std::string& s : items) all += (all.empty() ? "" : ", ") + s;
  return all;
}

}  // namespace

Status CompareOptions::Validate() const {
  if (!(warn_overlap_below >= 0 && warn_overlap_below <= 1))
    return InvalidArgumentError("compare options: warn_overlap_below must be in [0, 1], got " +
                                Format("%g", warn_overlap_below));
  return Status::Ok();
}

const char* BdUnavailableName(BdUnavailable why) {
  switch (why) {
    case BdUnavailable::kNone:
      return "computed";
    case BdUnavailable::kNoOverlap:
      return "no overlap";
    case BdUnavailable::kTooFewPoints:
      return "too few points";
    case BdUnavailable::kNoAnchor:
      return "no anchor points";
    case BdUnavailable::kNoPoints:
      return "no points";
    case BdUnavailable::kMissingFigure:
      return "figure missing";
    case BdUnavailable::kRefused:
      return "curves refused";
  }
  return "unknown";
}

StatusOr<CompareReport> Compare(const ResultsTable& table, const CompareOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  CompareReport report;
  report.source = table.source;
  report.options = options;
  CompareOptions& o = report.options;
  if (o.anchor.empty()) {
    if (!table.anchor)
      return InvalidArgumentError(table.source +
                                  ": no --anchor given and the results' config has no "
                                  "\"anchor\" (labels: " +
                                  Join(table.labels) + ")");
    o.anchor = *table.anchor;
  }
  if (std::find(table.labels.begin(), table.labels.end(), o.anchor) == table.labels.end())
    return InvalidArgumentError(table.source + ": anchor label \"" + o.anchor +
                                "\" has no points (labels: " + Join(table.labels) + ")");
  report.anchor = o.anchor;
  report.sequences = table.sequences;
  for (const std::string& l : table.labels)
    if (l != o.anchor) report.labels.push_back(l);
  if (report.labels.empty())
    return InvalidArgumentError(table.source + ": only the anchor \"" + o.anchor + "\" has points; nothing to compare");

  for (const std::string& seq : report.sequences) {
    const AnchorCurve anchor = LoadAnchor(table, seq, o);
    for (const std::string& label : report.labels) report.cells.push_back(ComputeCell(table, seq, label, anchor, o));
  }
  // Averages only over complete rows of a column: a mean over fewer
  // sequences than another label's would not be comparable with it.
  for (size_t l = 0; l < report.labels.size(); ++l) {
    LabelAverage avg;
    avg.label = report.labels[l];
    std::vector<SequenceBdResult> per_sequence;
    std::string missing;
    for (size_t s = 0; s < report.sequences.size(); ++s) {
      const BdCell& c = report.cell(s, l);
      if (c.ok())
        per_sequence.push_back({c.sequence, c.result});
      else
        missing += (missing.empty() ? "" : ", ") + c.sequence;
    }
    if (!missing.empty()) {
      avg.reason = "n/a on " + missing;
    } else {
      auto a = AverageBdRates(per_sequence);
      if (a.ok()) {
        avg.ok = true;
        avg.average = std::move(a).value();
      } else {
        avg.reason = a.status().message();
      }
    }
    report.averages.push_back(std::move(avg));
  }
  return report;
}

std::string CompareText(const CompareReport& r) {
  const CompareOptions& o = r.options;
  std::string out = "BD-rate against \"" + r.anchor + "\" (" + r.source + ")\n" +
                    "error: " + ErrorMetricName(o.metric) + " (Q = -10 log10(error)), rate: " + RateAxisName(o.rate) +
                    ", fit: " + BdMethodName(o.method) + "\n" +
                    "cells: BD-rate (overlap of the Q ranges); negative = fewer bits than the "
                    "anchor; ! = Q overlap under " +
                    Format("%.0f %%", 100 * o.warn_overlap_below) + "\n\n";
  // Column 0 holds sequence names, then one column per label; cells are
  // ASCII only so byte widths align the columns.
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"sequence"});
  for (const std::string& l : r.labels) rows[0].push_back(l);
  for (size_t s = 0; s < r.sequences.size(); ++s) {
    rows.push_back({r.sequences[s]});
    for (size_t l = 0; l < r.labels.size(); ++l) rows.back().push_back(CellText(r.cell(s, l), o.warn_overlap_below));
  }
  rows.push_back({"average"});
  for (const LabelAverage& a : r.averages)
    rows.back().push_back(a.ok ? Format("%+.1f %%", a.average.bd_rate_percent) : "n/a");
  out += AlignedTable(rows, /*right_align=*/true, /*rule_above_last=*/true);
  std::string notes;
  for (const BdCell& c : r.cells) {
    if (!c.ok()) notes += "  " + c.sequence + " / " + c.label + ": n/a: " + c.reason + "\n";
    for (const std::string& w : c.result.warnings)
      notes += "  " + c.sequence + " / " + c.label + ": warning: " + w + "\n";
  }
  for (const LabelAverage& a : r.averages)
    if (!a.ok) notes += "  average / " + a.label + ": n/a: " + a.reason + "\n";
  if (!notes.empty()) out += "\nnotes:\n" + notes;
  return out;
}

// Full precision for scripts (CI gates); the table rounds to 0.1 %.
FiguresJson ToJson(const CompareReport& r) {
  FiguresJson j;
  j["source"] = r.source;
  j["anchor"] = r.anchor;
  j["metric"] = ErrorMetricName(r.options.metric);
  j["rate"] = RateAxisName(r.options.rate);
  j["method"] = BdMethodName(r.options.method);
  j["quality_axis"] = "-10*log10(error)";
  FiguresJson sequences = FiguresJson::array();
  for (size_t s = 0; s < r.sequences.size(); ++s) {
    FiguresJson results = FiguresJson::array();
    for (size_t l = 0; l < r.labels.size(); ++l) {
      const BdCell& c = r.cell(s, l);
      FiguresJson cell;
      cell["label"] = c.label;
      cell["points"] = c.points;
      if (c.ok()) {
        cell["bd_rate_percent"] = c.result.bd_rate_percent;
        cell["bd_quality"] = c.result.bd_quality;
        cell["overlap_fraction"] = c.result.overlap_fraction;
        cell["rate_overlap_fraction"] = c.result.rate_overlap_fraction;
        cell["warnings"] = c.result.warnings;
      } else {
        cell["unavailable"] = BdUnavailableName(c.unavailable);
        cell["reason"] = c.reason;
      }
      results.push_back(std::move(cell));
    }
    sequences.push_back({{"sequence", r.sequences[s]}, {"results", std::move(results)}});
  }
  j["sequences"] = std::move(sequences);
  FiguresJson averages = FiguresJson::array();
  for (const LabelAverage& a : r.averages) {
    FiguresJson avg;
    avg["label"] = a.label;
    if (a.ok) {
      avg["bd_rate_percent"] = a.average.bd_rate_percent;
      avg["bd_quality"] = a.average.bd_quality;
      avg["sequences"] = a.average.sequences;
    } else {
      avg["unavailable"] = "n/a";
      avg["reason"] = a.reason;
    }
    averages.push_back(std::move(avg));
  }
  j["averages"] = std::move(averages);
  return j;
}

}  // namespace famc
