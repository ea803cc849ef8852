// STUB: replaced by the real `famcbench convert` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddConvertCommand(CLI::App& app) {
  app.add_subcommand("convert", "(not built yet)");
  return [] { return ReportError(UnimplementedError("convert is not built yet")); };
}

}  // namespace famc::cli
