// famcbench sweep CONFIG -o RESULTS: runs a config's RD points (bench/runner/sweep.h).
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/sweep.h"

namespace famc::cli {
namespace {

struct SweepArgs {
  std::string config;
  std::string output;
  int jobs = 1;
  std::string shard = "1/1";
  std::string shard_plan;
  bool resume = false;
  std::string filter;
  std::string data_dir;
  Verbosity verbosity = Verbosity::kNormal;
};

// Set by SIGINT/SIGTERM: no new point starts. The handler re-arms the default
// action, so a second Ctrl-C kills at once (finished points are on disk anyway).
std::atomic<bool> g_cancel{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void OnSignal(int sig) {
  g_signal = sig;
  g_cancel.store(true);
  std::signal(sig, SIG_DFL);
}

int RunSweepCommand(const SweepArgs& args) {
  SweepOptions options;
  options.config_path = args.config;
  options.output_path = args.output;
  options.jobs = args.jobs;
  options.resume = args.resume;
  options.filter = args.filter;
  options.shard_plan_path = args.shard_plan;
  options.data_dir = DataDirOr(args.data_dir, options.data_dir);
  if (Status s = ParseShard(args.shard, &options.shard_index, &options.shard_count); !s.ok()) return ReportError(s);
  // --quiet: no progress; --verbose: a detailed line per point, even on a terminal.
  options.progress = args.verbosity >= Verbosity::kNormal ? &std::cerr : nullptr;
  options.progress_interactive = args.verbosity == Verbosity::kNormal && ::isatty(STDERR_FILENO) == 1;
  options.progress_detail = args.verbosity == Verbosity::kVerbose;
  Notes(args.verbosity, Verbosity::kVerbose)
      << "famcbench sweep " << args.config << " -o " << args.output << " --jobs " << args.jobs << " --shard "
      << args.shard << (args.shard_plan.empty() ? "" : " --shard-plan " + args.shard_plan)
      << (args.resume ? " --resume" : "")
      << (args.filter.empty() ? "" : " --filter '" + args.filter + "'") << " --data-dir " << options.data_dir << "\n";
  options.cancel = &g_cancel;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  auto summary = RunSweep(options);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!summary.ok()) return ReportError(summary.status());
  if (summary->interrupted) {
    std::cerr << "famcbench: interrupted (signal " << static_cast<int>(g_signal) << "): " << summary->saved
              << " points saved in " << args.output << "; run the same command with --resume to continue\n";
    return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT);
  }
  Notes(args.verbosity) << args.output << ": " << summary->saved << " points (" << summary->finished << " run now, "
                        << summary->already_present << " already there; " << summary->selected << " of "
                        << summary->planned << " points selected)\n";
  if (!summary->failed.empty()) {
    std::cerr << "famcbench: " << summary->failed.size() << " point" << (summary->failed.size() == 1 ? "" : "s")
              << " failed (recorded in " << args.output
              << " as failed_points, left out of tables and plots; --resume runs them again):\n";
    for (const std::string& f : summary->failed) std::cerr << "  " << f << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

CommandRunner AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run every (sequence x coder label x ladder value) point of CONFIG (configs/README.md): encode -> bytes -> "
      "decode -> metrics, writing RESULTS (results/README.md) atomically after each point. Ctrl-C or SIGTERM: "
      "finished points are kept, exit status 128+signal, --resume continues. A point that fails is recorded as "
      "failed (with its message) and the others go on; the sweep then exits 1 listing them.");
  cmd->add_option("CONFIG", args->config, "sweep config, JSON (configs/README.md)")->required();
  cmd->add_option("-o,--output", args->output,
                  "results file to write, JSON; refused if it exists (unless --resume); locked while the sweep "
                  "runs, so a second sweep or merge into it exits 2; a symlink is written through")
      ->required();
  cmd->add_option("--jobs", args->jobs,
                  "points run in parallel, count in [1, 256] (default: 1); each point uses the config's \"threads\" "
                  "OpenMP threads; the results are the same for any --jobs (apart from timings and memory)");
  cmd->add_option("--shard", args->shard,
                  "i/N: run only the points whose index in the full point list is i-1 modulo N, for N independent "
                  "jobs merged later with `famcbench merge` (default: 1/1)");
  cmd->add_option("--shard-plan", args->shard_plan,
                  "PLAN: with --shard i/N, run exactly the points this shard plan (written by famcbench slurm, "
                  "balanced by expected cost) gives shard i instead of index modulo N; the plan must be CONFIG's "
                  "(config hash) and have N shards (default: none)");
  cmd->add_flag("--resume", args->resume,
                "continue an existing RESULTS made from the same config bytes, commit and shard: its points are "
                "not run again (default: off)");
  cmd->add_option("--filter", args->filter,
                  "SEQ/LABEL: only points whose sequence name and coder label match, '*' a wildcard, e.g. "
                  "\"cow100/*\" or \"*/lift\" (default: every point)");
  cmd->add_option("--data-dir", args->data_dir,
                  "folder of the \"data\" sequence names (default: $FAMC_DATA_DIR if set, else ./data)");
  AddVerbosityFlags(cmd, &args->verbosity,
                    "a line per point even on a terminal, with its encode (and per stage), decode and metrics "
                    "seconds and the peak memory");
  return [args] { return RunSweepCommand(*args); };
}

}  // namespace famc::cli
