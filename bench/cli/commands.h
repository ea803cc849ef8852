// The famcbench subcommands. Each lives in its own <name>_command.cc, adds its
// CLI11 subcommand (with --help text giving every option's unit and default)
// and returns the function main() runs when that subcommand was chosen.
//
// Exit status of every command: 0 success, 2 bad input (any non-OK Status the
// codec returns for the user's files, options or streams), 1 internal error;
// `check` alone: 1 a failed check, 3 internal error (check_command.cc).
// On failure a command leaves its outputs as they were (codec/core/file_io.h:
// AtomicFileWriter, AtomicFileGroup for OBJ frames; sweep and merge hold an
// OutputLock on their results file; docs/hostile_input.md, "Output files").
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "codec/core/status.h"

namespace famc::cli {

using CommandRunner = std::function<int()>;

CommandRunner AddInfoCommand(CLI::App& app);
CommandRunner AddEncodeCommand(CLI::App& app);
CommandRunner AddDecodeCommand(CLI::App& app);
CommandRunner AddMetricsCommand(CLI::App& app);
CommandRunner AddConvertCommand(CLI::App& app);
CommandRunner AddBdrateCommand(CLI::App& app);
CommandRunner AddSweepCommand(CLI::App& app);
CommandRunner AddMergeCommand(CLI::App& app);
CommandRunner AddSlurmCommand(CLI::App& app);
CommandRunner AddCompareCommand(CLI::App& app);
CommandRunner AddCheckCommand(CLI::App& app);
CommandRunner AddExportCommand(CLI::App& app);
CommandRunner AddReportCommand(CLI::App& app);

// Prints "famcbench: error: <status>" to stderr and returns the exit status
// for it: 1 for kInternal, 2 for everything else.
int ReportError(const Status& status);

}  // namespace famc::cli
