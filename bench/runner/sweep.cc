#include "bench/runner/sweep.h"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"
#include "codec/io/animation_io.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/pipeline.h"

namespace fs = std::filesystem;

namespace famc {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class T>
void AppendLittleEndian(T value, std::vector<uint8_t>* out) {
  using U = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;
  const U bits = std::bit_cast<U>(value);
  for (size_t b = 0; b < sizeof(U); ++b) out->push_back(static_cast<uint8_t>(bits >> (8 * b)));
}

std::string Clock_(double seconds) {  // "1:02:03" or "2:03"
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof(buf), "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// Process-wide: with --jobs > 1 the points running together share the figure.
uint64_t PeakRssBytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

struct LoadedSequence {
  Animation animation;  // frame range applied, fps = config fps
  SequenceResult result;
};

StatusOr<LoadedSequence> LoadSequence(const SweepConfig& config, size_t index, const std::string& config_path,
                                      const std::string& data_dir) {
  const SequenceSpec& spec = config.sequences[index];
  const std::string where = config_path + ": sequences[" + std::to_string(index) + "] (" + spec.name + ")";
  auto path = ResolveSequencePath(spec, data_dir);
  if (!path.ok()) return path.status().WithPrefix(where);
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(*path));
  if (format == AnimationFormat::kFamc)
    return InvalidArgumentError(where + ": " + *path + " is a coded stream, not an input animation");
  ASSIGN_OR_RETURN(Animation full, ReadAnimation(*path));
  LoadedSequence out;
  if (spec.frames) {
    const auto [first, end] = *spec.frames;
    if (end > full.num_frames())
      return InvalidArgumentError(where + ": frames [" + std::to_string(first) + ", " + std::to_string(end) +
                                  ") go beyond the " + std::to_string(full.num_frames()) + " frames of " + *path);
    PositionMatrix rows = full.positions().middleRows(first, end - first);
    out.animation = Animation(std::move(rows), full.triangles(), full.metadata());
  } else {
    out.animation = std::move(full);
  }
  // The stream header records fps; the config's fps is the one the rate
  // figures use, so both agree.
  out.animation.mutable_metadata().fps = config.fps;
  RETURN_IF_ERROR(out.animation.Validate(*path));
  out.result.name = spec.name;
  out.result.data = spec.data;
  out.result.path = spec.path;
  out.result.frames = spec.frames;
  out.result.input_sha256 = InputSha256(out.animation);
  out.result.facts = DescribeAnimation(out.animation, AnimationFormatName(format));
  return out;
}

// One point: (warm-up +) timed runs of encode -> decode -> metrics.
StatusOr<PointResult> RunPoint(const PlannedPoint& plan, const Animation& input, const SweepConfig& config,
                               const CoderRegistry& registry) {
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, registry.Create(plan.coder, plan.settings));
  DistortionOptions distortion_options;
  distortion_options.surface = config.metrics.surface;
  distortion_options.surface_step_fraction = config.metrics.surface_step;
  RateOptions rate_options;
  rate_options.fps = config.fps;

  PointResult point;
  point.sequence = plan.sequence;
  point.label = plan.label;
  point.coder = plan.coder;
  point.descriptor = coder->Descriptor();
  for (const CoderParamValue& v : coder->Values()) point.params.emplace_back(v.key, std::stod(v.value));
  point.swept = plan.swept;

  const int warmup = config.repetitions > 1 ? 1 : 0;
  std::vector<double> encode_s, decode_s, metrics_s;
  std::vector<std::string> stage_names;
  std::vector<std::vector<double>> stage_s;
  std::vector<uint8_t> first_bytes;
  const std::string stream_name = plan.sequence + "/" + point.descriptor;
  for (int run = 0; run < warmup + config.repetitions; ++run) {
    auto t0 = Clock::now();
    ASSIGN_OR_RETURN(const EncodedStream encoded, Encode(input, *coder));
    const double encode_seconds = Since(t0);
    t0 = Clock::now();
    ASSIGN_OR_RETURN(const Animation decoded, Decode(encoded.bytes, stream_name, registry));
    const double decode_seconds = Since(t0);
    t0 = Clock::now();
    ASSIGN_OR_RETURN(point.distortion, ComputeDistortion(input, decoded, distortion_options));
    ASSIGN_OR_RETURN(point.rate, ComputeRate(encoded.stream_bytes, input.num_vertices(), input.num_frames(),
                                             rate_options));
    const double metrics_seconds = Since(t0);
    // Repetitions time the same work: a coder whose stream changes between
    // runs would make the figures depend on the repetition count.
    if (run == 0) first_bytes = encoded.bytes;
    else if (encoded.bytes != first_bytes)
      return InternalError(stream_name + ": the stream differs between repetitions (non-deterministic encoder)");
    if (run < warmup) continue;
    encode_s.push_back(encode_seconds);
    decode_s.push_back(decode_seconds);
    metrics_s.push_back(metrics_seconds);
    for (const StageTime& st : encoded.stages) {
      size_t k = 0;
      while (k < stage_names.size() && stage_names[k] != st.name) ++k;
      if (k == stage_names.size()) {
        stage_names.push_back(st.name);
        stage_s.emplace_back();
      }
      stage_s[k].push_back(st.seconds);
    }
  }
  point.timings.repetitions = config.repetitions;
  point.timings.encode_seconds = Pool(encode_s);
  point.timings.decode_seconds = Pool(decode_s);
  point.timings.metrics_seconds = Pool(metrics_s);
  for (size_t k = 0; k < stage_names.size(); ++k) point.timings.stages.push_back({stage_names[k], Pool(stage_s[k])});
  point.peak_rss_bytes = PeakRssBytes();
  return point;
}

