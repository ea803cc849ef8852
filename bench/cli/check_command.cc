// famcbench check NEW.json --against REFERENCE.json: the RD regression gate
// (bench/runner/check.h). Exit 0 when every check passes, 1 with a table of
// the failures, 2 for unreadable or invalid files.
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
};

// The report's verdict is the exit status, so this returns it alongside.
StatusOr<bool> RunCheck(const CheckArgs& args) {
  CheckTolerances tolerances;
  if (!args.tolerances.empty()) {
    ASSIGN_OR_RETURN(tolerances, ReadTolerances(args.tolerances));
  }
  ASSIGN_OR_RETURN(const ResultsTable now, ReadResults(args.results));
  ASSIGN_OR_RETURN(const ResultsTable reference, ReadResults(args.reference));
  ASSIGN_OR_RETURN(const CheckReport report, Check(now, reference, tolerances));
  std::cout << CheckText(report);
  return report.ok();
}

}  // namespace

CommandRunner AddCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd =
      app.add_subcommand("check",
                         "Regression gate: compares a results file with a reference one. Every reference point "
                         "(sequence, descriptor) must be in NEW with bytes and distortion within the tolerances, "
                         "both ways (a large improvement fails too: regenerate the reference); each label's "
                         "BD-rate against the anchor may not lose more than a margin. Exit 0: all within "
                         "tolerances; 1: a table of the failed checks; 2: bad input.");
  cmd->add_option("results", args->results, "the new results JSON")->required()->type_name("NEW.json");
  cmd->add_option("--against", args->reference, "the reference results JSON")->required()->type_name("REFERENCE.json");
  cmd->add_option("--tolerances", args->tolerances,
                  "tolerance JSON, every key optional (defaults): {\"bytes_rel\": 0.02, "
                  "\"distortion_rel\": 0.02, \"distortion_metrics\": [\"kg\", \"da_vertex\"], "
                  "\"bd_rate_margin_pct\": 1.0, \"require_all_points\": true, \"bd_metric\": "
                  "\"da_vertex\", \"bd_rate_axis\": \"kbps\", \"bd_method\": \"pchip\"}; "
                  "*_rel are fractions, the margin is in percentage points; unknown keys are "
                  "errors")
      ->type_name("FILE");
  return [args] {
    const StatusOr<bool> ok = RunCheck(*args);
    if (!ok.ok()) return ReportError(ok.status());
    return *ok ? 0 : 1;
  };
}

}  // namespace famc::cli
