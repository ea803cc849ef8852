// STUB: replaced by the real `famcbench info` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddInfoCommand(CLI::App& app) {
  app.add_subcommand("info", "(not built yet)");
  return [] { return ReportError(UnimplementedError("info is not built yet")); };
}

}  // namespace famc::cli
