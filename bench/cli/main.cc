// famcbench: the command-line front end. Each subcommand lives in its own
// file and registers itself through commands.h.
#include <iostream>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"

namespace famc::cli {

int ReportError(const Status& status) {
  std::cerr << "famcbench: error: " << status.ToString() << "\n";
  return status.code() == StatusCode::kInternal ? 1 : 2;
}

}  // namespace famc::cli

int main(int argc, char** argv) {
  using namespace famc::cli;
  CLI::App app{"famcbench: rate-distortion benchmarking of animated-mesh coders (MPEG-4 FAMC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText,
                       "print famcbench's version, the git commit of its source tree (read now), the stream format "
                       "version and the compiler, then exit");
  app.failure_message(UsageFailureMessage);
  std::vector<std::pair<CLI::App*, CommandRunner>> commands;
  auto add = [&](CommandRunner (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    CommandRunner run = adder(app);
    const auto subs = app.get_subcommands({});
    if (subs.size() > before) commands.emplace_back(subs.back(), std::move(run));
  };
  add(&AddInfoCommand);
  add(&AddEncodeCommand);
  add(&AddDecodeCommand);
  add(&AddMetricsCommand);
  add(&AddConvertCommand);
  add(&AddBdrateCommand);
  add(&AddSweepCommand);
  add(&AddMergeCommand);
  add(&AddSlurmCommand);
  add(&AddCompareCommand);
  add(&AddCheckCommand);
  add(&AddExportCommand);
  add(&AddReportCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and exit 0; a usage error exits 2 like any
    // bad input, naming a mistyped command or option with its nearest name.
    if (e.get_exit_code() == 0) return app.exit(e);
    if (const std::string unknown = UnknownNameMessage(app, argc, argv); !unknown.empty()) {
      std::cerr << "famcbench: error: " << unknown << "\n";
      return 2;
    }
    app.exit(e);
    return 2;
  }
  for (auto& [sub, run] : commands) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::cerr << "famcbench: internal error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  return 2;
}
