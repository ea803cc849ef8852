// Sweeps on a Slurm cluster (issue 22 §1): `famcbench slurm CONFIG -o OUT
// --shards N` splits the config's points into N shards balanced by expected
// cost (shard_plan.h), writes a job folder beside OUT and submits, through
// Slurm's own `sbatch --parsable`, one job array (task i runs
// `famcbench sweep CONFIG --shard-plan PLAN --shard i/N --resume` into its
// own shard file, so a requeued or resubmitted task continues it) and a
// merge job that starts when the array has ended, whatever its tasks' fate
// (`--dependency=afterany:ARRAY`), and runs `famcbench merge --shard-plan`:
// the merged OUT only when every point of the config is in exactly one shard
// file; otherwise it exits 2 listing each missing point with its task.
//
// The job folder, OUT.slurm/ (JobFolder):
//   plan.json       the shard plan (written once, at the first submission)
//   array.sh        the array's batch script, merge.sh the merge job's
//   shard-i.json    the results of task i (i = 1..N), written by its sweep
//   logs/           shard-i.out (appended on a rerun), merge.out
//   jobs.txt        one line per submission: the job ids and the shards sent
//
// Every sbatch option is given on sbatch's command line (argv, no shell), so
// a path or value with spaces is passed exactly; the scripts hold only the
// commands. Nothing the user had is overwritten: without `resume`, an
// existing OUT or job folder is refused. With `resume`, the plan of the job
// folder is kept (and must be this config's) and only the shards whose file
// is missing or lacks points (or has failed ones) are submitted again, then
// the merge.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/runner/shard_plan.h"
#include "codec/core/status.h"
#include "codec/pipeline/registry.h"

namespace famc {

struct SlurmOptions {
  std::string config_path;               // the sweep config (configs/README.md)
  std::string output_path;               // the merged results file, written by the merge job
  int shards = 0;                        // N, [1, points]; 0 only with `resume` (then the plan's)
  std::string partition;                 // sbatch --partition, "" = the cluster's default
  std::string time;                      // sbatch --time (Slurm's formats: "30", "1:00:00", "1-0"), "" = default
  std::string mem;                       // sbatch --mem ("4G"), "" = default
  int cpus_per_task = 0;                 // sbatch --cpus-per-task; 0 = jobs x the config's threads (1 when unset)
  std::vector<std::string> sbatch_args;  // more sbatch options, each one argument ("--account=x")
  int jobs = 1;                          // --jobs of each task's sweep, [1, 256]
  std::string data_dir = "data";         // the sweep's --data-dir (made absolute in the scripts)
  bool dry_run = false;                  // print the plan, the commands and the scripts; submit nothing
  bool resume = false;                   // resubmit the incomplete shards of an earlier submission
  std::string famcbench_path;            // the famcbench the scripts run, absolute
  std::string sbatch = "sbatch";         // the submit command (looked up on PATH without a '/')
  Status Validate() const;
};

// The files of a submission (see the file comment), all absolute.
struct JobFolder {
  std::string dir;                         // OUT + ".slurm"
  std::string plan;                        // dir/plan.json
  std::string array_script;                // dir/array.sh
  std::string merge_script;                // dir/merge.sh
  std::string logs;                        // dir/logs
  std::string jobs_log;                    // dir/jobs.txt
  std::string ShardFile(int shard) const;  // dir/shard-<shard>.json
};
JobFolder JobFolderFor(const std::string& output_path);

// What a submission sends: the two batch scripts and each sbatch command
// (argv without the script and the merge's dependency, which needs the
// array's id).
struct SlurmBatch {
  std::vector<int> shards;                 // array tasks to run (all, or the incomplete ones on resume)
  std::string array_spec;                  // "1-4" or "2,4": sbatch --array
  std::string array_script;                // text of array.sh
  std::string merge_script;                // text of merge.sh
  std::vector<std::string> array_command;  // sbatch --parsable ... (script last)
  std::vector<std::string> merge_command;  // sbatch --parsable ... (--dependency added when submitted)
};

// The scripts and commands for `shards` of `plan` (pure: for tests and the
// dry run). `data_dir` and the paths in `folder` must be absolute;
// `config_threads` is the config's threads (0 = unset).
SlurmBatch MakeSlurmBatch(const SlurmOptions& options, const JobFolder& folder, const ShardPlan& plan,
                          const std::vector<int>& shards, int config_threads, const std::string& config_name,
                          const std::string& working_dir);

// "1-4" for 1..4 in a row, "2,4" for 2 and 4, "1-2,4-6,9": every run as a-b.
std::string ArraySpec(const std::vector<int>& shards);
// `args` as one line of POSIX shell text (each word quoted when it needs it).
std::string ShellCommandLine(const std::vector<std::string>& args);

struct SlurmSubmission {
  std::string array_job_id;  // "" when no shard needed running (resume of a finished array)
  std::string merge_job_id;  // "" when nothing was submitted (OUT complete, or a dry run)
  std::vector<int> shards;   // the array tasks submitted
};

// Plans (or, with resume, reads the plan and finds the incomplete shards),
// writes the job folder and submits; the plan summary, the job ids and the
// commands to follow them (squeue, sacct) go to `out`. A dry run writes
// nothing and prints the plan, the sbatch commands and the scripts.
// Errors (kInvalidArgument, nothing submitted unless said): --shards outside
// [1, points]; no sbatch (how to install Slurm, or run `famcbench sweep`
// here); OUT or the job folder existing without resume; with resume, no
// plan, a plan or a shard file from another config, a shard file of another
// commit; sbatch failing (its message; when the array was submitted and the
// merge not, the command to submit the merge by hand).
StatusOr<SlurmSubmission> SubmitSlurmSweep(const SlurmOptions& options, std::ostream& out,
                                           const CoderRegistry& registry = CoderRegistry::Builtin());

}  // namespace famc
