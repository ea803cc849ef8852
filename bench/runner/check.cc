#include "bench/runner/check.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "bench/runner/compare.h"
#include "bench/runner/json_text.h"
#include "codec/core/file_io.h"

namespace famc {
namespace {

using Json = FiguresJson;

constexpr const char* kImprovementHint = "improvement? regenerate the reference";

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Typed accessors of the tolerance file: a wrong type names the key.
StatusOr<double> TolNumber(const Json& v, const std::string& where) {
  if (!v.is_number()) return InvalidArgumentError(where + ": expected a number, got " + v.type_name());
  return v.get<double>();
}

StatusOr<std::string> TolString(const Json& v, const std::string& where) {
  if (!v.is_string()) return InvalidArgumentError(where + ": expected a string, got " + v.type_name());
  return v.get<std::string>();
}

// The figure of a point under `group.key`: a number, null (not computed), or
// absent; anything else was refused by the reader or is reported here.
struct Figure {
  bool present = false;  // a number
  double value = 0;
};

Figure FigureOf(const ResultPoint& p, const char* group, const char* key) {
  Figure f;
  const auto g = p.json.find(group);
  if (g == p.json.end() || !g->is_object()) return f;
  const auto it = g->find(key);
  if (it == g->end() || !it->is_number()) return f;
  f.present = true;
  f.value = it->get<double>();
  return f;
}

// The failed point of `table` with this identity, or nullptr.
const FailedResultPoint* FindFailed(const ResultsTable& table, const std::string& sequence,
                                    const std::string& descriptor) {
  for (const FailedResultPoint& p : table.failed)
    if (p.sequence == sequence && p.descriptor == descriptor) return &p;
  return nullptr;
}

// Compares one figure both ways (STYLE.md lesson 11).
void CheckRelative(const ResultPoint& ref, const ResultPoint& now, const char* group, const char* key, double tolerance,
                   CheckReport* report) {
  const Figure r = FigureOf(ref, group, key);
  const Figure n = FigureOf(now, group, key);
  CheckFailure f{ref.sequence,
                 ref.descriptor,
                 std::string(group) + "." + key,
                 r.present ? Format("%.6g", r.value) : "null",
                 n.present ? Format("%.6g", n.value) : "null",
                 "",
                 "+-" + Format("%.2f %%", 100 * tolerance),
                 ""};
  if (!r.present && !n.present) return;  // not computed in either (e.g. da_surface)
  if (r.present != n.present) {
    f.hint = "computed in one file only";
    f.reference_value = r.present ? r.value : f.reference_value;
    f.new_value = n.present ? n.value : f.new_value;
    report->failures.push_back(std::move(f));
    return;
  }
  // A reference of 0 (lossless, none coder) admits only 0: any ratio is infinite.
  const double change = r.value == 0 ? (n.value == 0 ? 0 : INFINITY) : n.value / r.value - 1;
  if (std::fabs(change) <= tolerance) return;
  f.change = std::isfinite(change) ? Format("%+.2f %%", 100 * change) : "inf";
  f.hint = change > 0 ? "regression" : kImprovementHint;
  f.reference_value = r.value;
  f.new_value = n.value;
  f.change_value = change;
  f.limit_value = tolerance;
  f.unit = "fraction";
  report->failures.push_back(std::move(f));
}

// BD-rates go through Compare() with the reference's anchor on both files,
// so the gate and the published table compute the same number. Cells the
// reference cannot compute (no overlap, one point) constrain nothing.
void CheckBdRates(const ResultsTable& now, const ResultsTable& reference, const CheckTolerances& t,
                  CheckReport* report) {
  const std::optional<std::string> anchor = reference.anchor ? reference.anchor : now.anchor;
  if (!anchor) {
    report->notes.push_back("BD-rates not checked: neither file's config names an anchor");
    return;
  }
  // One rate axis for both files, so that the two BD-rates of a cell count
  // the same bytes even when only one file has points without frame 0.
  const ResultsTable* both[] = {&now, &reference};
  const RateBasis basis = ChooseRateAxis(both, t.bd_rate_axis);
  if (basis.switched()) report->notes.push_back("BD-rates on " + basis.Describe());
  CompareOptions o;
  o.anchor = *anchor;
  o.metric = t.bd_metric;
  o.rate = basis.axis;
  o.method = t.bd_method;
  auto ref = Compare(reference, o);
  if (!ref.ok()) {
    report->notes.push_back("BD-rates not checked: " + ref.status().message());
    return;
  }
  auto cur = Compare(now, o);
  const std::string figure = std::string("bd_rate.") + ErrorMetricName(t.bd_metric);
  const std::string limit = "<= " + Format("%+.2f pp", t.bd_rate_margin_pct);
  for (const BdCell& rc : ref->cells) {
    if (!rc.ok()) continue;  // nothing to keep
    ++report->bd_rates_checked;
    CheckFailure f{rc.sequence, rc.label + " vs " + *anchor,
                   figure,      Format("%+.3f %%", rc.result.bd_rate_percent),
                   "n/a",       "",
                   limit,       ""};
    f.reference_value = rc.result.bd_rate_percent;
    f.limit_value = t.bd_rate_margin_pct;
    f.unit = "pp";
    const BdCell* nc = nullptr;
    if (cur.ok()) {
      for (const BdCell& c : cur->cells)
        if (c.sequence == rc.sequence && c.label == rc.label) nc = &c;
    }
    if (nc == nullptr || !nc->ok()) {
      f.hint = "NEW cannot compute it: " + (nc         ? nc->reason
                                            : cur.ok() ? "label or sequence missing"
                                                       : cur.status().message());
      report->failures.push_back(std::move(f));
      continue;
    }
    const double delta = nc->result.bd_rate_percent - rc.result.bd_rate_percent;
    if (delta <= t.bd_rate_margin_pct) continue;
    f.value = Format("%+.3f %%", nc->result.bd_rate_percent);
    f.change = Format("%+.2f pp", delta);
    f.new_value = nc->result.bd_rate_percent;
    f.change_value = delta;
    f.hint = "regression";
    report->failures.push_back(std::move(f));
  }
}

}  // namespace

Status CheckTolerances::Validate() const {
  auto bad = [](const char* key, double v, const char* range) {
    return InvalidArgumentError(std::string("tolerances: ") + key + " = " + Format("%g", v) + " must be in " + range);
  };
  if (!(bytes_rel >= 0 && bytes_rel < 1)) return bad("bytes_rel", bytes_rel, "[0, 1)");
  if (!(distortion_rel >= 0 && distortion_rel < 1)) return bad("distortion_rel", distortion_rel, "[0, 1)");
  if (!(bd_rate_margin_pct >= 0 && std::isfinite(bd_rate_margin_pct)))
    return bad("bd_rate_margin_pct", bd_rate_margin_pct, "[0, inf)");
  std::set<ErrorMetric> seen;
  for (ErrorMetric m : distortion_metrics)
    if (!seen.insert(m).second)
      return InvalidArgumentError(std::string("tolerances: distortion_metrics lists \"") + ErrorMetricName(m) +
                                  "\" twice");
  return Status::Ok();
}

// Keys are parsed one by one (no schema library) so an unknown or mistyped
// key is an error naming it: a typo must not silently keep a default.
StatusOr<CheckTolerances> ParseTolerances(const std::string& text, const std::string& source) {
  ASSIGN_OR_RETURN(const Json root, ParseJsonText(text, source));
  if (!root.is_object()) return InvalidArgumentError(source + ": expected a JSON object, got " + root.type_name());
  CheckTolerances t;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string& key = it.key();
    const std::string where = source + ": " + key;
    const Json& v = it.value();
    if (key == "bytes_rel") {
      ASSIGN_OR_RETURN(t.bytes_rel, TolNumber(v, where));
    } else if (key == "distortion_rel") {
      ASSIGN_OR_RETURN(t.distortion_rel, TolNumber(v, where));
    } else if (key == "bd_rate_margin_pct") {
      ASSIGN_OR_RETURN(t.bd_rate_margin_pct, TolNumber(v, where));
    } else if (key == "require_all_points") {
      if (!v.is_boolean()) return InvalidArgumentError(where + ": expected true or false, got " + v.type_name());
      t.require_all_points = v.get<bool>();
    } else if (key == "distortion_metrics") {
      if (!v.is_array())
        return InvalidArgumentError(where + ": expected an array of metric names, got " + v.type_name());
      t.distortion_metrics.clear();
      for (size_t i = 0; i < v.size(); ++i) {
        const std::string at = where + "[" + std::to_string(i) + "]";
        ASSIGN_OR_RETURN(const std::string name, TolString(v[i], at));
        auto m = ParseErrorMetric(name);
        if (!m.ok()) return m.status().WithPrefix(at);
        t.distortion_metrics.push_back(*m);
      }
    } else if (key == "bd_metric" || key == "bd_rate_axis" || key == "bd_method") {
      ASSIGN_OR_RETURN(const std::string name, TolString(v, where));
      Status s = Status::Ok();
      if (key == "bd_metric") {
        auto m = ParseErrorMetric(name);
        if (m.ok()) t.bd_metric = *m;
        s = m.status();
      } else if (key == "bd_rate_axis") {
        auto a = ParseRateAxis(name);
        if (a.ok()) t.bd_rate_axis = *a;
        s = a.status();
      } else {
        auto m = ParseBdMethod(name);
        if (m.ok()) t.bd_method = *m;
        s = m.status();
      }
      if (!s.ok()) return s.WithPrefix(where);
    } else {
      return InvalidArgumentError(where +
                                  ": unknown tolerance key (known: bytes_rel, distortion_rel, "
                                  "distortion_metrics, bd_rate_margin_pct, require_all_points, "
                                  "bd_metric, bd_rate_axis, bd_method)");
    }
  }
  RETURN_IF_ERROR(t.Validate().WithPrefix(source));
  return t;
}

