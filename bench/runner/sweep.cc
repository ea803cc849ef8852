#include "bench/runner/sweep.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <span>
#include <string_view>
#include <thread>

#include <omp.h>

#include "bench/runner/point_runner.h"
#include "bench/runner/provenance.h"
#include "bench/runner/sequence_input.h"
#include "bench/runner/shard_plan.h"
#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"
#include "codec/core/thread_exceptions.h"

namespace fs = std::filesystem;

namespace famc {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string ClockText(double seconds) {  // "1:02:03" or "2:03"
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof(buf), "%ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string ShortName(const PlannedPoint& p) {
  std::string s = p.sequence + "/" + p.label;
  if (p.swept) s += ":" + p.swept->first + "=" + FormatParamValue(p.swept->second, false);
  return s;
}

// The progress_detail tail of a point's line: where its time and memory went.
std::string PointDetail(const PointResult& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), " (encode %.3f s", p.timings.encode_seconds.median);
  std::string s = buf;
  for (size_t i = 0; i < p.timings.stages.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%s %.3f s", i == 0 ? " [" : ", ", p.timings.stages[i].name.c_str(),
                  p.timings.stages[i].seconds.median);
    s += buf;
  }
  if (!p.timings.stages.empty()) s += "]";
  std::snprintf(buf, sizeof(buf), ", decode %.3f s, metrics %.3f s", p.timings.decode_seconds.median,
                p.timings.metrics_seconds.median);
  s += buf;
  if (p.timings.repetitions > 1) s += ", medians of " + std::to_string(p.timings.repetitions) + " runs";
  std::snprintf(buf, sizeof(buf), "; peak RSS %.1f MiB)", static_cast<double>(p.peak_rss_bytes) / (1024.0 * 1024.0));
  return s + buf;
}

// The swept value of `p` typed by its coder's table (an integer parameter
// stays an integer, as in PointResult::swept).
std::optional<PointParam> TypedSwept(const PlannedPoint& p, const CoderRegistry& registry) {
  if (!p.swept) return std::nullopt;
  if (auto coder = registry.Create(p.coder, p.settings); coder.ok())
    if (auto typed = TypedParams(**coder, p.swept->first); typed.ok()) return typed->swept;
  return PointParam::Real(p.swept->first, p.swept->second);
}

}  // namespace

