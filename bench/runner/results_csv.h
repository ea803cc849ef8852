// The points of a results file as one CSV table (`famcbench export --csv`,
// results/README.md "export"): one row per point, one column per scalar
// field of the point as the results file holds it (ToJson(PointResult),
// results.h). The columns come from that JSON, not from a list of their own
// (STYLE.md lesson 8: one schema, defined once), so a field added to the
// points gets its column with no edit here.
//
// Columns, in this order:
//   sequence, label, coder, descriptor
//   param.KEY            every parameter of every coder in the file, in order
//                        of first appearance; empty where a coder has no KEY
//   swept.key, swept.value   the ladder's parameter, empty without a ladder
//   every other scalar of the point, named by its JSON path joined with '.'
//   (rate.bytes, rate.bytes_by_chunk.residual, distortion.kg,
//   timings.encode_seconds.median, timings.stages.affine.min,
//   peak_rss_bytes, ...), grouped by the point's top-level field, each group
//   in order of first appearance over the points.
// The per-frame series (the file's "per_frame" section) are not columns.
//
// Cells: strings as they are, integers as integers, reals in the shortest
// text that reads back to the same double, in scientific form below 0.1 and
// with ".0" when whole (0.5, 8.0, 123.456, 1.5e-05), true / false; null (a
// figure not computed, NaN) and fields a point lacks are empty cells, which
// csv readers and pandas read as missing. (pandas' default float parser may
// still be a unit in the last place off; read_csv(float_precision=
// "round_trip") gives every real exactly.)
#pragma once

#include <string>
#include <vector>

#include "bench/runner/results.h"

namespace famc {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // one per point, header.size() cells each
};

// The table of `results`' points, in file order.
CsvTable PointsCsvTable(const ResultsFile& results);

// RFC 4180 text: comma-separated, CRLF line ends, the header first; a cell
// holding a comma, a double quote, CR or LF is double-quoted, its quotes
// doubled (descriptors hold commas and '=').
std::string CsvText(const CsvTable& table);

}  // namespace famc
