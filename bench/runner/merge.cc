#include "bench/runner/merge.h"

#include <map>
#include <utility>

#include "bench/runner/config.h"
#include "bench/runner/provenance.h"
#include "codec/core/file_io.h"

namespace famc {

Status MergeOptions::Validate() const {
  if (inputs.empty()) return InvalidArgumentError("merge: no input results files");
  if (output_path.empty()) return InvalidArgumentError("merge: no output file given (-o)");
  return Status::Ok();
}

StatusOr<ResultsFile> MergeResultsFiles(const MergeOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  // Not into a file a sweep is writing (it would overwrite the merge, or the
  // merge its points).
  RETURN_IF_ERROR(CheckOutputPath(options.output_path));
  ASSIGN_OR_RETURN(const std::unique_ptr<OutputLock> lock, OutputLock::Acquire(options.output_path));
  std::vector<ResultsFile> files;
  for (const std::string& path : options.inputs) {
    ASSIGN_OR_RETURN(ResultsFile f, ReadResultsFile(path, registry));
    files.push_back(std::move(f));
  }
  ResultsFile out;
  out.provenance = files[0].provenance;
  out.provenance.shard = "merged";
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
          {options.inputs[i], p.git_commit, p.git_dirty, p.config_sha256, p.shard, p.machine});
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