Status SweepOptions::Validate() const {
  if (config_path.empty()) return InvalidArgumentError("sweep: no config file given");
  if (output_path.empty()) return InvalidArgumentError("sweep: no output file given (-o)");
  if (jobs < 1 || jobs > 256)
    return InvalidArgumentError("sweep: --jobs " + std::to_string(jobs) + " is outside [1, 256]");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    return InvalidArgumentError("sweep: --shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                                " needs 1 <= i <= N");
  if (!filter.empty() && std::count(filter.begin(), filter.end(), '/') != 1)
    return InvalidArgumentError("sweep: --filter '" + filter + "' must be SEQ/LABEL (one '/', '*' wildcards)");
  return Status::Ok();
}

Status ParseShard(const std::string& text, int* index, int* count) {
  // from_chars, not sscanf("%d"): a number beyond int is refused, where
  // sscanf's overflow is undefined (glibc wraps 4294967297 to 1).
  auto number = [](std::string_view s, int* out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  const size_t slash = text.find('/');
  int i = 0, n = 0;
  if (slash == std::string::npos || !number(std::string_view(text).substr(0, slash), &i) ||
      !number(std::string_view(text).substr(slash + 1), &n) || n < 1 || i < 1 || i > n)
    return InvalidArgumentError("--shard '" + text + "': expected i/N with 1 <= i <= N (e.g. 2/4)");
  *index = i;
  *count = n;
  return Status::Ok();
}

bool GlobMatch(const std::string& pattern, const std::string& text) {
  // Iterative matcher with one backtrack point (the last '*').
  size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool MatchFilter(const std::string& filter, const std::string& sequence, const std::string& label) {
  if (filter.empty()) return true;
  const size_t slash = filter.find('/');
  return GlobMatch(filter.substr(0, slash), sequence) && GlobMatch(filter.substr(slash + 1), label);
}

StatusOr<SweepSummary> RunSweep(const SweepOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  // First of all: one writer per output (two sweeps, even with different
  // --filter, would each keep only their own points), and a folder is not one.
  RETURN_IF_ERROR(CheckOutputPath(options.output_path));
  ASSIGN_OR_RETURN(const std::unique_ptr<OutputLock> lock, OutputLock::Acquire(options.output_path));
  std::string config_bytes;
  ASSIGN_OR_RETURN(const SweepConfig config, ReadConfig(options.config_path, registry, &config_bytes));
  ASSIGN_OR_RETURN(const std::vector<PlannedPoint> plan, PlanPoints(config, registry));

  const std::string config_sha256 =
      Sha256Hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(config_bytes.data()), config_bytes.size()));
  // A shard plan replaces the modulo rule by its own assignment (shard_plan.h).
  std::vector<int> planned_shard;  // by plan index; empty = index modulo N
  std::string shard_plan_sha256;
  if (!options.shard_plan_path.empty()) {
    ASSIGN_OR_RETURN(const ShardPlan shard_plan, ReadShardPlan(options.shard_plan_path, &shard_plan_sha256));
    RETURN_IF_ERROR(CheckShardPlan(shard_plan, options.shard_plan_path, options.config_path, config_sha256, plan));
    if (shard_plan.shards != options.shard_count)
      return InvalidArgumentError(options.shard_plan_path + ": the plan has " + std::to_string(shard_plan.shards) +
                                  " shards, but --shard is " + std::to_string(options.shard_index) + "/" +
                                  std::to_string(options.shard_count));
    planned_shard.assign(plan.size(), 0);
    for (const ShardPlanPoint& p : shard_plan.points) planned_shard[p.index] = p.shard;
  }
  auto in_shard = [&](const PlannedPoint& p) {
    if (!planned_shard.empty()) return planned_shard[p.index] == options.shard_index;
    return static_cast<int>(p.index % options.shard_count) == options.shard_index - 1;
  };

  SweepSummary summary;
  summary.planned = plan.size();
  // The shard split uses the index in the FULL plan, so N shards partition
  // the points whatever --filter each job uses.
  std::vector<const PlannedPoint*> selected;
  for (const PlannedPoint& p : plan)
    if (in_shard(p) && MatchFilter(options.filter, p.sequence, p.label)) selected.push_back(&p);
  summary.selected = selected.size();
  if (selected.empty())
    return InvalidArgumentError(options.config_path + ": no point of " + std::to_string(plan.size()) +
                                " matches --shard " + std::to_string(options.shard_index) + "/" +
                                std::to_string(options.shard_count) +
                                (options.shard_plan_path.empty() ? "" : " of " + options.shard_plan_path) +
                                (options.filter.empty() ? "" : " and --filter '" + options.filter + "'"));

  ResultsFile results;
  results.provenance = CurrentProvenance();
  results.provenance.threads = config.threads > 0 ? config.threads : omp_get_num_procs();
  results.provenance.config_path = options.config_path;
  results.provenance.config_sha256 = config_sha256;
  results.provenance.shard = std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  results.provenance.shard_plan_sha256 = shard_plan_sha256;
  results.config = config.json;

  // An existing output is the user's: refused without --resume, and with it
  // only continued when it was made by the same config, commit and shard
  // (otherwise the file would mix points of different experiments).
  std::map<std::string, SequenceResult> sequence_results;
  std::set<std::string> present;
  std::error_code ec;
  if (fs::exists(options.output_path, ec)) {
    if (!options.resume)
      return InvalidArgumentError(options.output_path + ": already exists: use --resume to continue it, or remove it");
    ASSIGN_OR_RETURN(ResultsFile old, ReadResultsFile(options.output_path, registry));
    const Provenance& op = old.provenance;
    auto mismatch = [&](const char* field, const std::string& was, const std::string& now) {
      return InvalidArgumentError(options.output_path + ": cannot resume: provenance." + field + " is " + was +
                                  " there but " + now + " for " + options.config_path +
                                  " in this run (use a new output file)");
    };
    if (op.config_sha256 != results.provenance.config_sha256)
      return mismatch("config_sha256", op.config_sha256, results.provenance.config_sha256);
    if (op.git_commit != results.provenance.git_commit)
      return mismatch("git_commit", op.git_commit, results.provenance.git_commit);
    if (op.shard != results.provenance.shard) return mismatch("shard", op.shard, results.provenance.shard);
    if (op.shard_plan_sha256 != results.provenance.shard_plan_sha256)
      return mismatch("shard_plan_sha256", op.shard_plan_sha256.empty() ? "absent" : op.shard_plan_sha256,
                      results.provenance.shard_plan_sha256.empty() ? "absent" : results.provenance.shard_plan_sha256);
    for (SequenceResult& s : old.sequences) sequence_results[s.name] = std::move(s);
    for (PointResult& p : old.points) {
      present.insert(PointIdentity(p.sequence, p.descriptor));
      results.points.push_back(std::move(p));
    }
    // Failed points are not "present": a selected one runs again.
    results.failed = std::move(old.failed);
  }
  std::vector<const PlannedPoint*> todo;
  for (const PlannedPoint* p : selected) {
    if (present.count(PointIdentity(p->sequence, p->descriptor)))
      ++summary.already_present;
    else
      todo.push_back(p);
  }

  // Sequences, read once each; a resumed file's inputs must be unchanged.
  std::map<size_t, LoadedSequence> sequences;
  for (const PlannedPoint* p : todo) {
    if (sequences.count(p->sequence_index)) continue;
    ASSIGN_OR_RETURN(LoadedSequence loaded,
                     LoadSequence(config, p->sequence_index, options.config_path, options.data_dir));
    auto old = sequence_results.find(p->sequence);
    if (old != sequence_results.end() && old->second.input_sha256 != loaded.result.input_sha256)
      return InvalidArgumentError(options.output_path + ": cannot resume: the input of sequence '" + p->sequence +
                                  "' changed (input_sha256 " + old->second.input_sha256 + " there, " +
                                  loaded.result.input_sha256 + " now)");
    sequence_results[p->sequence] = loaded.result;
    sequences.emplace(p->sequence_index, std::move(loaded));
  }
  const int threads = results.provenance.threads;

  // Shared state of the workers; `mu` guards everything below it.
  std::mutex mu;
  std::condition_variable changed;
  size_t next = 0, finished = 0, done = 0, running_workers = 0;  // done = finished + failed
  size_t on_disk = results.points.size();                        // points in the output file as last written
  Status failure;
  std::vector<std::string> now_running;
  const auto start = Clock::now();
  auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

  // The whole file is rewritten after each point (atomic rename): a reader or a
  // kill never sees a partial file, and the order never depends on timing.
  auto save = [&]() -> Status {
    return CatchExceptions(options.output_path, [&]() -> Status {
      SortPoints(config, &results.points);
      SortPoints(config, &results.failed);
      results.sequences = UsedSequences(config, sequence_results, results.points);
      RETURN_IF_ERROR(WriteResultsFile(options.output_path, results));
      on_disk = results.points.size();
      return Status::Ok();
    });
  };

  auto worker = [&](size_t slot) {
    omp_set_num_threads(threads);  // per std::thread: OpenMP's nthreads is a per-thread setting
    std::unique_lock lock(mu);
    while (failure.ok() && !cancelled() && next < todo.size()) {
      const PlannedPoint& p = *todo[next++];
      now_running[slot] = ShortName(p);
      lock.unlock();
      const auto t0 = Clock::now();
      // A throwing coder fails its point (thread_exceptions.h).
      auto point =
          CatchExceptions("", [&] { return RunPoint(p, sequences.at(p.sequence_index).animation, config, registry); });
      const double seconds = Since(t0);
      lock.lock();
      now_running[slot].clear();
      // This point's outcome replaces what a resumed file said of it.
      const std::string id = PointIdentity(p.sequence, p.descriptor);
      std::erase_if(results.failed,
                    [&](const FailedPoint& f) { return PointIdentity(f.sequence, f.descriptor) == id; });
      if (!point.ok()) {
        // A failed point does not end the sweep: it is recorded with its
        // message, the others go on, and --resume runs it again.
        const std::string message = point.status().ToString();
        results.failed.push_back({p.sequence, p.label, p.coder, p.descriptor, TypedSwept(p, registry), message});
        summary.failed.push_back(ShortName(p) + ": " + message);
        if (Status s = save(); !s.ok()) {
          if (failure.ok()) failure = s;
          break;
        }
        ++done;
        if (options.progress != nullptr && !options.progress_interactive)
          *options.progress << "[" << done << "/" << todo.size() << "] " << ShortName(p) << ": FAILED: " << message
                            << std::endl;
        changed.notify_all();
        continue;
      }
      char line[256];  // the progress figures, before the point moves into the sorted list
      std::snprintf(line, sizeof(line), ": %llu bytes, %.3f kbps%s, kg %.4f, %.2f s",
                    static_cast<unsigned long long>(point->rate.bytes),
                    point->rate.frame0_known ? point->rate.kbps : point->rate.kbps_with_frame0,
                    point->rate.frame0_known ? "" : " (with frame 0: its share is unknown)", point->distortion.kg,
                    seconds);
      const std::string detail = options.progress_detail ? PointDetail(*point) : "";
      results.points.push_back(std::move(*point));
      if (Status s = save(); !s.ok()) {
        if (failure.ok()) failure = s;
        break;
      }
      ++finished;
      ++done;
      if (options.progress != nullptr && !options.progress_interactive) {
        *options.progress << "[" << done << "/" << todo.size() << "] " << ShortName(p) << line << detail << std::endl;
      }
      if (options.on_point_saved) options.on_point_saved(finished);
      changed.notify_all();
    }
    --running_workers;
    changed.notify_all();
  };
  // The last resort: nothing may leave a std::thread (std::terminate), and a
  // worker that stopped must still be counted out, or the wait below hangs.
  auto guarded_worker = [&](size_t slot) {
    try {
      worker(slot);
    } catch (...) {
      const Status s = StatusFromCurrentException("sweep worker");
      std::lock_guard lock(mu);
      if (failure.ok()) failure = s;
      --running_workers;
      changed.notify_all();
    }
  };

  // The main thread only draws progress; workers do the points and the saves.
  if (options.progress != nullptr && summary.already_present > 0)
    *options.progress << options.output_path << ": " << summary.already_present << " of " << selected.size()
                      << " points already there (--resume), " << todo.size() << " to run" << std::endl;
  if (options.progress != nullptr && options.progress_detail)
    *options.progress << options.config_path << ": " << summary.planned << " points planned, " << selected.size()
                      << " selected (--shard " << results.provenance.shard
                      << (options.filter.empty() ? "" : ", --filter '" + options.filter + "'") << "), " << todo.size()
                      << " to run with --jobs " << options.jobs << ", " << threads
                      << " OpenMP threads per point; git commit " << results.provenance.git_commit
                      << (results.provenance.git_dirty ? " (with uncommitted changes)" : "") << std::endl;
  const size_t num_workers = std::min<size_t>(static_cast<size_t>(options.jobs), todo.size());
  now_running.assign(num_workers, "");
  running_workers = num_workers;
  std::vector<std::thread> pool;
  for (size_t w = 0; w < num_workers; ++w) pool.emplace_back(guarded_worker, w);
  {
    std::unique_lock lock(mu);
    while (running_workers > 0) {
      changed.wait_for(lock, std::chrono::seconds(1));
      if (options.progress == nullptr || !options.progress_interactive) continue;
      const double elapsed = Since(start);
      std::string now;
      for (const std::string& s : now_running)
        if (!s.empty()) now += (now.empty() ? "" : ", ") + s;
      *options.progress << "\r[" << done << "/" << todo.size() << "] elapsed " << ClockText(elapsed) << ", ETA "
                        << (done > 0 ? ClockText(elapsed / done * (todo.size() - done)) : "?")
                        << (now.empty() ? "" : ", now " + now) << "\033[K" << std::flush;
    }
  }
  for (std::thread& t : pool) t.join();
  if (options.progress != nullptr && options.progress_interactive) *options.progress << std::endl;
  if (todo.empty()) RETURN_IF_ERROR(save());  // resumed and complete: still a valid, sorted file

  summary.finished = finished;
  summary.saved = on_disk;
  if (!failure.ok()) {
    const std::string saved =
        fs::exists(options.output_path, ec)
            ? std::to_string(summary.saved) + " points saved in " + options.output_path + ", as last written"
            : "no point saved: " + options.output_path + " was not written";
    return Status(failure.code(), failure.message() + " (" + saved + "; fix the cause and run again with --resume)");
  }
  summary.interrupted = summary.already_present + done < selected.size();
  return summary;
}

}  // namespace famc
