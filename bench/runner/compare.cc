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

// A compared curve and the curve it is compared with; `namesake` names the
// reference file when that curve is the namesake (against mode; `anchor` is
// then "<namesake>/<label>").
struct Column {
  std::string label;
  std::string anchor;
  std::string namesake;  // "" in anchor mode
};

// The anchor's curve on one sequence, or why there is none (`why` set).
struct AnchorCurve {
  std::vector<RdPoint> curve;
  BdUnavailable why = BdUnavailable::kNone;
  std::string reason;
};

// Its problems (no points, a null metric) make the cell n/a with the
// anchor's reason, before anything of the compared curve is looked at.
AnchorCurve LoadAnchor(const ResultsTable& table, const std::string& sequence, const Column& column,
                       const CompareOptions& o) {
  AnchorCurve a;
  const std::string role = column.namesake.empty() ? "anchor" : "namesake";
  const auto points = table.CurvePoints(sequence, column.anchor);
  if (points.empty()) {
    a.why = column.namesake.empty() ? BdUnavailable::kNoAnchor : BdUnavailable::kNoNamesake;
    a.reason = column.namesake.empty()
                   ? "anchor \"" + column.anchor + "\" has no points on sequence \"" + sequence + "\""
                   : "\"" + column.namesake + "\" has no curve \"" + column.anchor.substr(column.namesake.size() + 1) +
                         "\" on sequence \"" + sequence + "\" (no namesake of \"" + column.label + "\")";
    return a;
  }
  auto curve = CurveOf(points, o.rate, o.metric);
  if (!curve.ok()) {
    a.why = BdUnavailable::kMissingFigure;
    a.reason = role + ": " + curve.status().message();
    return a;
  }
  a.curve = std::move(curve).value();
  if (a.curve.size() < MinPointsFor(o.method)) {
    a.why = BdUnavailable::kTooFewPoints;
    a.reason = role + " \"" + column.anchor + "\" has " + std::to_string(a.curve.size()) + " point(s) on \"" +
               sequence + "\", " + BdMethodName(o.method) + " needs " + std::to_string(MinPointsFor(o.method));
  }
  return a;
}

// The checks run cheapest-first so the reason names the first real cause:
// anchor, then this curve's points, figures, point count, overlap, fit.
BdCell ComputeCell(const ResultsTable& table, const std::string& sequence, const Column& column,
                   const CompareOptions& o) {
  BdCell cell;
  cell.sequence = sequence;
  cell.label = column.label;
  cell.anchor = column.anchor;
  const std::string& label = column.label;
  const auto points = table.CurvePoints(sequence, label);
  cell.points = points.size();
  auto unavailable = [&](BdUnavailable why, std::string reason) {
    cell.unavailable = why;
    cell.reason = std::move(reason);
    return cell;
  };
  const AnchorCurve anchor = LoadAnchor(table, sequence, column, o);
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
    return unavailable(BdUnavailable::kNoOverlap,
                       "Q = -10 log10(" + std::string(ErrorMetricName(o.metric)) + ") ranges " + Format("%.2f", alo) +
                           " .. " + Format("%.2f", ahi) + " dB (\"" + column.anchor + "\") and " + Format("%.2f", tlo) +
                           " .. " + Format("%.2f", thi) + " dB (\"" + label + "\") do not overlap");
  }
  BdOptions bd;
  bd.anchor_name = CurveName(table, sequence, column.anchor);
  bd.test_name = CurveName(table, sequence, label);
  bd.warn_overlap_below = o.warn_overlap_below;
  auto result = ComputeBdRate(anchor.curve, *curve, ValueKind::kError, o.method, bd);
  if (!result.ok()) return unavailable(BdUnavailable::kRefused, result.status().message());
  cell.result = std::move(result).value();
  return cell;
}

// A point's descriptor without the ladder's parameter, which every point of
// a curve has with another value: what the curve's points share.
std::string ShortDescriptor(const ResultPoint& p) {
  const size_t colon = p.descriptor.find(':');
  if (p.swept_key.empty() || colon == std::string::npos) return p.descriptor;
  std::string kept;
  size_t begin = colon + 1;
  while (begin <= p.descriptor.size()) {
    size_t end = p.descriptor.find(',', begin);
    if (end == std::string::npos) end = p.descriptor.size();
    const std::string kv = p.descriptor.substr(begin, end - begin);
    if (kv.substr(0, kv.find('=')) != p.swept_key) kept += (kept.empty() ? "" : ",") + kv;
    begin = end + 1;
  }
  return p.descriptor.substr(0, colon) + (kept.empty() ? "" : ":" + kept) + " (" + p.swept_key + " swept)";
}

