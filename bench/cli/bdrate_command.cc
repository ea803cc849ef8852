// STUB: replaced by the real `famcbench bdrate` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddBdrateCommand(CLI::App& app) {
  app.add_subcommand("bdrate", "(not built yet)");
  return [] { return ReportError(UnimplementedError("bdrate is not built yet")); };
}

}  // namespace famc::cli
