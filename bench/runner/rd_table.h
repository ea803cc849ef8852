// Reading results files for analysis: the RD points of one or more results
// JSON files (schema "famcbench-results" v1 or v2, results/README.md, DESIGN.md
// §10) as per-(sequence, label) curves of (rate, error) and as points looked
// up by their identity (sequence, descriptor). `compare` and `check` read
// results only through this file.
//
// Reading validates what the analysis uses and names the file and the JSON
// path of anything wrong ("a.json: points[3].rate.kbps: expected a number,
// got string"). Figures the analysis does not use are kept as read (`json`).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/runner/curve.h"
#include "bench/runner/figures_json.h"
#include "codec/core/status.h"

namespace famc {

// The rate axis of a curve: a field of a point's "rate" object
// (codec/metrics/rate.h). The figures without frame 0 are null for a point
// whose frame-0 bytes are unknown (ResultPoint::frame0_known false).
enum class RateAxis {
  kKbps,                // "kbps": 1024-bit kilobits per second at the config's fps, frame 0 excluded
  kBpvf,                // "bpvf": bits per vertex and frame, frame 0 excluded
  kBytes,               // "bytes": the whole stream, bytes
  kKbps1000,            // "kbps_1000": 1000-bit kilobits per second, frame 0 excluded
  kKbpsWithFrame0,      // "kbps_with_frame0": kbps of every byte of the stream
  kBpvfWithFrame0,      // "bpvf_with_frame0": bpvf of every byte of the stream
  kKbps1000WithFrame0,  // "kbps_1000_with_frame0": kbps_1000 of every byte of the stream
};

// Whether `axis` counts frame 0's bytes (bytes and the *_with_frame0 axes).
bool CountsFrame0(RateAxis axis);
// The same figure with frame 0 counted: kbps -> kbps_with_frame0, bpvf ->
// bpvf_with_frame0, kbps_1000 -> kbps_1000_with_frame0; an axis that counts
// frame 0 already is returned as it is.
RateAxis WithFrame0(RateAxis axis);

// The error axis of a curve: a field of a point's "distortion" object; every
// one is an error (lower is better, ValueKind::kError, Q = -10 log10(err)).
enum class ErrorMetric {
  kDaVertex,      // "da_vertex": mean per-frame RMSE / diag0 (docs/metrics.md)
  kKg,            // "kg": Karni-Gotsman error, centroid denominator, %
  kKgVertexMean,  // "kg_vertex_mean": KG with the per-vertex temporal mean, %
  kRmseRel,       // "rmse_rel": RMSE / diag0
  kDaSurface,     // "da_surface": symmetric RMS surface distance / diag0; null if not computed
};

// JSON field names ("kbps", "da_vertex", ...) and back; unknown names are
// refused listing the known ones.
const char* RateAxisName(RateAxis axis);
const char* ErrorMetricName(ErrorMetric metric);
StatusOr<RateAxis> ParseRateAxis(std::string_view name);
StatusOr<ErrorMetric> ParseErrorMetric(std::string_view name);

// One RD point of a results file.
struct ResultPoint {
  std::string source;      // "<file>: points[<i>]", for messages
  std::string sequence;    // sequence name (a config "sequences" name)
  std::string label;       // curve label (a config coder label)
  std::string coder;       // registered coder name
  std::string descriptor;  // Coder::Descriptor(): identity together with `sequence`
  std::string swept_key;   // the ladder's parameter, "" when the coder had no ladder
  double swept_value = 0;  // its value at this point (0 when swept_key is "")
  // rate.frame0_known (absent = true): false when the coder (an external
  // encoder) did not report its frame-0 bytes; its rates without frame 0 are
  // then null and only the *_with_frame0 ones (and bytes) compare.
  bool frame0_known = true;
  FiguresJson json;  // the whole point object as read
};

// A point of "failed_points": its run failed, it has no figures, so no curve
// holds it (results/README.md). Kept to say what the tables leave out.
struct FailedResultPoint {
  std::string file;        // the results file it is in (with several runs: "NAME=PATH")
  std::string sequence;    // sequence name
  std::string label;       // curve label (with several runs: "NAME/label")
  std::string coder;       // registered coder name
  std::string descriptor;  // identity together with `sequence`
  std::string message;     // why it failed, as the sweep recorded it (may span lines)
};

// Everything `compare` and `check` need from one or more results files.
struct ResultsTable {
  std::string source;                     // the file name(s), ", "-joined, for messages
  std::optional<std::string> anchor;      // the config's "anchor" label (first file that has one)
  std::vector<std::string> sequences;     // sequence names, in file order (first appearance)
  std::vector<std::string> input_sha256;  // per sequence: its "input_sha256", "" if absent
  std::vector<std::string> labels;        // labels, in order of first appearance in "points"
  std::vector<ResultPoint> points;        // in file order, files in the order given
  std::vector<FailedResultPoint> failed;  // "failed_points", in file order, files in the order given

