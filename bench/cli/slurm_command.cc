// famcbench slurm CONFIG -o OUT --shards N: a sweep as a Slurm job array plus
// a merge job (bench/runner/slurm.h).
#include <filesystem>
#include <iostream>
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/slurm.h"

namespace famc::cli {

CommandRunner AddSlurmCommand(CLI::App& app) {
  auto options = std::make_shared<SlurmOptions>();
  CLI::App* cmd = app.add_subcommand(
      "slurm",
      "Run CONFIG's sweep on a Slurm cluster: split its points into N shards balanced by expected cost "
      "(V x F x a per-coder weight), write a job folder OUT.slurm/ (plan.json, array.sh, merge.sh, "
      "shard-<i>.json, logs/) and submit with sbatch one job array (task i: famcbench sweep --shard-plan "
      "--shard i/N --resume) and a merge job after it (afterany) that writes OUT only when every point is in "
      "exactly one shard file, else exits 2 listing the missing points with their task. Prints the job ids and "
      "the squeue / sacct commands to follow them.");
  cmd->add_option("CONFIG", options->config_path, "sweep config, JSON (configs/README.md)")->required();
  cmd->add_option("-o,--output", options->output_path,
                  "merged results file the merge job writes, JSON; refused if it (or OUT.slurm/) exists, unless "
                  "--resume")
      ->required();
  cmd->add_option("--shards", options->shards,
                  "array tasks, count in [1, points of CONFIG]; required unless --resume (then the plan's)");
  cmd->add_option("--partition", options->partition, "sbatch --partition (default: the cluster's)");
  cmd->add_option("--time", options->time,
                  "sbatch --time per task, Slurm's formats: minutes, H:MM:SS, D-HH (default: the partition's)");
  cmd->add_option("--mem", options->mem, "sbatch --mem per task, e.g. 4G (default: the partition's)");
  cmd->add_option("--cpus-per-task", options->cpus_per_task,
                  "sbatch --cpus-per-task, count (default: --jobs x the config's \"threads\", 1 when unset)");
  cmd->add_option("--sbatch-arg", options->sbatch_args,
                  "one more sbatch option for both jobs, repeatable, e.g. --sbatch-arg=--account=proj "
                  "(default: none)");
  cmd->add_option("--jobs", options->jobs, "--jobs of each task's sweep, count in [1, 256] (default: 1)");
  cmd->add_option("--data-dir", options->data_dir,
                  "folder of the \"data\" sequence names, made absolute for the tasks (default: $FAMC_DATA_DIR if "
                  "set, else ./data)");
  cmd->add_flag("--dry-run", options->dry_run,
                "print the shard plan (points and expected seconds per shard), the sbatch commands and the batch "
                "scripts; write and submit nothing (default: off)");
  cmd->add_flag("--resume", options->resume,
                "continue an earlier submission into OUT: keep its plan, resubmit only the shards whose file is "
                "missing, lacks points or has failed ones, then the merge (default: off)");
  return [options, cmd] {
    SlurmOptions o = *options;
    o.data_dir = DataDirOr(cmd->count("--data-dir") != 0 ? o.data_dir : "", o.data_dir);
    // The tasks run this very binary.
    std::error_code ec;
    o.famcbench_path = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    return RunCommand([&]() -> Status { return SubmitSlurmSweep(o, std::cout).status(); });
  };
}

}  // namespace famc::cli
