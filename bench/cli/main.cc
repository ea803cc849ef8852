// famcbench: the command-line front end. Each subcommand lives in its own
// file and registers itself through commands.h.
#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"famcbench: rate-distortion benchmarking of animated-mesh coders (MPEG-4 FAMC)"};
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return 0;
}
