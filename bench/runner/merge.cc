#include "bench/runner/merge.h"

#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "bench/runner/config.h"
#include "bench/runner/provenance.h"
#include "bench/runner/shard_plan.h"
#include "codec/core/file_io.h"

namespace famc {

Status MergeOptions::Validate() const {
  if (inputs.empty()) return InvalidArgumentError("merge: no input results files");
  if (output_path.empty()) return InvalidArgumentError("merge: no output file given (-o)");
  if (force && !shard_plan_path.empty())
    return InvalidArgumentError("merge: --force and --shard-plan exclude each other (a plan's shards are one config's)");
  return Status::Ok();
}

namespace {

// The completeness check of MergeOptions::shard_plan_path, before anything
// is read as a whole: inputs that do not exist are part of the report, not a
// read error, so that every missing point is named at once.
Status CheckAgainstPlan(const MergeOptions& options, const CoderRegistry& registry) {
  std::string plan_sha256;
  ASSIGN_OR_RETURN(const ShardPlan plan, ReadShardPlan(options.shard_plan_path, &plan_sha256));
  std::map<std::string, size_t> plan_index;  // identity -> into plan.points
  for (size_t i = 0; i < plan.points.size(); ++i)
    plan_index[PointIdentity(plan.points[i].sequence, plan.points[i].descriptor)] = i;
  std::vector<std::string> where(plan.points.size());  // the input that has each point ("" = none yet)
  std::vector<std::string> absent_files;
  for (const std::string& path : options.inputs) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      absent_files.push_back(path);
      continue;
    }
    ASSIGN_OR_RETURN(const ResultsFile f, ReadResultsFile(path, registry));
    if (f.provenance.config_sha256 != plan.config_sha256)
      return InvalidArgumentError("merge: " + path + " is from another config: its config_sha256 is " +
                                  f.provenance.config_sha256 + ", the plan " + options.shard_plan_path + "'s " +
                                  plan.config_sha256 + " (" + plan.config_path + ")");
    if (!f.provenance.shard_plan_sha256.empty() && f.provenance.shard_plan_sha256 != plan_sha256)
      return InvalidArgumentError("merge: " + path + " (shard " + f.provenance.shard +
                                  ") was made with another shard plan: shard_plan_sha256 " +
                                  f.provenance.shard_plan_sha256 + ", but " + options.shard_plan_path + " has " +
                                  plan_sha256);
    auto note = [&](const std::string& sequence, const std::string& label, const std::string& descriptor) -> Status {
      const auto it = plan_index.find(PointIdentity(sequence, descriptor));
      if (it == plan_index.end())
        return InvalidArgumentError("merge: " + path + ": point " + ShardPlan::PointName(sequence, label, descriptor) +
                                    " is not in the plan " + options.shard_plan_path);
      std::string& first = where[it->second];
      if (!first.empty())
        return InvalidArgumentError("merge: point " + ShardPlan::PointName(sequence, label, descriptor) +
                                    " (shard task " + std::to_string(plan.points[it->second].shard) +
                                    "'s) is twice: in " + first + " and in " + path +
                                    " (each point must be in exactly one shard file)");
      first = path;
      return Status::Ok();
    };
    for (const PointResult& p : f.points) RETURN_IF_ERROR(note(p.sequence, p.label, p.descriptor));
    for (const FailedPoint& p : f.failed) RETURN_IF_ERROR(note(p.sequence, p.label, p.descriptor));
  }
  std::string missing;
  size_t count = 0;
  std::set<int> tasks;
  for (size_t i = 0; i < plan.points.size(); ++i) {
    if (!where[i].empty()) continue;
    const ShardPlanPoint& p = plan.points[i];
    missing += "\n  " + ShardPlan::PointName(p.sequence, p.label, p.descriptor) + ": shard task " +
               std::to_string(p.shard) + " of " + std::to_string(plan.shards);
    tasks.insert(p.shard);
    ++count;
  }
  if (count == 0) return Status::Ok();
  std::string task_list;
  for (int t : tasks) task_list += (task_list.empty() ? "" : ",") + std::to_string(t);
  std::string text = "merge: incomplete: " + std::to_string(count) + " of " + std::to_string(plan.points.size()) +
                     " points of the plan " + options.shard_plan_path + " are in no input (shard tasks " + task_list +
                     "); " + options.output_path +
                     " not written, the shard files are kept; `famcbench slurm ... --resume` reruns those shards:" +
                     missing;
  for (const std::string& f : absent_files) text += "\n  input " + f + " does not exist";
  return InvalidArgumentError(text);
}

}  // namespace