StatusOr<CheckTolerances> ReadTolerances(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseTolerances(std::string(bytes.begin(), bytes.end()), path);
}

FiguresJson TolerancesJson(const CheckTolerances& t) {
  Json j;
  j["bytes_rel"] = t.bytes_rel;
  j["distortion_rel"] = t.distortion_rel;
  Json metrics = Json::array();
  for (ErrorMetric m : t.distortion_metrics) metrics.push_back(ErrorMetricName(m));
  j["distortion_metrics"] = std::move(metrics);
  j["bd_rate_margin_pct"] = t.bd_rate_margin_pct;
  j["require_all_points"] = t.require_all_points;
  j["bd_metric"] = ErrorMetricName(t.bd_metric);
  j["bd_rate_axis"] = RateAxisName(t.bd_rate_axis);
  j["bd_method"] = BdMethodName(t.bd_method);
  return j;
}

StatusOr<CheckReport> Check(const ResultsTable& now, const ResultsTable& reference, const CheckTolerances& tolerances) {
  RETURN_IF_ERROR(tolerances.Validate());
  CheckReport report;
  report.new_source = now.source;
  report.reference_source = reference.source;
  report.tolerances = tolerances;

  // Figures of different inputs are not comparable: a changed input hash
  // (another frame range, re-fetched data) fails before any figure does.
  for (size_t i = 0; i < reference.sequences.size(); ++i) {
    for (size_t j = 0; j < now.sequences.size(); ++j) {
      const std::string& a = reference.input_sha256[i];
      const std::string& b = now.input_sha256[j];
      if (now.sequences[j] == reference.sequences[i] && !a.empty() && !b.empty() && a != b)
        report.failures.push_back({reference.sequences[i], "(sequence)", "input_sha256", a.substr(0, 12) + "..",
                                   b.substr(0, 12) + "..", "", "equal",
                                   "different input data: regenerate the reference"});
    }
  }
  for (const ResultPoint& ref : reference.points) {
    const ResultPoint* cur = now.Find(ref.sequence, ref.descriptor);
    if (cur == nullptr) {
      // A point NEW holds as failed is missing too, and its message says why.
      const FailedResultPoint* failed = FindFailed(now, ref.sequence, ref.descriptor);
      const std::string why = failed ? "its run failed: " + FirstLine(failed->message) : "the sweep did not produce it";
      if (tolerances.require_all_points)
        report.failures.push_back({ref.sequence, ref.descriptor, "point", "present", failed ? "failed" : "missing", "",
                                   "require_all_points", why});
      else
        report.notes.push_back("not in NEW (require_all_points is false): " + ref.sequence + " " + ref.descriptor +
                               (failed ? " (" + why + ")" : ""));
      continue;
    }
    ++report.points_checked;
    CheckRelative(ref, *cur, "rate", "bytes", tolerances.bytes_rel, &report);
    for (ErrorMetric m : tolerances.distortion_metrics)
      CheckRelative(ref, *cur, "distortion", ErrorMetricName(m), tolerances.distortion_rel, &report);
  }
  // New points (a ladder grew) are not failures, but say they went unchecked.
  size_t only_new = 0;
  for (const ResultPoint& p : now.points) only_new += reference.Find(p.sequence, p.descriptor) == nullptr;
  if (only_new)
    report.notes.push_back(std::to_string(only_new) + " point(s) of NEW are not in the reference (not checked)");
  CheckBdRates(now, reference, tolerances, &report);
  // Named by role: NEW and the reference may be one file.
  for (const auto& [role, table] :
       {std::pair<const char*, const ResultsTable*>{"NEW ", &now}, {"reference ", &reference}})
    for (FailedResultPoint p : table->failed) {
      p.file = role + p.file;
      report.failed.push_back(std::move(p));
    }
  return report;
}

