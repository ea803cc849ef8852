// The merge of results files (DESIGN.md §10), e.g. the shard outputs of one
// sweep (sweep.h), into one results file.
#pragma once

#include <string>
#include <vector>

#include "bench/runner/results.h"
#include "codec/core/status.h"
#include "codec/pipeline/registry.h"

namespace famc {

struct MergeOptions {
  std::vector<std::string> inputs;  // results files, >= 1
  std::string output_path;          // the merged results file
  // Merge even if config_sha256, git_commit or git_dirty differ (each input
  // is recorded in provenance.merged_from either way).
  bool force = false;
  // A shard plan (shard_plan.h), or "": then the merge is also a
  // completeness check. Every input must come from the plan's config
  // (config_sha256) and plan (shard_plan_sha256, when it has one), and every
  // point of the plan must be in exactly one input, as a point or as a failed
  // point (a failed point counts as present; it is listed in failed_points).
  // Otherwise nothing is written and the error lists each missing point with
  // the shard task that owned it, each input file that does not exist, and
  // a point found twice with both files. Not with `force`.
  std::string shard_plan_path;
  Status Validate() const;
};

// Reads every input, checks they agree (config_sha256, git_commit, git_dirty;
// errors name both files and the field), unions sequences (same name must
// have the same input_sha256) and points (a point in two files must have the
// same figures), sorts them, sets provenance.shard = "merged" (and clears
// shard_plan_sha256: the inputs' are in merged_from) and writes the
// output atomically, holding its OutputLock (file_io.h: a sweep writing the
// same file makes the merge fail at once). Returns the merged results.
StatusOr<ResultsFile> MergeResultsFiles(const MergeOptions& options,
                                        const CoderRegistry& registry = CoderRegistry::Builtin());

}  // namespace famc
