#include "bench/runner/slurm.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <span>
#include <unistd.h>

#include "bench/runner/config.h"
#include "bench/runner/provenance.h"
#include "bench/runner/results.h"
#include "bench/runner/sequence_input.h"
#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"
#include "codec/external/subprocess.h"

namespace fs = std::filesystem;

namespace famc {
namespace {

// sbatch only talks to the controller: a minute is ample, and a hung
// controller must not hang famcbench.
constexpr double kSbatchTimeoutSeconds = 120;

std::string Absolute(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

// Slurm expands '%' in --output file names ("%a": the array task); a '%' of
// the path itself is written "%%".
std::string SlurmFilePattern(const std::string& path) {
  std::string s;
  for (char c : path) s += c == '%' ? std::string("%%") : std::string(1, c);
  return s;
}

// A job name of the config's name: letters, digits, '_', '-', '.'.
std::string JobName(const std::string& config_name) {
  std::string s = "famc-";
  for (char c : config_name)
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return s;
}

std::string ShellQuote(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./=:,@%+-").find(c) != std::string::npos;
  });
  if (plain) return word;
  std::string s = "'";
  for (char c : word) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

bool HasNewline(const std::string& s) { return s.find_first_of("\n\r") != std::string::npos; }

// The program `name` would run as: itself with a '/', else the first
// executable of that name on PATH; "" when there is none.
std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "";
  while (true) {
    const size_t colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    if (colon == std::string_view::npos) return "";
    rest.remove_prefix(colon + 1);
  }
}

// Runs an sbatch command line and returns the job id it printed
// (`--parsable`: "ID" or "ID;CLUSTER").
StatusOr<std::string> Sbatch(const std::vector<std::string>& argv, const std::string& what) {
  ASSIGN_OR_RETURN(const ProcessResult r, RunProcess(argv, kSbatchTimeoutSeconds, "slurm: " + what));
  if (!r.ok())
    return InvalidArgumentError("slurm: " + what + ": sbatch " + r.Describe(kSbatchTimeoutSeconds) + ":\n" +
                                r.StderrLastLines(10) + (r.StderrLastLines(10).empty() ? "" : "\n") +
                                "  command: " + ShellCommandLine(argv));
  std::string id = r.stdout_text.substr(0, r.stdout_text.find(';'));
  while (!id.empty() && std::isspace(static_cast<unsigned char>(id.back()))) id.pop_back();
  if (id.empty() ||
      !std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return InvalidArgumentError("slurm: " + what + ": sbatch --parsable printed '" + r.stdout_text +
                                "', not a job id; command: " + ShellCommandLine(argv));
  return id;
}

Status WriteText(const std::string& path, const std::string& text, bool executable) {
  RETURN_IF_ERROR(WriteFileAtomic(path, text));
  std::error_code ec;
  if (executable)
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add,
                    ec);
  return Status::Ok();
}

// The shards of `plan` a resume must run again, after checking that each
// existing shard file belongs to this plan and this build.
StatusOr<std::vector<int>> IncompleteShards(const ShardPlan& plan, const std::string& plan_sha256,
                                            const JobFolder& folder, const CoderRegistry& registry, std::ostream& out) {
  const std::string commit = CurrentProvenance().git_commit;
  std::vector<int> shards;
  for (int i = 1; i <= plan.shards; ++i) {
    const std::string file = folder.ShardFile(i);
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      out << "  shard " << i << ": " << file << " missing (task " << i << " wrote no point): resubmitted\n";
      shards.push_back(i);
      continue;
    }
    // A task still writing its file holds its lock: resubmitting it now would
    // only make the new task fail on that lock.
    {
      auto lock = OutputLock::Acquire(file);
      if (!lock.ok())
        return InvalidArgumentError("slurm: cannot resume: " + lock.status().message() +
                                    " (its array task still runs: wait until squeue no longer lists it)");
    }
    ASSIGN_OR_RETURN(const ResultsFile f, ReadResultsFile(file, registry));
    if (f.provenance.config_sha256 != plan.config_sha256)
      return InvalidArgumentError("slurm: cannot resume: " + file + " (shard " + std::to_string(i) +
                                  ") is from another config: config_sha256 " + f.provenance.config_sha256 +
                                  ", the plan's " + plan.config_sha256);
    if (f.provenance.shard_plan_sha256 != plan_sha256)
      return InvalidArgumentError("slurm: cannot resume: " + file + " (shard " + std::to_string(i) +
                                  ") was made with another shard plan than " + folder.plan);
    if (f.provenance.git_commit != commit)
      return InvalidArgumentError("slurm: cannot resume: " + file + " (shard " + std::to_string(i) +
                                  ") was made by git commit " + f.provenance.git_commit + ", this famcbench is " +
                                  commit +
                                  " (a resumed shard must be the same build: rebuild that commit, or "
                                  "submit into a new output)");
    const std::vector<size_t> left = ShardPointsNotDone(plan, i, f);
    if (left.empty()) {
      out << "  shard " << i << ": complete\n";
      continue;
    }
    out << "  shard " << i << ": " << left.size() << " of " << plan.ShardPoints()[static_cast<size_t>(i - 1)]
        << " points missing or failed: resubmitted\n";
    shards.push_back(i);
  }
  return shards;
}

}  // namespace