// The one-line summary is what CI logs show on success; on failure the
// table lists every failed check so one run shows all that moved.
std::string CheckText(const CheckReport& r) {
  std::string out;
  const std::string counts =
      "checked " + std::to_string(r.points_checked) + " points, " + std::to_string(r.bd_rates_checked) + " BD-rates";
  if (r.ok()) {
    out = counts + ": all within tolerances\n";
  } else {
    std::vector<std::vector<std::string>> rows = {
        {"sequence", "point", "figure", "reference", "new", "change", "limit", "hint"}};
    for (const CheckFailure& f : r.failures)
      rows.push_back({f.sequence, f.point, f.figure, f.reference, f.value, f.change, f.limit, f.hint});
    out = "famcbench check: " + r.new_source + " against " + r.reference_source + "\n\n" +
          AlignedTable(rows, /*right_align=*/false, /*rule_above_last=*/false) + "\n" + counts + ": " +
          std::to_string(r.failures.size()) + " check(s) failed\n";
  }
  for (const std::string& n : r.notes) out += "note: " + n + "\n";
  const std::vector<std::string> failed = FailedPointLines(r.failed);
  if (!failed.empty()) {
    out += "failed points (not measured, so not checked; a reference point among them fails above):\n";
    for (const std::string& line : failed) out += "  " + line + "\n";
  }
  return out;
}