  // The point with this identity, or nullptr.
  const ResultPoint* Find(std::string_view sequence, std::string_view descriptor) const;
  // The points of one curve, in file order (empty if none).
  std::vector<const ResultPoint*> CurvePoints(std::string_view sequence, std::string_view label) const;
};

// Parses results JSON text; `source` (the file name) prefixes every message.
// Checks: schema name "famcbench-results" and version 1 or 2; "points" an array of
// objects with string sequence/label/coder/descriptor, "swept" null or
// {key: string, value: number}, "rate" and "distortion" objects (rate.bytes,
// .kbps and .bpvf present, every rate axis a number or null, frame0_known a
// boolean when present); every point's sequence in "sequences"; no identity
// twice; "failed_points", when present, an array of objects with string
// sequence/label/coder/descriptor/message. Refused with kInvalidArgument.
StatusOr<ResultsTable> ParseResults(const std::string& text, const std::string& source);

// Reads and parses one file (kIoError when it cannot be read).
StatusOr<ResultsTable> ReadResults(const std::string& path);

// A figure of a point: rate.<axis>, or distortion.<metric>; refused naming the
// point's source and key when absent, not a number, or null (a metric the
// sweep did not compute; a rate without frame 0 of a point whose frame-0
// bytes are unknown). NaN never comes back.
StatusOr<double> RateOf(const ResultPoint& point, RateAxis axis);
StatusOr<double> ErrorOf(const ResultPoint& point, ErrorMetric metric);

// The (rate, error) curve of `points`, in their order (RdPoint::line 0, so
// BD messages name a point by its index in `points`). Fails like RateOf/ErrorOf.
StatusOr<std::vector<RdPoint>> CurveOf(std::span<const ResultPoint* const> points, RateAxis axis, ErrorMetric metric);

// What the tables leave out of `failed` (a ResultsTable's): per results file
// holding failed points, a line "<file>: N failed point(s), not in any curve:", then one
// line per point, "  <sequence> / <label> (<descriptor>): <first line of its
// message>", at most `max_listed` per file (then "  ... and M more: see
// \"failed_points\" in <file>"). Empty when no file has any.
std::vector<std::string> FailedPointLines(std::span<const FailedResultPoint> failed, size_t max_listed = 5);

// The same for scripts: [{file, count, points: [{sequence, label, coder,
// descriptor, message}]}], one entry per file holding failed points, every
// point and its whole message.
FiguresJson FailedPointsJson(std::span<const FailedResultPoint> failed);

// The first line of a (failed point's) message, cut to `max_bytes` with
// "..." when longer.
std::string FirstLine(const std::string& message, size_t max_bytes = 120);

// Console tables of the analysis commands: `rows` (row 0 the header) as
// columns two spaces apart, column 0 left-aligned, the others right-aligned
// when `right_align`; a dashed rule under the header and above the last row
// when `rule_above_last`. Widths count bytes (the cells are ASCII).
std::string AlignedTable(const std::vector<std::vector<std::string>>& rows, bool right_align, bool rule_above_last);

}  // namespace famc
