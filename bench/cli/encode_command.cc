// STUB: replaced by the real `famcbench encode` subcommand.
#include "bench/cli/commands.h"

namespace famc::cli {

CommandRunner AddEncodeCommand(CLI::App& app) {
  app.add_subcommand("encode", "(not built yet)");
  return [] { return ReportError(UnimplementedError("encode is not built yet")); };
}

}  // namespace famc::cli