StatusOr<ResultsFile> MergeResultsFiles(const MergeOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  // Not into a file a sweep is writing (it would overwrite the merge, or the
  // merge its points).
  RETURN_IF_ERROR(CheckOutputPath(options.output_path));
  ASSIGN_OR_RETURN(const std::unique_ptr<OutputLock> lock, OutputLock::Acquire(options.output_path));
  if (!options.shard_plan_path.empty()) RETURN_IF_ERROR(CheckAgainstPlan(options, registry));
  std::vector<ResultsFile> files;
  for (const std::string& path : options.inputs) {
    ASSIGN_OR_RETURN(ResultsFile f, ReadResultsFile(path, registry));
    files.push_back(std::move(f));
  }
  ResultsFile out;
  out.provenance = files[0].provenance;
  out.provenance.shard = "merged";
  out.provenance.shard_plan_sha256.clear();
  out.provenance.date = UtcNow();
  out.provenance.merged_from.clear();
  out.config = files[0].config;
  std::map<std::string, std::pair<size_t, size_t>> seen;  // identity -> (file, point)
  std::map<std::string, size_t> sequence_file;            // name -> file it came from
  for (size_t i = 0; i < files.size(); ++i) {
    const Provenance& p = files[i].provenance;
    const Provenance& p0 = files[0].provenance;
    const std::pair<const char*, bool> agree[] = {{"config_sha256", p.config_sha256 == p0.config_sha256},
                                                  {"git_commit", p.git_commit == p0.git_commit},
                                                  {"git_dirty", p.git_dirty == p0.git_dirty}};
    for (const auto& [field, same] : agree)
      if (!same && !options.force)
        return InvalidArgumentError("merge: " + options.inputs[0] + " and " + options.inputs[i] +
                                    " differ in provenance." + field +
                                    " (results of different configs or builds; --force merges them anyway)");
    for (const MergedFrom& m : p.merged_from) out.provenance.merged_from.push_back(m);
    if (p.merged_from.empty())
      out.provenance.merged_from.push_back(
          {options.inputs[i], p.git_commit, p.git_dirty, p.config_sha256, p.shard, p.machine, p.shard_plan_sha256});
    for (const SequenceResult& s : files[i].sequences) {
      auto it = sequence_file.find(s.name);
      if (it == sequence_file.end()) {
        sequence_file[s.name] = i;
        out.sequences.push_back(s);
        continue;
      }
      for (const SequenceResult& t : out.sequences)
        if (t.name == s.name && t.input_sha256 != s.input_sha256)
          return InvalidArgumentError("merge: sequence '" + s.name + "' has input_sha256 " + t.input_sha256 + " in " +
                                      options.inputs[it->second] + " but " + s.input_sha256 + " in " +
                                      options.inputs[i]);
    }
    for (size_t k = 0; k < files[i].points.size(); ++k) {
      const PointResult& point = files[i].points[k];
      const std::string id = PointIdentity(point.sequence, point.descriptor);
      auto it = seen.find(id);
      if (it == seen.end()) {
        seen[id] = {i, k};
        out.points.push_back(point);
      } else if (!SameFigures(files[it->second.first].points[it->second.second], point)) {
        return InvalidArgumentError("merge: point (" + point.sequence + ", " + point.descriptor + ") is in " +
                                    options.inputs[it->second.first] + " (points[" + std::to_string(it->second.second) +
                                    "]) and " + options.inputs[i] + " (points[" + std::to_string(k) +
                                    "]) with different figures");
      }
    }
  }
  // A failed point stays failed only where no input has it as a point.
  std::map<std::string, bool> failed_seen;
  for (const ResultsFile& f : files)
    for (const FailedPoint& p : f.failed) {
      const std::string id = PointIdentity(p.sequence, p.descriptor);
      if (seen.count(id) || failed_seen[id]) continue;
      failed_seen[id] = true;
      out.failed.push_back(p);
    }
  // Results order comes from the (first file's) config; with --force, points
  // of other configs follow (SortPoints).
  auto config = ParseConfig(out.config, options.inputs[0] + ": config", registry);
  if (!config.ok()) return config.status();
  SortPoints(*config, &out.points);
  SortPoints(*config, &out.failed);
  std::map<std::string, SequenceResult> by_name;
  for (SequenceResult& s : out.sequences) by_name[s.name] = std::move(s);
  out.sequences = UsedSequences(*config, by_name, out.points);
  RETURN_IF_ERROR(WriteResultsFile(options.output_path, out));
  return out;
}

}  // namespace famc