std::string Identity(const std::string& sequence, const std::string& descriptor) {
  return sequence + "\n" + descriptor;
}

std::string ShortName(const PlannedPoint& p) {
  std::string s = p.sequence + "/" + p.label;
  if (p.swept) s += ":" + p.swept->first + "=" + FormatParamValue(p.swept->second, false);
  return s;
}

// The sequences that have points, in config order.
std::vector<SequenceResult> UsedSequences(const SweepConfig& config, const std::map<std::string, SequenceResult>& known,
                                          const std::vector<PointResult>& points) {
  std::set<std::string> used;
  for (const PointResult& p : points) used.insert(p.sequence);
  std::vector<SequenceResult> out;
  for (const SequenceSpec& s : config.sequences) {
    auto it = known.find(s.name);
    if (used.erase(s.name) && it != known.end()) out.push_back(it->second);
  }
  for (const std::string& name : used) {  // not in the config (a forced merge): by name
    auto it = known.find(name);
    if (it != known.end()) out.push_back(it->second);
  }
  return out;
}

}  // namespace

Status SweepOptions::Validate() const {
  if (config_path.empty()) return InvalidArgumentError("sweep: no config file given");
  if (output_path.empty()) return InvalidArgumentError("sweep: no output file given (-o)");
  if (jobs < 1 || jobs > 256) return InvalidArgumentError("sweep: --jobs " + std::to_string(jobs) + " is outside [1, 256]");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    return InvalidArgumentError("sweep: --shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                                " needs 1 <= i <= N");
  if (!filter.empty() && std::count(filter.begin(), filter.end(), '/') != 1)
    return InvalidArgumentError("sweep: --filter '" + filter + "' must be SEQ/LABEL (one '/', '*' wildcards)");
  return Status::Ok();
}

Status ParseShard(const std::string& text, int* index, int* count) {
  const size_t slash = text.find('/');
  int i = 0, n = 0;
  char tail = 0;
  if (slash == std::string::npos || std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 ||
      i > n)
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

std::string InputSha256(const Animation& animation) {
  Sha256 hash;
  std::vector<uint8_t> buf;
  const PositionMatrix& pos = animation.positions();
  for (Eigen::Index f = 0; f < pos.rows(); ++f) {  // one frame at a time keeps the buffer small
    buf.clear();
    for (Eigen::Index c = 0; c < pos.cols(); ++c) AppendLittleEndian(pos(f, c), &buf);
    hash.Update(buf);
  }
  buf.clear();
  const TriangleMatrix& tri = animation.triangles();
  for (Eigen::Index t = 0; t < tri.rows(); ++t)
    for (int k = 0; k < 3; ++k) AppendLittleEndian(tri(t, k), &buf);
  hash.Update(buf);
  return hash.HexDigest();
}

StatusOr<std::string> ResolveSequencePath(const SequenceSpec& spec, const std::string& data_dir) {
  if (!spec.path.empty()) return spec.path;
  const fs::path folder = fs::path(data_dir) / spec.data;
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    return InvalidArgumentError("data '" + spec.data + "': no folder " + folder.string() +
                                " (run scripts/fetch-data.sh " + spec.data + ", or set --data-dir)");
  std::vector<std::string> singles;
  bool has_obj = false;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string ext = e.path().extension().string();
    has_obj = has_obj || ext == ".obj";
    if (ext == ".md2" || ext == ".pc2" || ext == ".mdd") singles.push_back(e.path().string());
  }
  if (has_obj) return folder.string();
  if (singles.size() == 1) return singles[0];
  return InvalidArgumentError("data '" + spec.data + "': " + folder.string() +
                              " holds no .obj frames and not exactly one .md2/.pc2/.mdd file (use \"path\")");
}

StatusOr<SweepSummary> RunSweep(const SweepOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  std::string config_bytes;
  ASSIGN_OR_RETURN(const SweepConfig config, ReadConfig(options.config_path, registry, &config_bytes));
  ASSIGN_OR_RETURN(const std::vector<PlannedPoint> plan, PlanPoints(config, registry));

  SweepSummary summary;
  summary.planned = plan.size();
  // The shard split uses the index in the FULL plan, so N shards partition
  // the points whatever --filter each job uses.
  std::vector<const PlannedPoint*> selected;
  for (const PlannedPoint& p : plan)
    if (static_cast<int>(p.index % options.shard_count) == options.shard_index - 1 &&
        MatchFilter(options.filter, p.sequence, p.label))
      selected.push_back(&p);
  summary.selected = selected.size();
  if (selected.empty())
    return InvalidArgumentError(options.config_path + ": no point of " + std::to_string(plan.size()) +
                                " matches --shard " + std::to_string(options.shard_index) + "/" +
                                std::to_string(options.shard_count) +
                                (options.filter.empty() ? "" : " and --filter '" + options.filter + "'"));

  ResultsFile results;
  results.provenance = CurrentProvenance();
  results.provenance.threads = config.threads > 0 ? config.threads : omp_get_num_procs();
  results.provenance.config_path = options.config_path;
  results.provenance.config_sha256 = Sha256Hex(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(config_bytes.data()), config_bytes.size()));
  results.provenance.shard = std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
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
    ASSIGN_OR_RETURN(ResultsFile old, ReadResultsFile(options.output_path));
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
    for (SequenceResult& s : old.sequences) sequence_results[s.name] = std::move(s);
    for (PointResult& p : old.points) {
      present.insert(Identity(p.sequence, p.descriptor));
      results.points.push_back(std::move(p));
    }
  }
  std::vector<const PlannedPoint*> todo;
  for (const PlannedPoint* p : selected) {
    if (present.count(Identity(p->sequence, p->descriptor))) ++summary.already_present;
    else todo.push_back(p);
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
  size_t next = 0, finished = 0, running_workers = 0;
  Status failure;
  std::vector<std::string> now_running;
  const auto start = Clock::now();
  auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };

  // The whole file is rewritten after each point (atomic rename): a reader or a
  // kill never sees a partial file, and the order never depends on timing.
  auto save = [&]() -> Status {
    SortPoints(config, &results.points);
    results.sequences = UsedSequences(config, sequence_results, results.points);
    return WriteResultsFile(options.output_path, results);
  };

  auto worker = [&](size_t slot) {
    omp_set_num_threads(threads);  // per std::thread: OpenMP's nthreads is a per-thread setting
    std::unique_lock lock(mu);
    while (failure.ok() && !cancelled() && next < todo.size()) {
      const PlannedPoint& p = *todo[next++];
      now_running[slot] = ShortName(p);
      lock.unlock();
      const auto t0 = Clock::now();
      auto point = RunPoint(p, sequences.at(p.sequence_index).animation, config, registry);
      const double seconds = Since(t0);
      lock.lock();
      now_running[slot].clear();
      if (!point.ok()) {
        if (failure.ok()) failure = point.status().WithPrefix(ShortName(p));
        break;
      }
      char line[256];  // the progress figures, before the point moves into the sorted list
      std::snprintf(line, sizeof(line), ": %llu bytes, %.3f kbps, kg %.4f, %.2f s",
                    static_cast<unsigned long long>(point->rate.bytes), point->rate.kbps, point->distortion.kg,
                    seconds);
      results.points.push_back(std::move(*point));
      if (Status s = save(); !s.ok()) {
        if (failure.ok()) failure = s;
        break;
      }
      ++finished;
      if (options.progress != nullptr && !options.progress_interactive) {
        *options.progress << "[" << finished << "/" << todo.size() << "] " << ShortName(p) << line << std::endl;
      }
      if (options.on_point_saved) options.on_point_saved(finished);
      changed.notify_all();
    }
    --running_workers;
    changed.notify_all();
  };

  // The main thread only draws progress; workers do the points and the saves.
  if (options.progress != nullptr && summary.already_present > 0)
    *options.progress << options.output_path << ": " << summary.already_present << " of " << selected.size()
                      << " points already there (--resume), " << todo.size() << " to run" << std::endl;
  const size_t num_workers = std::min<size_t>(static_cast<size_t>(options.jobs), todo.size());
  now_running.assign(num_workers, "");
  running_workers = num_workers;
  std::vector<std::thread> pool;
  for (size_t w = 0; w < num_workers; ++w) pool.emplace_back(worker, w);
  {
    std::unique_lock lock(mu);
    while (running_workers > 0) {
      changed.wait_for(lock, std::chrono::seconds(1));
      if (options.progress == nullptr || !options.progress_interactive) continue;
      const double elapsed = Since(start);
      std::string now;
      for (const std::string& s : now_running)
        if (!s.empty()) now += (now.empty() ? "" : ", ") + s;
      *options.progress << "\r[" << finished << "/" << todo.size() << "] elapsed " << Clock_(elapsed) << ", ETA "
                        << (finished > 0 ? Clock_(elapsed / finished * (todo.size() - finished)) : "?")
                        << (now.empty() ? "" : ", now " + now) << "\033[K" << std::flush;
    }
  }
  for (std::thread& t : pool) t.join();
  if (options.progress != nullptr && options.progress_interactive) *options.progress << std::endl;
  if (todo.empty()) RETURN_IF_ERROR(save());  // resumed and complete: still a valid, sorted file

  summary.finished = finished;
  summary.saved = results.points.size();
  if (!failure.ok()) {
    const std::string saved = std::to_string(summary.saved) + " points saved in " + options.output_path;
    return Status(failure.code(), failure.message() + " (" + saved + "; fix the cause and run again with --resume)");
  }
  summary.interrupted = summary.already_present + finished < selected.size();
  return summary;
}

