// famcbench compare [NAME=]RESULTS.json [...]: the BD-rate table of every
// label against an anchor label, or of every curve against its namesake in
// another results file, per sequence and averaged (bench/runner/compare.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/compare.h"
#include "bench/runner/rd_table.h"
#include "bench/runner/results_runs.h"

namespace famc::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> results;
  std::string anchor;
  std::string against;
  std::string metric = "da_vertex";
  std::string rate = "kbps";
  std::string method = "pchip";
  double min_overlap = CompareOptions{}.warn_overlap_below;
  bool json = false;
  bool markdown = false;
};

Status RunCompare(const CompareArgs& args) {
  CompareOptions options;
  options.anchor = args.anchor;
  options.against = args.against;
  ASSIGN_OR_RETURN(options.metric, ParseErrorMetric(args.metric));
  ASSIGN_OR_RETURN(options.rate, ParseRateAxis(args.rate));
  ASSIGN_OR_RETURN(options.method, ParseBdMethod(args.method));
  options.warn_overlap_below = args.min_overlap;
  ASSIGN_OR_RETURN(const std::vector<ResultsInput> inputs, ParseResultsInputs(args.results));
  ASSIGN_OR_RETURN(const ResultsRuns runs, ReadResultsRuns(inputs));
  ASSIGN_OR_RETURN(const CompareReport report, CompareRuns(runs, options));
  // Everything is computed before the first byte is printed.
  if (args.json)
    PrintFigures(ToJson(report), /*as_json=*/true);
  else
    std::cout << (args.markdown ? CompareMarkdown(report) : CompareText(report));
  return Status::Ok();
}

}  // namespace

CommandRunner AddCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd =
      app.add_subcommand("compare",
                         "BD-rate table of results files (famcbench sweep output): per sequence, the BD-rate (%) "
                         "of every label's RD curve against the anchor label's, with the overlap of their quality "
                         "ranges, and the mean over sequences (DESIGN.md section 8). With several files (runs side "
                         "by side, e.g. before=old.json after=new.json), each file's curves are NAME/label and, "
                         "unless --anchor is given, every curve is compared with its namesake (same sequence and "
                         "label) in the --against file, by default the first: identical files give 0.0 % "
                         "everywhere. Cells that cannot be computed say why (no overlap, too few points, metric "
                         "not computed, no namesake); failed points (in no curve) are listed under the table.");
  cmd->add_option("results", args->results,
                  "results JSON file(s), each PATH or NAME=PATH (NAME: letters, digits, _ . -; a plain "
                  "PATH is named by its file stem, ci.json -> ci; names must differ). With one file labels "
                  "are as in it; with several, NAME/label")
      ->required()
      ->type_name("[NAME=]RESULTS.json");
  CLI::Option* anchor = cmd->add_option("--anchor", args->anchor,
                                        "label of the anchor curve (default with one file: the results' config "
                                        "\"anchor\"; with several files a NAME/label)")
                            ->type_name("LABEL");
  cmd->add_option("--against", args->against,
                  "several files: compare every curve NAME/label with the same label of file NAME on the "
                  "same sequence (default: the first file's name, unless --anchor is given)")
      ->type_name("NAME")
      ->excludes(anchor);
  cmd->add_option("--metric", args->metric,
                  "error axis, lower is better, mapped to Q = -10*log10(error): da_vertex "
                  "(default), kg, kg_vertex_mean, rmse_rel, da_surface")
      ->check(CLI::IsMember({"da_vertex", "kg", "kg_vertex_mean", "rmse_rel", "da_surface"}))
      ->type_name("NAME");
  cmd->add_option("--rate", args->rate,
                  "rate axis: kbps (default; 1024-bit kilobits/s at the config's fps, frame 0 "
                  "excluded), kbps_1000 (1000-bit), bpvf (bits per vertex and frame, frame 0 excluded), "
                  "kbps_with_frame0, kbps_1000_with_frame0, bpvf_with_frame0 (the same with frame 0), bytes "
                  "(whole stream). When a point's frame-0 bytes are unknown (an external encoder that does not "
                  "report them), an axis without frame 0 becomes its with-frame-0 figure for every curve, "
                  "and the table says so")
      ->check(CLI::IsMember(
          {"kbps", "kbps_1000", "bpvf", "kbps_with_frame0", "kbps_1000_with_frame0", "bpvf_with_frame0", "bytes"}))
      ->type_name("NAME");
  cmd->add_option("--method", args->method,
                  "curve fit: pchip (default, >= 2 points), cubic (>= 4 points), akima (>= 2)")
      ->check(CLI::IsMember({"pchip", "cubic", "akima"}))
      ->type_name("NAME");
  cmd->add_option("--min-overlap", args->min_overlap,
                  "warn (cell marked !) when the quality ranges overlap by less than this "
                  "fraction (0..1) of their union")
      ->capture_default_str()
      ->type_name("FRACTION");
  CLI::Option* json = cmd->add_flag("--json", args->json, "print the table as one JSON object instead");
  cmd->add_flag("--md", args->markdown, "print the table in Markdown (a pipe table, legend and notes as lists)")
      ->excludes(json);
  return [args] { return RunCommand([&] { return RunCompare(*args); }); };
}

}  // namespace famc::cli
