// STUB: replaced by the real `famcbench decode` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddDecodeCommand(CLI::App& app) {
  app.add_subcommand("decode", "(not built yet)");
  return [] { return ReportError(UnimplementedError("decode is not built yet")); };
}

}  // namespace famc::cli