Status MergeOptions::Validate() const {
  if (inputs.empty()) return InvalidArgumentError("merge: no input results files");
  if (output_path.empty()) return InvalidArgumentError("merge: no output file given (-o)");
  return Status::Ok();
}

StatusOr<ResultsFile> MergeResultsFiles(const MergeOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  std::vector<ResultsFile> files;
  for (const std::string& path : options.inputs) {
    ASSIGN_OR_RETURN(ResultsFile f, ReadResultsFile(path));
    files.push_back(std::move(f));
  }
  ResultsFile out;
  out.provenance = files[0].provenance;
  out.provenance.shard = "merged";
  out.provenance.date = UtcNow();
  out.provenance.merged_from.clear();
  out.config = files[0].config;
  std::map<std::string, std::pair<size_t, size_t>> seen;  // identity -> (file, point)
  std::map<std::string, size_t> sequence_file;             // name -> file it came from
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
      out.provenance.merged_from.push_back({options.inputs[i], p.git_commit, p.git_dirty, p.config_sha256, p.shard});
    for (const SequenceResult& s : files[i].sequences) {
      auto it = sequence_file.find(s.name);
      if (it == sequence_file.end()) {
        sequence_file[s.name] = i;
        out.sequences.push_back(s);
        continue;
      }
      for (const SequenceResult& t : out.sequences)
        if (t.name == s.name && t.input_sha256 != s.input_sha256)
          return InvalidArgumentError("merge: sequence '" + s.name + "' has input_sha256 " + t.input_sha256 +
                                      " in " + options.inputs[it->second] + " but " + s.input_sha256 + " in " +
                                      options.inputs[i]);
    }
    for (size_t k = 0; k < files[i].points.size(); ++k) {
      const PointResult& point = files[i].points[k];
      const std::string id = Identity(point.sequence, point.descriptor);
      auto it = seen.find(id);
      if (it == seen.end()) {
        seen[id] = {i, k};
        out.points.push_back(point);
      } else if (!SameFigures(files[it->second.first].points[it->second.second], point)) {
        return InvalidArgumentError("merge: point (" + point.sequence + ", " + point.descriptor + ") is in " +
                                    options.inputs[it->second.first] + " (points[" +
                                    std::to_string(it->second.second) + "]) and " + options.inputs[i] +
                                    " (points[" + std::to_string(k) + "]) with different figures");
      }
    }
  }
  // Results order comes from the (first file's) config; with --force, points
  // of other configs follow (SortPoints).
  auto config = ParseConfig(out.config, options.inputs[0] + ": config", registry);
  if (!config.ok()) return config.status();
  SortPoints(*config, &out.points);
  std::map<std::string, SequenceResult> by_name;
  for (SequenceResult& s : out.sequences) by_name[s.name] = std::move(s);
  out.sequences = UsedSequences(*config, by_name, out.points);
  RETURN_IF_ERROR(WriteResultsFile(options.output_path, out));
  return out;
}

}  // namespace famc
