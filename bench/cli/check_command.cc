// famcbench check NEW.json --against REFERENCE.json: the RD regression gate
// (bench/runner/check.h). Exit 0 when every check passes, 1 with a table of
// the failures, 2 for unreadable or invalid files or options, 3 for an
// internal error (CheckExit): CI tells "my change regressed" from "the gate
// is broken".
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/check.h"
#include "bench/runner/rd_table.h"

namespace famc::cli {
namespace {

struct CheckArgs {
  std::string results;
  std::string reference;
  std::string tolerances;
  bool json = false;
};

// Reads, checks and prints; prints nothing unless the check ran.
StatusOr<CheckReport> RunCheck(const CheckArgs& args) {
  CheckTolerances tolerances;
  if (!args.tolerances.empty()) {
    ASSIGN_OR_RETURN(tolerances, ReadTolerances(args.tolerances));
  }
  ASSIGN_OR_RETURN(const ResultsTable now, ReadResults(args.results));
  ASSIGN_OR_RETURN(const ResultsTable reference, ReadResults(args.reference));
  ASSIGN_OR_RETURN(CheckReport report, Check(now, reference, tolerances));
  if (args.json)
    PrintFigures(CheckJson(report), /*as_json=*/true);
  else
    std::cout << CheckText(report);
  return report;
}

// An exception is a bug of famcbench, never a verdict on the results: it
// gets the internal-error status, not main()'s generic 1 (= regression here).
int RunCheckCommand(const CheckArgs& args) {
  StatusOr<CheckReport> report = InternalError("check did not run");
  try {
    report = RunCheck(args);
  } catch (const std::exception& e) {
    report = InternalError(std::string("exception: ") + e.what());
  }
  const CheckExit exit = CheckExitOf(report);
  if (!report.ok())
    std::cerr << "famcbench: " << (exit == CheckExit::kInternalError ? "internal " : "")
              << "error: " << report.status().ToString() << "\n";
  return static_cast<int>(exit);
}

}  // namespace

CommandRunner AddCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd =
      app.add_subcommand("check",
                         "Regression gate: compares a results file with a reference one. Every reference point "
                         "(sequence, descriptor) must be in NEW with bytes and distortion within the tolerances, "
                         "both ways (a large improvement fails too: regenerate the reference); each label's "
                         "BD-rate against the anchor may not lose more than a margin. Exit status: 0 all within "
                         "tolerances; 1 some check failed (a table, or --json, lists them); 2 bad input "
                         "(unreadable or invalid file or option, nothing printed on stdout); 3 internal error of "
                         "famcbench (the gate could not decide).");
  cmd->add_option("results", args->results, "the new results JSON")->required()->type_name("NEW.json");
  cmd->add_option("--against", args->reference, "the reference results JSON")->required()->type_name("REFERENCE.json");
  cmd->add_option("--tolerances", args->tolerances,
                  "tolerance JSON, every key optional (defaults): {\"bytes_rel\": 0.02, "
                  "\"distortion_rel\": 0.02, \"distortion_metrics\": [\"kg\", \"da_vertex\"], "
                  "\"bd_rate_margin_pct\": 1.0, \"require_all_points\": true, \"bd_metric\": "
                  "\"da_vertex\", \"bd_rate_axis\": \"kbps\", \"bd_method\": \"pchip\"}; "
                  "*_rel are fractions, the margin is in percentage points; unknown keys are "
                  "errors. bd_rate_axis is a compare --rate axis; one without frame 0 becomes its "
                  "with-frame-0 figure when a point of either file lacks its frame-0 bytes (a note says so)")
      ->type_name("FILE");
  cmd->add_flag("--json", args->json,
                "print the verdict as one JSON object instead of the table: ok, exit_status, counts, the "
                "tolerances used, every failure with its figures as numbers (relative changes as fractions, "
                "BD-rates in percentage points) and the notes; the exit status is the same");
  return [args] { return RunCheckCommand(*args); };
}

}  // namespace famc::cli
