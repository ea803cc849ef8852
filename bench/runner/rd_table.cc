#include "bench/runner/rd_table.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "bench/runner/json_text.h"
#include "bench/runner/results.h"
#include "codec/core/file_io.h"

// The reader validates only what compare/check/plots use, so a results file
// of a newer runner that adds fields still reads; everything it does check
// fails with the file and JSON path, never with a nlohmann exception.
namespace famc {
namespace {

using Json = FiguresJson;

constexpr RateAxis kRateAxes[] = {RateAxis::kKbps,
                                  RateAxis::kBpvf,
                                  RateAxis::kBytes,
                                  RateAxis::kKbps1000,
                                  RateAxis::kKbpsWithFrame0,
                                  RateAxis::kBpvfWithFrame0,
                                  RateAxis::kKbps1000WithFrame0};
// The rate figures every point must have (files of every version do); the
// other axes are read when present.
constexpr RateAxis kRequiredRateAxes[] = {RateAxis::kKbps, RateAxis::kBpvf, RateAxis::kBytes};
constexpr ErrorMetric kErrorMetrics[] = {ErrorMetric::kDaVertex, ErrorMetric::kKg, ErrorMetric::kKgVertexMean,
                                         ErrorMetric::kRmseRel, ErrorMetric::kDaSurface};

// "string", "number", ... as nlohmann names them, for "expected X, got Y".
std::string TypeOf(const Json& j) { return j.type_name(); }

// "<where>.<key>", or "<file>: <key>" at the top level (where = "<file>: ").
std::string Child(const std::string& where, const char* key) {
  return where.ends_with(": ") ? where + key : where + "." + key;
}

Status Expect(bool ok, const std::string& where, const char* expected, const Json& got) {
  if (ok) return Status::Ok();
  return InvalidArgumentError(where + ": expected " + expected + ", got " + TypeOf(got));
}

StatusOr<std::string> StringAt(const Json& obj, const char* key, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return InvalidArgumentError(Child(where, key) + ": missing");
  RETURN_IF_ERROR(Expect(it->is_string(), Child(where, key), "a string", *it));
  return it->get<std::string>();
}

StatusOr<const Json*> ObjectAt(const Json& obj, const char* key, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return InvalidArgumentError(Child(where, key) + ": missing");
  RETURN_IF_ERROR(Expect(it->is_object(), Child(where, key), "an object", *it));
  return &*it;
}

// The strings that name a point and its curve, alike in the entries of
// "points" and "failed_points": sequence, label, coder, descriptor.
template <class Point>
Status ParseNames(const Json& j, const std::string& where, Point* p) {
  RETURN_IF_ERROR(Expect(j.is_object(), where, "an object", j));
  for (const auto& [key, field] : {std::pair<const char*, std::string*>{"sequence", &p->sequence},
                                   {"label", &p->label},
                                   {"coder", &p->coder},
                                   {"descriptor", &p->descriptor}}) {
    ASSIGN_OR_RETURN(*field, StringAt(j, key, where));
  }
  return Status::Ok();
}

// One entry of "points"; `where` is "<file>: points[<i>]" and prefixes every
// message, so the user can jump to the point in the file.
StatusOr<ResultPoint> ParsePoint(const Json& j, const std::string& where) {
  ResultPoint p;
  p.source = where;
  RETURN_IF_ERROR(ParseNames(j, where, &p));
  // "swept" is null for a coder without a ladder (one point, e.g. none).
  const auto swept = j.find("swept");
  if (swept != j.end() && !swept->is_null()) {
    RETURN_IF_ERROR(Expect(swept->is_object(), where + ".swept", "null or an object", *swept));
    ASSIGN_OR_RETURN(p.swept_key, StringAt(*swept, "key", where + ".swept"));
    const auto value = swept->find("value");
    if (value == swept->end()) return InvalidArgumentError(where + ".swept.value: missing");
    RETURN_IF_ERROR(Expect(value->is_number(), where + ".swept.value", "a number", *value));
    p.swept_value = value->get<double>();
  }
  // Figures the analysis reads: a rate must be a number, or null where the
  // sweep could not compute it (without frame 0, when its bytes are
  // unknown); a metric a number or null (not computed), so a wrong type is an
  // error here, not an n/a later.
  ASSIGN_OR_RETURN(const Json* rate, ObjectAt(j, "rate", where));
  for (RateAxis a : kRequiredRateAxes)
    if (!rate->contains(RateAxisName(a))) return InvalidArgumentError(where + ".rate." + RateAxisName(a) + ": missing");
  for (RateAxis a : kRateAxes) {
    const auto it = rate->find(RateAxisName(a));
    if (it != rate->end())
      RETURN_IF_ERROR(Expect(it->is_number() || (it->is_null() && a != RateAxis::kBytes),
                             where + ".rate." + RateAxisName(a),
                             a == RateAxis::kBytes ? "a number" : "a number or null", *it));
  }
  const auto frame0_known = rate->find("frame0_known");
  if (frame0_known != rate->end()) {
    RETURN_IF_ERROR(Expect(frame0_known->is_boolean(), where + ".rate.frame0_known", "true or false", *frame0_known));
    p.frame0_known = frame0_known->get<bool>();
  }
  ASSIGN_OR_RETURN(const Json* distortion, ObjectAt(j, "distortion", where));
  for (ErrorMetric m : kErrorMetrics) {
    const auto it = distortion->find(ErrorMetricName(m));
    if (it != distortion->end())
      RETURN_IF_ERROR(Expect(it->is_number() || it->is_null(), where + ".distortion." + ErrorMetricName(m),
                             "a number or null", *it));
  }
  p.json = j;
  return p;
}

// One entry of "failed_points" (`where` is "<file>: failed_points[<i>]").
StatusOr<FailedResultPoint> ParseFailedPoint(const Json& j, const std::string& where, const std::string& file) {
  FailedResultPoint p;
  p.file = file;
  RETURN_IF_ERROR(ParseNames(j, where, &p));
  ASSIGN_OR_RETURN(p.message, StringAt(j, "message", where));
  return p;
}

// A figure read at analysis time. Null is legal in a file (a metric the sweep
// was not asked for) but not as a curve value, hence the hint.
StatusOr<double> NumberAt(const ResultPoint& point, const char* group, const char* key) {
  const std::string where = point.source + "." + group + "." + key;
  const Json& obj = point.json.at(group);  // ParsePoint checked the groups exist
  const auto it = obj.find(key);
  if (it == obj.end()) return InvalidArgumentError(where + ": missing");
  if (it->is_null()) {
    const std::string_view k = key;
    const char* hint = k == "da_surface" ? "; set metrics.surface in the config)"
                       : std::string_view(group) == "rate" && !point.frame0_known
                           ? "; the frame-0 bytes of this point are unknown: use the rate with frame 0, "
                             "e.g. kbps_with_frame0)"
                           : ")";
    return InvalidArgumentError(where + ": null (not computed by the sweep" + hint);
  }
  RETURN_IF_ERROR(Expect(it->is_number(), where, "a number", *it));
  const double v = it->get<double>();
  if (!std::isfinite(v)) return InvalidArgumentError(where + ": not finite");
  return v;
}

// The failed points grouped by file, files in order of first appearance.
std::vector<std::pair<std::string, std::vector<const FailedResultPoint*>>> FailedByFile(
    std::span<const FailedResultPoint> failed) {
  std::vector<std::pair<std::string, std::vector<const FailedResultPoint*>>> files;
  for (const FailedResultPoint& p : failed) {
    auto it = std::find_if(files.begin(), files.end(), [&](const auto& f) { return f.first == p.file; });
    if (it == files.end()) it = files.insert(files.end(), {p.file, {}});
    it->second.push_back(&p);
  }
  return files;
}

}  // namespace

const char* RateAxisName(RateAxis axis) {
  switch (axis) {
    case RateAxis::kKbps:
      return "kbps";
    case RateAxis::kBpvf:
      return "bpvf";
    case RateAxis::kBytes:
      return "bytes";
    case RateAxis::kKbps1000:
      return "kbps_1000";
    case RateAxis::kKbpsWithFrame0:
      return "kbps_with_frame0";
    case RateAxis::kBpvfWithFrame0:
      return "bpvf_with_frame0";
    case RateAxis::kKbps1000WithFrame0:
      return "kbps_1000_with_frame0";
  }
  return "unknown";
}

bool CountsFrame0(RateAxis axis) { return WithFrame0(axis) == axis; }

RateAxis WithFrame0(RateAxis axis) {
  switch (axis) {
    case RateAxis::kKbps:
      return RateAxis::kKbpsWithFrame0;
    case RateAxis::kBpvf:
      return RateAxis::kBpvfWithFrame0;
    case RateAxis::kKbps1000:
      return RateAxis::kKbps1000WithFrame0;
    default:
      return axis;
  }
}

const char* ErrorMetricName(ErrorMetric metric) {
  switch (metric) {
    case ErrorMetric::kDaVertex:
      return "da_vertex";
    case ErrorMetric::kKg:
      return "kg";
    case ErrorMetric::kKgVertexMean:
      return "kg_vertex_mean";
    case ErrorMetric::kRmseRel:
      return "rmse_rel";
    case ErrorMetric::kDaSurface:
      return "da_surface";
  }
  return "unknown";
}

StatusOr<RateAxis> ParseRateAxis(std::string_view name) {
  std::string known;
  for (RateAxis a : kRateAxes) {
    if (name == RateAxisName(a)) return a;
    known += (known.empty() ? "" : ", ") + std::string(RateAxisName(a));
  }
  return InvalidArgumentError("unknown rate axis \"" + std::string(name) + "\" (known: " + known + ")");
}

StatusOr<ErrorMetric> ParseErrorMetric(std::string_view name) {
  for (ErrorMetric m : kErrorMetrics)
    if (name == ErrorMetricName(m)) return m;
  return InvalidArgumentError("unknown error metric \"" + std::string(name) +
                              "\" (known: da_vertex, kg, kg_vertex_mean, rmse_rel, da_surface)");
}

// Linear scans: a results file holds at most a few hundred points, and the
// lookups keep file order, which the curves and messages rely on.
const ResultPoint* ResultsTable::Find(std::string_view sequence, std::string_view descriptor) const {
  for (const ResultPoint& p : points)
    if (p.sequence == sequence && p.descriptor == descriptor) return &p;
  return nullptr;
}

std::vector<const ResultPoint*> ResultsTable::CurvePoints(std::string_view sequence, std::string_view label) const {
  std::vector<const ResultPoint*> out;
  for (const ResultPoint& p : points)
    if (p.sequence == sequence && p.label == label) out.push_back(&p);
  return out;
}

StatusOr<ResultsTable> ParseResults(const std::string& text, const std::string& source) {
  ASSIGN_OR_RETURN(const Json root, ParseJsonText(text, source));
  RETURN_IF_ERROR(Expect(root.is_object(), source, "a JSON object", root));
  ASSIGN_OR_RETURN(const Json* schema, ObjectAt(root, "schema", source + ": "));
  ASSIGN_OR_RETURN(const std::string schema_name, StringAt(*schema, "name", source + ": schema"));
  if (schema_name != "famcbench-results")
    return InvalidArgumentError(source + ": schema.name is \"" + schema_name + "\", expected \"famcbench-results\"");
  // Version 2 moved the per-frame series out of the points and typed the
  // parameters; nothing read here changed.
  const auto version = schema->find("version");
  if (version == schema->end() || !version->is_number_integer() || *version < kOldestResultsSchemaVersion ||
      *version > kResultsSchemaVersion)
    return InvalidArgumentError(source + ": schema.version must be " + std::to_string(kOldestResultsSchemaVersion) +
                                " to " + std::to_string(kResultsSchemaVersion) +
                                " (the versions this famcbench reads)");

  ResultsTable table;
  table.source = source;
  // The config is kept in the results only for the anchor; a results file
  // without it (hand-made) is fine, compare then needs --anchor.
  const auto config = root.find("config");
  if (config != root.end() && config->is_object()) {
    const auto anchor = config->find("anchor");
    if (anchor != config->end()) {
      RETURN_IF_ERROR(Expect(anchor->is_string(), source + ": config.anchor", "a string", *anchor));
      table.anchor = anchor->get<std::string>();
    }
  }

  const auto sequences = root.find("sequences");
  if (sequences == root.end()) return InvalidArgumentError(source + ": sequences: missing");
  RETURN_IF_ERROR(Expect(sequences->is_array(), source + ": sequences", "an array", *sequences));
  for (size_t i = 0; i < sequences->size(); ++i) {
    const std::string where = source + ": sequences[" + std::to_string(i) + "]";
    RETURN_IF_ERROR(Expect((*sequences)[i].is_object(), where, "an object", (*sequences)[i]));
    ASSIGN_OR_RETURN(std::string name, StringAt((*sequences)[i], "name", where));
    table.sequences.push_back(std::move(name));
    const auto sha = (*sequences)[i].find("input_sha256");
    table.input_sha256.push_back(sha != (*sequences)[i].end() && sha->is_string() ? sha->get<std::string>()
                                                                                  : std::string());
  }

  const auto points = root.find("points");
  if (points == root.end()) return InvalidArgumentError(source + ": points: missing");
  RETURN_IF_ERROR(Expect(points->is_array(), source + ": points", "an array", *points));
  // A point whose sequence has no facts, or an identity seen twice, would
  // make curves or the regression gate ambiguous: refuse both here.
  const std::set<std::string> known(table.sequences.begin(), table.sequences.end());
  std::map<std::pair<std::string, std::string>, size_t> seen;
  for (size_t i = 0; i < points->size(); ++i) {
    const std::string where = source + ": points[" + std::to_string(i) + "]";
    ASSIGN_OR_RETURN(ResultPoint p, ParsePoint((*points)[i], where));
    if (!known.count(p.sequence))
      return InvalidArgumentError(where + ".sequence: \"" + p.sequence + "\" is not in the file's \"sequences\"");
    const auto [it, fresh] = seen.emplace(std::make_pair(p.sequence, p.descriptor), i);
    if (!fresh)
      return InvalidArgumentError(where + ": the same (sequence, descriptor) as points[" + std::to_string(it->second) +
                                  "]: " + p.sequence + ", " + p.descriptor);
    // Labels in order of first appearance = the config's coder order, since
    // the runner writes points sorted that way.
    bool new_label = true;
    for (const std::string& l : table.labels) new_label = new_label && l != p.label;
    if (new_label) table.labels.push_back(p.label);
    table.points.push_back(std::move(p));
  }
  // Older files have no "failed_points".
  const auto failed = root.find("failed_points");
  if (failed != root.end()) {
    RETURN_IF_ERROR(Expect(failed->is_array(), source + ": failed_points", "an array", *failed));
    for (size_t i = 0; i < failed->size(); ++i) {
      ASSIGN_OR_RETURN(FailedResultPoint p,
                       ParseFailedPoint((*failed)[i], source + ": failed_points[" + std::to_string(i) + "]", source));
      table.failed.push_back(std::move(p));
    }
  }
  return table;
}

StatusOr<ResultsTable> ReadResults(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseResults(std::string(bytes.begin(), bytes.end()), path);
}

StatusOr<double> RateOf(const ResultPoint& point, RateAxis axis) { return NumberAt(point, "rate", RateAxisName(axis)); }

StatusOr<double> ErrorOf(const ResultPoint& point, ErrorMetric metric) {
  return NumberAt(point, "distortion", ErrorMetricName(metric));
}

StatusOr<std::vector<RdPoint>> CurveOf(std::span<const ResultPoint* const> points, RateAxis axis, ErrorMetric metric) {
  std::vector<RdPoint> curve;
  for (const ResultPoint* p : points) {
    RdPoint rd;
    ASSIGN_OR_RETURN(rd.rate, RateOf(*p, axis));
    ASSIGN_OR_RETURN(rd.value, ErrorOf(*p, metric));
    curve.push_back(rd);
  }
  return curve;
}

std::string FirstLine(const std::string& message, size_t max_bytes) {
  std::string line = message.substr(0, message.find('\n'));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > max_bytes) line = line.substr(0, max_bytes > 3 ? max_bytes - 3 : 0) + "...";
  return line;
}