// Every distinct short descriptor of a label's points over all sequences.
std::string LabelDescriptors(const ResultsTable& table, const std::string& label) {
  std::vector<std::string> seen;
  for (const ResultPoint& p : table.points) {
    if (p.label != label) continue;
    const std::string d = ShortDescriptor(p);
    if (std::find(seen.begin(), seen.end(), d) == seen.end()) seen.push_back(d);
  }
  std::string all;
  for (const std::string& d : seen) all += (all.empty() ? "" : "; ") + d;
  return all.empty() ? "(no points)" : all;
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

// The report for `columns` of `table`; `r` has source, mode and options set
// (options.rate as asked: the axis used is chosen here).
CompareReport FillReport(const ResultsTable& table, std::vector<Column> columns, CompareReport r) {
  r.rate_basis = ChooseRateAxis(table, r.options.rate);
  r.options.rate = r.rate_basis.axis;
  const CompareOptions& o = r.options;
  r.sequences = table.sequences;
  r.failed = table.failed;
  for (const Column& c : columns) {
    r.labels.push_back(c.label);
    r.anchors.push_back(c.anchor);
    r.descriptors.push_back(LabelDescriptors(table, c.label));
    r.anchor_descriptors.push_back(LabelDescriptors(table, c.anchor));
  }
  for (const std::string& seq : r.sequences)
    for (const Column& c : columns) r.cells.push_back(ComputeCell(table, seq, c, o));
  // Averages only over complete rows of a column: a mean over fewer
  // sequences than another label's would not be comparable with it.
  for (size_t l = 0; l < r.labels.size(); ++l) {
    LabelAverage avg;
    avg.label = r.labels[l];
    std::vector<SequenceBdResult> per_sequence;
    std::string missing;
    for (size_t s = 0; s < r.sequences.size(); ++s) {
      const BdCell& c = r.cell(s, l);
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
    r.averages.push_back(std::move(avg));
  }
  return r;
}

// Against mode: per other run, the reference's labels (a curve the run lost
// is n/a, no points), then the run's own others (n/a, no namesake).
StatusOr<CompareReport> CompareAgainst(const ResultsRuns& runs, const CompareOptions& options) {
  std::vector<std::string> names;
  for (const ResultsRun& run : runs.runs) names.push_back(run.input.name);
  const size_t ref = runs.Find(options.against);
  if (ref == runs.runs.size())
    return InvalidArgumentError("--against " + options.against +
                                ": no results file of that name (names: " + Join(names) + ")");
  std::vector<Column> columns;
  for (size_t r = 0; r < runs.runs.size(); ++r) {
    if (r == ref) continue;
    std::vector<std::string> labels = runs.runs[ref].labels;
    for (const std::string& l : runs.runs[r].labels)
      if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
    for (const std::string& l : labels)
      columns.push_back({runs.CurveLabel(r, l), runs.CurveLabel(ref, l), options.against});
  }
  CompareReport report;
  report.source = runs.table.source;
  report.against = options.against;
  report.options = options;
  report.notes = runs.notes;
  return FillReport(runs.table, std::move(columns), std::move(report));
}

// A legend entry is a list of (what, value) parts: "dct: dct:qAT=12
// (qCoord swept)", or "after/dct: ...; namesake before/dct: ...".
using LegendEntry = std::vector<std::pair<std::string, std::string>>;

// The printed table, shared by the text and Markdown forms: one row per
// compared curve, one column per sequence and the average; column 0 holds
// the curve's name or its key.
struct TableLayout {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<LegendEntry> legend;
};

// Names longer than these become keys, so a table of short sequence
// columns fits kCompareTableWidth: "[3]" for a curve, "s2" for a sequence
// (a cell is at most 22 bytes: "n/a (no anchor points)").
constexpr size_t kMaxCurveName = 24;
constexpr size_t kMaxSequenceName = 22;

TableLayout Layout(const CompareReport& r) {
  const double warn = r.options.warn_overlap_below;
  TableLayout t;
  t.header.push_back("curve");
  if (r.against.empty() && !r.labels.empty()) t.legend.push_back({{"anchor " + r.anchor, r.anchor_descriptors[0]}});
  for (size_t s = 0; s < r.sequences.size(); ++s) {
    const bool keyed = r.sequences[s].size() > kMaxSequenceName;
    t.header.push_back(keyed ? std::string("s").append(std::to_string(s + 1)) : r.sequences[s]);
  }
  t.header.push_back("average");
  for (size_t l = 0; l < r.labels.size(); ++l) {
    const bool keyed = r.labels[l].size() > kMaxCurveName;
    const std::string key = keyed ? std::string("[").append(std::to_string(l + 1)).append("]") : r.labels[l];
    std::vector<std::string> row = {key};
    for (size_t s = 0; s < r.sequences.size(); ++s) row.push_back(CellText(r.cell(s, l), warn));
    const LabelAverage& a = r.averages[l];
    row.push_back(a.ok ? Format("%+.1f %%", a.average.bd_rate_percent) : "n/a");
    t.rows.push_back(std::move(row));
    LegendEntry entry = {{(keyed ? key + " = " : "") + r.labels[l], r.descriptors[l]}};
    // A namesake made with other parameters is the first thing to know
    // about a BD-rate between two builds.
    if (!r.against.empty() && r.anchor_descriptors[l] != r.descriptors[l])
      entry.push_back({"namesake " + r.anchors[l], r.anchor_descriptors[l]});
    t.legend.push_back(std::move(entry));
  }
  for (size_t s = 0; s < r.sequences.size(); ++s)
    if (r.sequences[s].size() > kMaxSequenceName) t.legend.push_back({{t.header[s + 1], r.sequences[s]}});
  return t;
}

// The column blocks of a table whose columns are `widths` wide, printed with
// `gap` bytes between columns and `edges` bytes around a row: column 0 in
// every block, then as many of the next columns as fit `max_width`.
std::vector<std::vector<size_t>> ColumnBlocks(const std::vector<size_t>& widths, size_t gap, size_t edges,
                                              size_t max_width) {
  std::vector<std::vector<size_t>> blocks;
  size_t used = max_width;  // forces a first block
  for (size_t c = 1; c < widths.size(); ++c) {
    if (blocks.empty() || used + gap + widths[c] > max_width) {
      blocks.push_back({0});
      used = edges + widths[0];
    }
    blocks.back().push_back(c);
    used += gap + widths[c];
  }
  return blocks;
}

std::vector<size_t> ColumnWidths(const TableLayout& t) {
  std::vector<size_t> w(t.header.size(), 0);
  for (size_t c = 0; c < t.header.size(); ++c) w[c] = t.header[c].size();
  for (const auto& row : t.rows)
    for (size_t c = 0; c < row.size(); ++c) w[c] = std::max(w[c], row[c].size());
  return w;
}

std::vector<std::string> Pick(const std::vector<std::string>& row, const std::vector<size_t>& columns) {
  std::vector<std::string> out;
  for (size_t c : columns) out.push_back(row[c]);
  return out;
}

// The explanation of the cells, shared by the text and Markdown forms.
std::string CellsLine(const CompareReport& r, bool markdown) {
  return std::string("cells: BD-rate (overlap of the Q ranges); negative = fewer bits than ") +
         (r.against.empty() ? "the anchor" : "the namesake") + ";" + (markdown ? " " : "\n") + "! = Q overlap under " +
         Format("%.0f %%", 100 * r.options.warn_overlap_below);
}

std::string Title(const CompareReport& r) {
  return r.against.empty() ? "BD-rate against \"" + r.anchor + "\""
                           : "BD-rate of every curve against its namesake in \"" + r.against + "\"";
}

std::string AxesLine(const CompareReport& r) {
  const CompareOptions& o = r.options;
  return std::string("error: ") + ErrorMetricName(o.metric) +
         " (Q = -10 log10(error)), rate: " + r.rate_basis.Describe() + ", fit: " + BdMethodName(o.method);
}

// The title of the failed points' list (only when there are any); capital
// in Markdown, like its other titles.
std::string FailedTitle(bool markdown) {
  return std::string(markdown ? "Failed" : "failed") + " points (in no curve: their runs failed):";
}

// The notes under the table: inputs, then every n/a cell and warning.
std::vector<std::string> Notes(const CompareReport& r) {
  std::vector<std::string> notes = r.notes;
  for (const BdCell& c : r.cells) {
    if (!c.ok()) notes.push_back(c.sequence + " / " + c.label + ": n/a: " + c.reason);
    for (const std::string& w : c.result.warnings) notes.push_back(c.sequence + " / " + c.label + ": warning: " + w);
  }
  for (const LabelAverage& a : r.averages)
    if (!a.ok) notes.push_back("average / " + a.label + ": n/a: " + a.reason);
  return notes;
}

// Markdown: '|' would end a cell.
std::string MdEscape(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// A code span that survives backticks in the text.
std::string MdCode(const std::string& text) {
  return text.find('`') == std::string::npos ? "`" + text + "`" : "`` " + text + " ``";
}

}  // namespace

Status CompareOptions::Validate() const {
  if (!(warn_overlap_below >= 0 && warn_overlap_below <= 1))
    return InvalidArgumentError("compare options: warn_overlap_below must be in [0, 1], got " +
                                Format("%g", warn_overlap_below));
  if (!anchor.empty() && !against.empty())
    return InvalidArgumentError("compare options: --anchor " + anchor + " and --against " + against +
                                " exclude each other (one anchor curve, or every curve against its namesake)");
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
    case BdUnavailable::kNoNamesake:
      return "no namesake";
    case BdUnavailable::kNoPoints:
      return "no points";
    case BdUnavailable::kMissingFigure:
      return "figure missing";
    case BdUnavailable::kRefused:
      return "curves refused";
  }
  return "unknown";
}

std::string RateBasis::Describe() const {
  if (!switched()) return RateAxisName(axis);
  return std::string(RateAxisName(axis)) + " (every curve, instead of " + RateAxisName(requested) + ": " + reason + ")";
}

RateBasis ChooseRateAxis(std::span<const ResultsTable* const> tables, RateAxis requested) {
  RateBasis basis;
  basis.axis = basis.requested = requested;
  if (CountsFrame0(requested)) return basis;
  // The curves without a frame-0 byte count, once each: "external 'x'".
  std::vector<std::string> unknown;
  for (const ResultsTable* t : tables)
    for (const ResultPoint& p : t->points) {
      const std::string curve = p.coder + " '" + p.label + "'";
      if (!p.frame0_known && std::find(unknown.begin(), unknown.end(), curve) == unknown.end())
        unknown.push_back(curve);
    }
  if (unknown.empty()) return basis;
  basis.axis = WithFrame0(requested);
  constexpr size_t kNamed = 3;  // the curves named in the reason; the others counted
  std::string names;
  for (size_t i = 0; i < unknown.size() && i < kNamed; ++i)
    names += (i == 0 ? "" : i + 1 == unknown.size() ? " and " : ", ") + unknown[i];
  if (unknown.size() > kNamed) names += " and " + std::to_string(unknown.size() - kNamed) + " more";
  basis.reason = unknown.size() == 1 ? "the frame-0 share of " + names + " is unknown"
                                     : "the frame-0 shares of " + names + " are unknown";
  return basis;
}

RateBasis ChooseRateAxis(const ResultsTable& table, RateAxis requested) {
  const ResultsTable* tables[] = {&table};
  return ChooseRateAxis(tables, requested);
}

StatusOr<CompareReport> Compare(const ResultsTable& table, const CompareOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  if (!options.against.empty())
    return InvalidArgumentError(table.source + ": --against " + options.against +
                                " needs two or more results files (NAME=PATH ...)");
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
  std::vector<Column> columns;
  for (const std::string& l : table.labels)
    if (l != o.anchor) columns.push_back({l, o.anchor, ""});
  if (columns.empty())
    return InvalidArgumentError(table.source + ": only the anchor \"" + o.anchor + "\" has points; nothing to compare");
  return FillReport(table, std::move(columns), std::move(report));
}

StatusOr<CompareReport> CompareRuns(const ResultsRuns& runs, const CompareOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  if (runs.runs.size() < 2 || !options.anchor.empty()) {
    ASSIGN_OR_RETURN(CompareReport report, Compare(runs.table, options));
    report.notes = runs.notes;
    return report;
  }
  CompareOptions o = options;
  if (o.against.empty()) o.against = runs.runs.front().input.name;
  return CompareAgainst(runs, o);
}

std::string CompareText(const CompareReport& r) {
  std::string out = Title(r) + " (" + r.source + ")\n" + AxesLine(r) + "\n" + CellsLine(r, false) + "\n";
  const TableLayout t = Layout(r);
  const std::vector<size_t> widths = ColumnWidths(t);
  // AlignedTable: columns two spaces apart, nothing around a row.
  for (const std::vector<size_t>& block : ColumnBlocks(widths, 2, 0, kCompareTableWidth)) {
    std::vector<std::vector<std::string>> rows = {Pick(t.header, block)};
    for (const auto& row : t.rows) rows.push_back(Pick(row, block));
    out.append("\n").append(AlignedTable(rows, /*right_align=*/true, /*rule_above_last=*/false));
  }
  out += "\nlegend (descriptors without the swept parameter):\n";
  for (const LegendEntry& entry : t.legend) {
    std::string line;
    for (const auto& [what, value] : entry) line += (line.empty() ? "" : "; ") + what + ": " + value;
    out += "  " + line + "\n";
  }
  const std::vector<std::string> notes = Notes(r);
  if (!notes.empty()) {
    out += "\nnotes:\n";
    for (const std::string& n : notes) out += "  " + n + "\n";
  }
  const std::vector<std::string> failed = FailedPointLines(r.failed);
  if (!failed.empty()) {
    out += "\n" + FailedTitle(false) + "\n";
    for (const std::string& line : failed) out += "  " + line + "\n";
  }
  return out;
}

std::string CompareMarkdown(const CompareReport& r) {
  std::string out = "**" + MdEscape(Title(r)) + "** (" + MdEscape(r.source) + ")\n\n" + AxesLine(r) + "; " +
                    CellsLine(r, true) + ".\n";
  TableLayout t = Layout(r);
  for (std::string& cell : t.header) cell = MdEscape(cell);
  for (auto& row : t.rows)
    for (std::string& cell : row) cell = MdEscape(cell);
  const std::vector<size_t> widths = ColumnWidths(t);
  // "| a | b |": 3 bytes between columns, 4 around a row.
  for (const std::vector<size_t>& block : ColumnBlocks(widths, 3, 4, kCompareTableWidth)) {
    auto line = [&](const std::vector<std::string>& row) {
      std::string text = "|";
      for (size_t k = 0; k < block.size(); ++k) {
        const std::string& cell = row[block[k]];
        const std::string fill(widths[block[k]] - cell.size(), ' ');
        text.append(" ").append(k == 0 ? cell + fill : fill + cell).append(" |");
      }
      return text + "\n";
    };
    out.append("\n").append(line(t.header)).append("|");
    for (size_t k = 0; k < block.size(); ++k) {
      const std::string dashes(widths[block[k]] + 1, '-');
      out += (k == 0 ? ":" + dashes : dashes + ":") + "|";
    }
    out += "\n";
    for (const auto& row : t.rows) out += line(row);
  }
  out += "\nLegend (descriptors without the swept parameter):\n\n";
  for (const LegendEntry& entry : t.legend) {
    std::string line;
    for (const auto& [what, value] : entry) line += (line.empty() ? "" : "; ") + what + ": " + MdCode(value);
    out += "- " + line + "\n";
  }
  const std::vector<std::string> notes = Notes(r);
  if (!notes.empty()) {
    out += "\nNotes:\n\n";
    for (const std::string& n : notes) out += "- " + MdEscape(n) + "\n";
  }
  const std::vector<std::string> failed = FailedPointLines(r.failed);
  if (!failed.empty()) {
    out += "\n" + FailedTitle(true) + "\n\n";
    // A file's line, then its points ("  "-indented) as a nested list.
    for (const std::string& line : failed)
      out += line.starts_with("  ") ? "  - " + MdEscape(line.substr(2)) + "\n" : "- " + MdEscape(line) + "\n";
  }
  return out;
}

// Full precision for scripts (CI gates); the table rounds to 0.1 %.
FiguresJson ToJson(const CompareReport& r) {
  FiguresJson j;
  j["mode"] = r.against.empty() ? "anchor" : "against";
  j["source"] = r.source;
  j["anchor"] = r.against.empty() ? FiguresJson(r.anchor) : FiguresJson(nullptr);
  j["against"] = r.against.empty() ? FiguresJson(nullptr) : FiguresJson(r.against);
  j["metric"] = ErrorMetricName(r.options.metric);
  j["rate"] = RateAxisName(r.options.rate);
  if (r.rate_basis.switched()) {
    j["rate_requested"] = RateAxisName(r.rate_basis.requested);
    j["rate_note"] = r.rate_basis.Describe();
  }
  j["method"] = BdMethodName(r.options.method);
  j["quality_axis"] = "-10*log10(error)";
  FiguresJson curves = FiguresJson::array();
  for (size_t l = 0; l < r.labels.size(); ++l)
    curves.push_back({{"label", r.labels[l]},
                      {"descriptor", r.descriptors[l]},
                      {"anchor", r.anchors[l]},
                      {"anchor_descriptor", r.anchor_descriptors[l]}});
  j["curves"] = std::move(curves);
  FiguresJson sequences = FiguresJson::array();
  for (size_t s = 0; s < r.sequences.size(); ++s) {
    FiguresJson results = FiguresJson::array();
    for (size_t l = 0; l < r.labels.size(); ++l) {
      const BdCell& c = r.cell(s, l);
      FiguresJson cell;
      cell["label"] = c.label;
      cell["anchor"] = c.anchor;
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
  j["notes"] = r.notes;
  if (!r.failed.empty()) j["failed_points"] = FailedPointsJson(r.failed);
  return j;
}

}  // namespace famc
