// famcbench export RESULTS.json --csv -o POINTS.csv: the points of a results
// file as one table (bench/runner/results_csv.h), for pandas, R or a
// spreadsheet.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/results.h"
#include "bench/runner/results_csv.h"
#include "codec/core/file_io.h"

namespace famc::cli {
namespace {

struct ExportArgs {
  std::string input;
  bool csv = false;
  std::string output;
};

Status RunExport(const ExportArgs& args) {
  // Read and check everything first: on bad input nothing is written.
  ASSIGN_OR_RETURN(const ResultsFile results, ReadResultsFile(args.input));
  const CsvTable table = PointsCsvTable(results);
  const std::string text = CsvText(table);
  if (args.output == "-") {
    std::cout << text << std::flush;
    if (!std::cout) return IoError("stdout: writing the CSV failed");
  } else {
    // The input is a results file: a slip of -o must not replace it by its table.
    std::error_code ec;
    if (std::filesystem::equivalent(args.input, args.output, ec))
      return InvalidArgumentError(args.output + ": is the input file " + args.input +
                                  " (export writes a new file; give another -o)");
    RETURN_IF_ERROR(WriteFileAtomic(args.output, text));
  }
  std::cerr << (args.output == "-" ? "stdout" : args.output) << ": " << table.rows.size() << " points, "
            << table.header.size() << " columns\n";
  return Status::Ok();
}

}  // namespace

CommandRunner AddExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write the points of a results file (results/README.md, schema version 1 or 2) as a table: one row per "
      "point, one column per scalar figure (sequence, label, coder, descriptor, param.KEY, swept.key, "
      "swept.value, rate.*, distortion.*, timings.*, peak_rss_bytes); per-frame series are left out.");
  cmd->add_option("RESULTS", args->input, "results file to read, JSON")->required();
  cmd->add_flag("--csv", args->csv,
                "write CSV: RFC 4180 (comma-separated, CRLF line ends, a header row, quoted cells where needed); "
                "the only format so far, so required");
  cmd->get_option("--csv")->required();
  cmd->add_option("-o,--output", args->output,
                  "file to write (written atomically: replaced only when complete), or - for stdout")
      ->required();
  return [args] { return RunCommand([&] { return RunExport(*args); }); };
}

}  // namespace famc::cli