Status SlurmOptions::Validate() const {
  if (config_path.empty()) return InvalidArgumentError("slurm: no config file given");
  if (output_path.empty()) return InvalidArgumentError("slurm: no output file given (-o)");
  if (shards < 0 || (shards == 0 && !resume))
    return InvalidArgumentError("slurm: --shards " + std::to_string(shards) +
                                " is below 1 (the number of array tasks, at most the config's points)");
  if (jobs < 1 || jobs > 256)
    return InvalidArgumentError("slurm: --jobs " + std::to_string(jobs) + " is outside [1, 256]");
  if (cpus_per_task < 0 || cpus_per_task > 65536)
    return InvalidArgumentError("slurm: --cpus-per-task " + std::to_string(cpus_per_task) + " is outside [1, 65536]");
  for (const auto& [name, value] : {std::pair<const char*, const std::string*>{"--partition", &partition},
                                    std::pair<const char*, const std::string*>{"--time", &time},
                                    std::pair<const char*, const std::string*>{"--mem", &mem}})
    if (HasNewline(*value))
      return InvalidArgumentError(std::string("slurm: ") + name + ": a line break is not a value");
  for (const std::string& a : sbatch_args)
    if (a.empty() || a[0] != '-' || HasNewline(a))
      return InvalidArgumentError("slurm: --sbatch-arg '" + a +
                                  "': expected one sbatch option, e.g. --sbatch-arg=--account=proj (one line)");
  if (famcbench_path.empty() || famcbench_path[0] != '/')
    return InvalidArgumentError("slurm: the famcbench the tasks run must be an absolute path, got '" + famcbench_path +
                                "'");
  if (sbatch.empty()) return InvalidArgumentError("slurm: no sbatch command");
  return Status::Ok();
}

std::string JobFolder::ShardFile(int shard) const { return dir + "/shard-" + std::to_string(shard) + ".json"; }

JobFolder JobFolderFor(const std::string& output_path) {
  JobFolder f;
  f.dir = Absolute(output_path) + ".slurm";
  f.plan = f.dir + "/plan.json";
  f.array_script = f.dir + "/array.sh";
  f.merge_script = f.dir + "/merge.sh";
  f.logs = f.dir + "/logs";
  f.jobs_log = f.dir + "/jobs.txt";
  return f;
}

