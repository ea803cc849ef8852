// `famcbench report RESULTS.json... -o DIR` (issue 20): a static site that
// opens from the file system, with no server and no network, to look at
// results files: an index (provenance, sequences, the coders' descriptors,
// BD-rate tables), interactive RD plots per sequence and metric, per-frame
// errors, chunk shares, timings and rate-control accuracy, and 3D players
// of original against decoded animations.
//
// The site is the web pages of `assets.web_dir` (report/web/ in the source
// tree), three.js and Chart.js from Debian's libjs-three and libjs-chart.js
// (`assets.js_dir`, /usr/share/javascript), and data files written here:
// data/report.js (the results files as ToJson writes them, so that every
// figure a plot shows is the JSON's, the coder colours and the BD-rate
// tables) and one viewers/*.js per 3D player. Data files are scripts that
// call a function of the page (a page opened from file:// may not fetch()).
//
// A player's decoded animation is the decoder's real output: the point is
// run again from its descriptor and the sequence's data (RunPoint: streams
// are deterministic), its figures (bytes of every chunk, every distortion
// figure and per-frame series) must equal the results file's, else the
// report fails naming the point (the build or the data differ). Positions
// go to the page as 16-bit integers on a grid over each frame's bounding
// box when that grid's RMS error is below a tenth of the point's own RMSE
// (of the lowest RMSE among the players of a sequence, for its original),
// else as float32; the page states which, and the grid's error.
//
// Nothing is written until everything is computed; then the site goes to a
// temporary folder beside DIR that replaces DIR by renames. An existing DIR
// is replaced only when it is empty or a report (it holds the marker file
// kReportMarker): any other folder is refused, before any work.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/pipeline/registry.h"

namespace famc {

// The file every report folder holds (what lets a later report replace it).
inline constexpr const char* kReportMarker = ".famcbench-report";

struct ReportAssets {
  std::string web_dir;  // the pages: index.html, sequence.html, viewer.html, report.js, report.css, ...
  std::string js_dir;   // holds three/build/three.min.js, three/examples/js/controls/OrbitControls.js,
                        // chart.js/chart.min.js
};

struct ReportOptions {
  // The results files: "PATH" or "NAME=PATH" (results_runs.h). With several,
  // curves are "NAME/label" and the index adds each curve against its
  // namesake in the first file.
  std::vector<std::string> results;
  std::string output_dir;
  // Points to give a 3D player, "SEQ/LABEL:key=value" ("SEQ/LABEL" for a
  // coder without ladder; with several files the label is "NAME/label"),
  // e.g. "chicken/pca:target_kbps=80".
  std::vector<std::string> viewers;
  // Also the default players: per sequence of the first file, the anchor's
  // point and the best coder's (lowest kg BD-rate against the anchor) at the
  // middle of the anchor's rate range.
  bool default_viewers = true;
  std::string data_dir = "data";  // where the sequences' "data" names are looked up (as in sweep)
  ReportAssets assets;
  std::ostream* progress = nullptr;  // one line per player computed; nullptr = silent

  // Names the missing option.
  Status Validate() const;
};

struct ReportSummary {
  size_t runs = 0;
  size_t sequences = 0;
  size_t points = 0;
  std::vector<std::string> viewers;  // the players' point names, in page order
  uint64_t bytes = 0;                // of every file written
};

// Builds the site (file comment). Errors (kInvalidArgument, or kIoError for
// files that cannot be read or written), each before anything is written:
// a file that is not a famcbench results file; a --viewer that names no
// point (the valid names are listed); a sequence whose data is missing or
// whose input hash differs from the results file's; a re-run point whose
// figures differ from the file's; an output that is a file, or a folder
// that is neither empty nor a report; missing assets (install-deps.sh).
StatusOr<ReportSummary> WriteReport(const ReportOptions& options,
                                    const CoderRegistry& registry = CoderRegistry::Builtin());

}  // namespace famc