CheckExit CheckExitOf(const StatusOr<CheckReport>& report) {
  if (!report.ok())
    return report.status().code() == StatusCode::kInternal ? CheckExit::kInternalError : CheckExit::kBadInput;
  return report->ok() ? CheckExit::kPassed : CheckExit::kRegression;
}

FiguresJson CheckJson(const CheckReport& r) {
  // NaN becomes null through FiguresJson, so "no number" needs no branch.
  Json j;
  j["new"] = r.new_source;
  j["reference"] = r.reference_source;
  j["ok"] = r.ok();
  j["exit_status"] = static_cast<int>(r.ok() ? CheckExit::kPassed : CheckExit::kRegression);
  j["points_checked"] = r.points_checked;
  j["bd_rates_checked"] = r.bd_rates_checked;
  j["tolerances"] = TolerancesJson(r.tolerances);
  Json failures = Json::array();
  for (const CheckFailure& f : r.failures) {
    Json one;
    one["sequence"] = f.sequence;
    one["point"] = f.point;
    one["figure"] = f.figure;
    one["reference"] = f.reference_value;
    one["new"] = f.new_value;
    one["change"] = f.change_value;
    one["limit"] = f.limit_value;
    one["unit"] = f.unit.empty() ? Json(nullptr) : Json(f.unit);
    one["hint"] = f.hint;
    one["reference_text"] = f.reference;
    one["new_text"] = f.value;
    one["change_text"] = f.change;
    one["limit_text"] = f.limit;
    failures.push_back(std::move(one));
  }
  j["failures"] = std::move(failures);
  j["notes"] = r.notes;
  if (!r.failed.empty()) j["failed_points"] = FailedPointsJson(r.failed);
  return j;
}

}  // namespace famc
