// The experiment runner (DESIGN.md §10, issue 5 §1-3): a config's points,
// each run by RunPoint (point_runner.h: Encode -> bytes -> Decode(bytes) ->
// ComputeDistortion(input, decoded) + ComputeRate) on a pool of worker
// threads, written to a results file (results.h) after every finished point.
// Shard outputs are combined by MergeResultsFiles (merge.h).
//
// Guarantees:
//  - The output is rewritten atomically after each point, sorted in results
//    order, so an interrupted sweep (signal, kill, crash) loses no finished
//    point, and the file is the same whatever `jobs` (apart from timings,
//    peak_rss_bytes and provenance.date).
//  - One writer per output: the sweep holds an OutputLock (file_io.h) on it
//    from the start; a second sweep (or merge) into the same file fails at
//    once naming it, whatever its --filter or --shard.
//  - An existing output is never overwritten without `resume`; with it, the
//    existing file must come from the same config bytes (config_sha256), the
//    same git commit and shard (and shard plan), and its points are not
//    recomputed.
//  - Sequences are read once each (frame range applied) and shared by the
//    points; an input whose hash changed since the resumed file is an error.
//  - Errors name the config (and key path) or the point; non-OK statuses are
//    kInvalidArgument (bad input) except broken invariants (kInternal).
#pragma once

#include <atomic>
#include <functional>
#include <iosfwd>
#include <string>

#include "bench/runner/config.h"
#include "codec/core/status.h"

namespace famc {

struct SweepOptions {
  std::string config_path;            // the config file (configs/README.md)
  std::string output_path;            // the results file (results/README.md)
  std::string data_dir = "data";      // folder that "data" sequence names are looked up in
  int jobs = 1;                       // points run at once (std::thread workers), [1, 256];
                                      // each point uses the config's `threads` OpenMP threads
  int shard_index = 1;                // run only points with plan index % shard_count == shard_index - 1
  int shard_count = 1;                // 1 <= shard_index <= shard_count
  // A shard plan file (shard_plan.h), or "": then shard i/N runs exactly the
  // points the plan gives shard i instead of index modulo N. The plan must
  // be this config's (config_sha256) and have N shards; its SHA-256 goes
  // into provenance.shard_plan_sha256, and --resume requires the same plan.
  std::string shard_plan_path;
  bool resume = false;                // continue an existing output instead of refusing it
  std::string filter;                 // "SEQ/LABEL" with '*' wildcards ("cow100/*"); "" = every point
  std::ostream* progress = nullptr;   // progress stream (stderr in the CLI); nullptr = silent
  bool progress_interactive = false;  // one updating line (a terminal) instead of a line per point
  // With a line per point: the plan (points planned, selected, to run) first,
  // and each line also gives encode / decode / metrics seconds, the encoder's
  // stages and the peak resident memory (the CLI's --verbose).
  bool progress_detail = false;
  // Cancellation: once *cancel is true no new point starts; running points
  // finish and are saved; RunSweep returns with `interrupted` set.
  const std::atomic<bool>* cancel = nullptr;
  // Test hook, called after each point is saved, with the number of points
  // finished in this run (called under the runner's lock: keep it short).
  std::function<void(size_t)> on_point_saved;

  // Names the bad field and its range.
  Status Validate() const;
};

struct SweepSummary {
  size_t planned = 0;          // points in the whole config
  size_t selected = 0;         // after --shard and --filter
  size_t already_present = 0;  // selected points found in the resumed output
  size_t finished = 0;         // points run and saved by this call
  size_t saved = 0;            // points in the output file now
  bool interrupted = false;    // cancelled before every selected point ran
  // The points of this run that failed ("SEQ/LABEL:key=value: message"),
  // in the order they failed; each is in the output's failed_points.
  std::vector<std::string> failed;
};

// Runs the sweep. A point that fails (its coder's error, an external
// command that exits non-zero or times out, ...) is recorded in the output's
// failed_points and listed in SweepSummary::failed; the other points go on.
// On a failed save (a full disk) the sweep stops: the points saved before it
// stay in the output (the file as last written) and the error says how many
// and that --resume continues.
StatusOr<SweepSummary> RunSweep(const SweepOptions& options, const CoderRegistry& registry = CoderRegistry::Builtin());

// "i/N" with 1 <= i <= N. Errors name the text.
Status ParseShard(const std::string& text, int* index, int* count);
// Glob with '*' (any run of characters, also empty); everything else literal.
bool GlobMatch(const std::string& pattern, const std::string& text);
// "SEQ/LABEL" filter; "" matches everything. Precondition: a valid filter.
bool MatchFilter(const std::string& filter, const std::string& sequence, const std::string& label);

}  // namespace famc