std::vector<std::string> FailedPointLines(std::span<const FailedResultPoint> failed, size_t max_listed) {
  std::vector<std::string> lines;
  for (const auto& [file, points] : FailedByFile(failed)) {
    lines.push_back(file + ": " + std::to_string(points.size()) + " failed point(s), not in any curve:");
    for (size_t i = 0; i < points.size() && i < max_listed; ++i) {
      const FailedResultPoint& p = *points[i];
      lines.push_back("  " + p.sequence + " / " + p.label + " (" + p.descriptor + "): " + FirstLine(p.message));
    }
    if (points.size() > max_listed)
      lines.push_back("  ... and " + std::to_string(points.size() - max_listed) + " more: see \"failed_points\" in " +
                      file);
  }
  return lines;
}

FiguresJson FailedPointsJson(std::span<const FailedResultPoint> failed) {
  Json files = Json::array();
  for (const auto& [file, points] : FailedByFile(failed)) {
    Json list = Json::array();
    for (const FailedResultPoint* p : points)
      list.push_back({{"sequence", p->sequence},
                      {"label", p->label},
                      {"coder", p->coder},
                      {"descriptor", p->descriptor},
                      {"message", p->message}});
    files.push_back({{"file", file}, {"count", points.size()}, {"points", std::move(list)}});
  }
  return files;
}

std::string AlignedTable(const std::vector<std::vector<std::string>>& rows, bool right_align, bool rule_above_last) {
  std::vector<size_t> width;
  for (const auto& row : rows) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  // The rule spans every column and the two-space gaps between them.
  size_t total = 0;
  for (size_t w : width) total += w + 2;
  const std::string rule = std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rule_above_last && i > 1 && i + 1 == rows.size()) out += rule;
    std::string line;
    for (size_t c = 0; c < rows[i].size(); ++c) {
      const std::string& cell = rows[i][c];
      const std::string fill(width[c] - cell.size(), ' ');
      line += (c ? "  " : "") + (right_align && c > 0 ? fill + cell : cell + fill);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
    if (i == 0) out += rule;
  }
  return out;
}

}  // namespace famc
