// STUB: replaced by the real `famcbench metrics` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddMetricsCommand(CLI::App& app) {
  app.add_subcommand("metrics", "(not built yet)");
  return [] { return ReportError(UnimplementedError("metrics is not built yet")); };
}

}  // namespace famc::cli