std::string ArraySpec(const std::vector<int>& shards) {
  std::string s;
  for (size_t i = 0; i < shards.size();) {
    size_t j = i;
    while (j + 1 < shards.size() && shards[j + 1] == shards[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(shards[i]);
    if (j > i) s += "-" + std::to_string(shards[j]);
    i = j + 1;
  }
  return s;
}

std::string ShellCommandLine(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + ShellQuote(a);
  return s;
}

SlurmBatch MakeSlurmBatch(const SlurmOptions& options, const JobFolder& folder, const ShardPlan& plan,
                          const std::vector<int>& shards, int config_threads, const std::string& config_name,
                          const std::string& working_dir) {
  SlurmBatch b;
  b.shards = shards;
  b.array_spec = ArraySpec(shards);
  const std::string n = std::to_string(plan.shards);
  const std::string config = Absolute(options.config_path);
  const std::string output = Absolute(options.output_path);
  const std::string famc = ShellQuote(options.famcbench_path);

  b.array_script =
      "#!/bin/bash\n"
      "# famcbench slurm: array task i runs shard i of " +
      n + " of " + config +
      "\n"
      "# (the points the shard plan gives it; the plan: " +
      folder.plan +
      ").\n"
      "# --resume: a requeued or resubmitted task continues its own shard file.\n"
      "set -eu\n"
      ": \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit with sbatch --array=1-" +
      n +
      "}\"\n"
      "exec " +
      famc + " sweep " + ShellQuote(config) + " --shard-plan " + ShellQuote(folder.plan) +
      " --shard \"${SLURM_ARRAY_TASK_ID}/" + n + "\" --resume -o " + ShellQuote(folder.dir) +
      "/shard-\"${SLURM_ARRAY_TASK_ID}\".json --jobs " + std::to_string(options.jobs) + " --data-dir " +
      ShellQuote(Absolute(options.data_dir)) + "\n";
  std::string inputs;
  for (int i = 1; i <= plan.shards; ++i) inputs += " " + ShellQuote(folder.ShardFile(i));
  b.merge_script =
      "#!/bin/bash\n"
      "# famcbench slurm: after the array job, merge the " +
      n + " shard files into " + output +
      "\n"
      "# when every point of the plan is in exactly one of them; else exit 2 listing\n"
      "# the missing points with their task (the shard files are kept).\n"
      "set -eu\n"
      "exec " +
      famc + " merge --shard-plan " + ShellQuote(folder.plan) + inputs + " -o " + ShellQuote(output) + "\n";

  const int cpus = options.cpus_per_task > 0 ? options.cpus_per_task : options.jobs * std::max(config_threads, 1);
  auto common = [&](std::vector<std::string>* argv) {
    argv->push_back("--chdir=" + working_dir);
    argv->push_back("--open-mode=append");
    if (!options.partition.empty()) argv->push_back("--partition=" + options.partition);
    if (!options.time.empty()) argv->push_back("--time=" + options.time);
    if (!options.mem.empty()) argv->push_back("--mem=" + options.mem);
  };
  b.array_command = {options.sbatch, "--parsable", "--job-name=" + JobName(config_name), "--array=" + b.array_spec,
                     "--output=" + SlurmFilePattern(folder.logs) + "/shard-%a.out"};
  common(&b.array_command);
  b.array_command.push_back("--cpus-per-task=" + std::to_string(cpus));
  b.array_command.insert(b.array_command.end(), options.sbatch_args.begin(), options.sbatch_args.end());
  b.array_command.push_back(folder.array_script);
  b.merge_command = {options.sbatch, "--parsable", "--job-name=" + JobName(config_name) + "-merge",
                     "--output=" + SlurmFilePattern(folder.logs) + "/merge.out"};
  common(&b.merge_command);
  b.merge_command.push_back("--cpus-per-task=1");
  b.merge_command.insert(b.merge_command.end(), options.sbatch_args.begin(), options.sbatch_args.end());
  b.merge_command.push_back(folder.merge_script);
  return b;
}

StatusOr<SlurmSubmission> SubmitSlurmSweep(const SlurmOptions& options, std::ostream& out,
                                           const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  SlurmOptions opts = options;
  if (!options.dry_run) {
    const std::string sbatch = FindProgram(options.sbatch);
    if (sbatch.empty())
      return InvalidArgumentError(
          "slurm: no '" + options.sbatch +
          "' on PATH: famcbench slurm submits through Slurm's sbatch. Run it on "
          "a cluster's login node, or install Slurm's client here (Debian: scripts/install-deps.sh --slurm; "
          "scripts/test-slurm.sh starts a one-node cluster), or run the sweep on this machine instead: "
          "famcbench sweep " +
          options.config_path + " -o " + options.output_path + " --jobs 2");
    opts.sbatch = sbatch;
  }
  const JobFolder folder = JobFolderFor(options.output_path);
  std::string config_bytes;
  ASSIGN_OR_RETURN(const SweepConfig config, ReadConfig(options.config_path, registry, &config_bytes));
  ASSIGN_OR_RETURN(const std::vector<PlannedPoint> points, PlanPoints(config, registry));
  const std::string config_sha256 =
      Sha256Hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(config_bytes.data()), config_bytes.size()));
  std::error_code ec;
  const bool output_exists = fs::exists(options.output_path, ec);

  ShardPlan plan;
  std::vector<int> shards;
  if (!options.resume) {
    // Nothing the user had is overwritten: neither OUT nor an earlier job folder.
    if (output_exists)
      return InvalidArgumentError(options.output_path +
                                  ": already exists: use --resume to continue its Slurm "
                                  "sweep, or remove it");
    if (fs::exists(folder.dir, ec))
      return InvalidArgumentError(folder.dir +
                                  ": already exists (an earlier submission): use --resume to "
                                  "continue it, or remove it");
    if (static_cast<size_t>(options.shards) > points.size())
      return InvalidArgumentError(options.config_path + ": --shards " + std::to_string(options.shards) +
                                  " is more than the config's " + std::to_string(points.size()) +
                                  " points (each array task runs at least one)");
    RETURN_IF_ERROR(CheckOutputPath(options.output_path));
    // V x F of each sequence, read as the sweep reads it (frame range applied).
    std::vector<uint64_t> vertex_frames;
    for (size_t s = 0; s < config.sequences.size(); ++s) {
      ASSIGN_OR_RETURN(const LoadedSequence loaded,
                       LoadSequence(config, s, options.config_path, Absolute(options.data_dir)));
      vertex_frames.push_back(static_cast<uint64_t>(loaded.result.facts.num_vertices) *
                              static_cast<uint64_t>(loaded.result.facts.num_frames));
    }
    ASSIGN_OR_RETURN(plan,
                     MakeShardPlan(config, points, vertex_frames, options.shards, options.config_path, config_sha256));
    for (int i = 1; i <= plan.shards; ++i) shards.push_back(i);
    out << ShardPlanSummary(plan);
  } else {
    if (!fs::exists(folder.plan, ec))
      return InvalidArgumentError("slurm: cannot resume: " + folder.plan +
                                  " does not exist (no earlier submission into " + options.output_path +
                                  "; submit without --resume)");
    std::string plan_sha256;
    ASSIGN_OR_RETURN(plan, ReadShardPlan(folder.plan, &plan_sha256));
    RETURN_IF_ERROR(CheckShardPlan(plan, folder.plan, options.config_path, config_sha256, points));
    if (options.shards != 0 && options.shards != plan.shards)
      return InvalidArgumentError("slurm: cannot resume with --shards " + std::to_string(options.shards) + ": " +
                                  folder.plan + " has " + std::to_string(plan.shards) +
                                  " shards (leave --shards out, or give " + std::to_string(plan.shards) + ")");
    out << ShardPlanSummary(plan) << "resume: the shard files of " << folder.dir << ":\n";
    ASSIGN_OR_RETURN(shards, IncompleteShards(plan, plan_sha256, folder, registry, out));
    if (shards.empty() && output_exists) {
      out << "every shard is complete and " << options.output_path << " exists: nothing to submit\n";
      return SlurmSubmission{};
    }
  }

  const SlurmBatch batch =
      MakeSlurmBatch(opts, folder, plan, shards, config.threads, config.name, fs::current_path(ec).string());
  if (options.dry_run) {
    out << "dry run: nothing written, nothing submitted. It would write " << folder.dir
        << "/ (plan.json, array.sh, merge.sh, shard-<i>.json, logs/) and run:\n";
    if (!shards.empty()) out << "  " << ShellCommandLine(batch.array_command) << "\n";
    std::vector<std::string> merge = batch.merge_command;
    if (!shards.empty()) merge.insert(merge.end() - 1, "--dependency=afterany:ARRAY_JOB_ID");
    out << "  " << ShellCommandLine(merge) << "\n";
    out << "==> " << folder.array_script << " <==\n" << batch.array_script;
    out << "==> " << folder.merge_script << " <==\n" << batch.merge_script;
    return SlurmSubmission{"", "", shards};
  }

  fs::create_directories(folder.logs, ec);
  if (ec) return IoError(folder.logs + ": cannot create the job folder: " + ec.message());
  if (!options.resume) RETURN_IF_ERROR(WriteShardPlan(folder.plan, plan));
  RETURN_IF_ERROR(WriteText(folder.array_script, batch.array_script, true));
  RETURN_IF_ERROR(WriteText(folder.merge_script, batch.merge_script, true));

  SlurmSubmission sub;
  sub.shards = shards;
  if (!shards.empty()) {
    ASSIGN_OR_RETURN(sub.array_job_id, Sbatch(batch.array_command, "the job array"));
  }
  std::vector<std::string> merge = batch.merge_command;
  if (!sub.array_job_id.empty()) merge.insert(merge.end() - 1, "--dependency=afterany:" + sub.array_job_id);
  auto merge_id = Sbatch(merge, "the merge job");
  if (!merge_id.ok() && !sub.array_job_id.empty())
    return InvalidArgumentError(merge_id.status().message() + "\n  the job array " + sub.array_job_id +
                                " was submitted and runs; submit the merge by hand: " + ShellCommandLine(merge));
  if (!merge_id.ok()) return merge_id.status();
  sub.merge_job_id = *merge_id;

  std::ofstream log(folder.jobs_log, std::ios::app);
  log << UtcNow() << " array " << (sub.array_job_id.empty() ? "-" : sub.array_job_id) << " shards "
      << (shards.empty() ? "-" : batch.array_spec) << " merge " << sub.merge_job_id << "\n";
  if (!log.flush()) return IoError(folder.jobs_log + ": cannot append the job ids");

  const std::string both = sub.array_job_id.empty() ? sub.merge_job_id : sub.array_job_id + "," + sub.merge_job_id;
  if (!sub.array_job_id.empty())
    out << "array job: " << sub.array_job_id << " (tasks " << batch.array_spec << " of " << plan.shards
        << ": famcbench sweep --shard-plan into " << folder.dir << "/shard-<task>.json)\n";
  out << "merge job: " << sub.merge_job_id << " (famcbench merge --shard-plan into " << options.output_path
      << (sub.array_job_id.empty() ? "" : "; starts when the array has ended: afterany:" + sub.array_job_id) << ")\n"
      << "  follow them:  squeue -j " << both << "\n"
      << "  afterwards:   sacct -j " << both << " --format=JobID,JobName%24,State,ExitCode,Elapsed\n"
      << "  logs:         " << folder.logs << "/shard-<task>.out, " << folder.logs << "/merge.out\n"
      << "  if the merge reports missing points: famcbench slurm " << options.config_path << " -o "
      << options.output_path << " --resume\n";
  return sub;
}

}  // namespace famc
