// famcbench compare RESULTS.json [...]: the BD-rate table of every label
// against an anchor label, per sequence and averaged (bench/runner/compare.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/compare.h"
#include "bench/runner/rd_table.h"

namespace famc::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> results;
  std::string anchor;
  std::string metric = "da_vertex";
  std::string rate = "kbps";
  std::string method = "pchip";
  double min_overlap = CompareOptions{}.warn_overlap_below;
  bool json = false;
};

Status RunCompare(const CompareArgs& args) {
  CompareOptions options;
  options.anchor = args.anchor;
  ASSIGN_OR_RETURN(options.metric, ParseErrorMetric(args.metric));
  ASSIGN_OR_RETURN(options.rate, ParseRateAxis(args.rate));
  ASSIGN_OR_RETURN(options.method, ParseBdMethod(args.method));
  options.warn_overlap_below = args.min_overlap;
  ASSIGN_OR_RETURN(const ResultsTable table, ReadResultsFiles(args.results));
  ASSIGN_OR_RETURN(const CompareReport report, Compare(table, options));
  if (args.json)
    PrintFigures(ToJson(report), /*as_json=*/true);
  else
    std::cout << CompareText(report);
  return Status::Ok();
}

}  // namespace

CommandRunner AddCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd =
      app.add_subcommand("compare",
                         "BD-rate table of results files (famcbench sweep output): per sequence, the BD-rate (%) "
                         "of every label's RD curve against the anchor label's, with the overlap of their quality "
                         "ranges, and the mean over sequences (DESIGN.md section 8). Cells that cannot be computed "
                         "say why (no overlap, too few points, metric not computed).");
  cmd->add_option("results", args->results,
                  "results JSON file(s); several are read as one table (a curve may not be split "
                  "over two files)")
      ->required()
      ->type_name("RESULTS.json");
  cmd->add_option("--anchor", args->anchor, "label of the anchor curve (default: the results' config \"anchor\")")
      ->type_name("LABEL");
  cmd->add_option("--metric", args->metric,
                  "error axis, lower is better, mapped to Q = -10*log10(error): da_vertex "
                  "(default), kg, kg_vertex_mean, rmse_rel, da_surface")
      ->check(CLI::IsMember({"da_vertex", "kg", "kg_vertex_mean", "rmse_rel", "da_surface"}))
      ->type_name("NAME");
  cmd->add_option("--rate", args->rate,
                  "rate axis: kbps (default; 1024-bit kilobits/s at the config's fps, frame 0 "
                  "excluded), bpvf (bits per vertex and frame, frame 0 excluded), bytes (whole "
                  "stream)")
      ->check(CLI::IsMember({"kbps", "bpvf", "bytes"}))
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
  cmd->add_flag("--json", args->json, "print the table as one JSON object instead");
  return [args] { return RunCommand([&] { return RunCompare(*args); }); };
}

}  // namespace famc::cli
