// The results schema "famcbench-results" version 2 (DESIGN.md §10; every
// field is documented in results/README.md): defined here once, serialized
// only through ToJson below (which uses figures_json.h for the rate,
// distortion and sequence figures and their units: one name per figure
// everywhere).
//
//   { "schema": {"name": "famcbench-results", "version": 2},
//     "units": {...},                 // the unit of every figure (UnitsJson)
//     "provenance": {...},            // Provenance (provenance.h): build, machine, versions
//     "config": {...},                // the config JSON as read
//     "sequences": [SequenceResult],  // the sequences that have points, config order
//     "points": [PointResult],        // sorted: config sequence, coder, ladder order
//     "failed_points": [FailedPoint], // points whose run failed, same order ([] if none; absent in older files)
//     "per_frame": [{sequence, descriptor, per_frame_rmse, per_frame_surface_rms}] }
//                                     // one per point, in points order
//
// A point's identity (resume, merge, check) is (sequence, descriptor).
// Reading validates every field it needs and names the file and the JSON
// path of what is missing or mistyped ("r.json: points[3].rate.kbps: ...").
// NaN figures are written as null and read back as NaN.
//
// Version 1 files (written before the units, machine, versions and the
// per-frame section; every parameter a JSON real) are read too: their
// per-frame series come from each point's "distortion", their machine and
// versions are unknown, and a parameter the coder's table types as an
// integer is read as one. Writing always writes version 2.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/runner/config.h"
#include "bench/runner/figures_json.h"
#include "bench/runner/provenance.h"
#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/registry.h"

namespace famc {

inline constexpr const char* kResultsSchemaName = "famcbench-results";
inline constexpr int kResultsSchemaVersion = 2;        // the version written
inline constexpr int kOldestResultsSchemaVersion = 1;  // the oldest version read

// Wall-clock seconds pooled over the timed repetitions of a point (the
// warm-up run, made when repetitions > 1, is not among them).
struct PooledSeconds {
  double median = 0;  // seconds; the mean of the two middle samples for an even count
  double min = 0;     // seconds
  double max = 0;     // seconds
  bool operator==(const PooledSeconds&) const = default;
};
// Precondition: `samples` non-empty.
PooledSeconds Pool(std::vector<double> samples);

struct StageSeconds {
  std::string name;  // EncodedStream::stages name ("segmentation", ...)
  PooledSeconds seconds;
  bool operator==(const StageSeconds&) const = default;
};

struct PointTimings {
  int repetitions = 1;               // timed runs pooled below
  PooledSeconds encode_seconds;      // Encode(): the whole encoder
  PooledSeconds decode_seconds;      // Decode() from the bytes
  PooledSeconds metrics_seconds;     // ComputeDistortion + ComputeRate
  std::vector<StageSeconds> stages;  // encoder stages, in the order they ran
  bool operator==(const PointTimings&) const = default;
};

// One parameter of a point, typed as its coder's table types it
// (codec/core/params.h): kInteger, kBoolean and kEnum (their numeric codes)
// are integers, kReal reals, kString strings. Written as a JSON integer, a
// JSON number and a JSON string.
struct PointParam {
  enum class Type { kInteger, kReal, kString };
  std::string key;
  Type type = Type::kReal;
  int64_t integer = 0;  // kInteger
  double real = 0;      // kReal
  std::string text;     // kString

  static PointParam Integer(std::string key, int64_t value) { return {std::move(key), Type::kInteger, value}; }
  static PointParam Real(std::string key, double value) { return {std::move(key), Type::kReal, 0, value}; }
  static PointParam String(std::string key, std::string value) {
    return {std::move(key), Type::kString, 0, 0, std::move(value)};
  }
  bool numeric() const { return type != Type::kString; }
  double number() const;  // the integer or the real; NaN for a string
  // Same key and the same value, where an integer equals the real of the
  // same value: a version 1 file wrote qCoord 5 as 5.0, and the two are one
  // parameter setting (merge, check, resume compare them).
  bool operator==(const PointParam& other) const;
};

// The typed value of `info`'s parameter from its canonical text (Coder::Values()).
// Errors (kInvalidArgument) name the coder, the key and the text.
StatusOr<PointParam> TypedParam(const std::string& coder, const ParamInfo& info, const std::string& text);

// The parameters and swept value of a point of `coder` (configured as the
// point's plan says) typed by its table, from its own canonical values: what
// PointResult::params / swept and FailedPoint::swept hold. kInternal when
// Values() names a key Params() does not list, or `swept_key` is not one.
struct TypedPointParams {
  std::vector<PointParam> params;
  std::optional<PointParam> swept;
};
StatusOr<TypedPointParams> TypedParams(const Coder& coder, const std::optional<std::string>& swept_key);

struct PointResult {
  std::string sequence;             // SequenceSpec::name
  std::string label;                // CoderSpec::label
  std::string coder;                // registry name
  std::string descriptor;           // Coder::Descriptor(): every parameter; reproduces the point
  std::vector<PointParam> params;   // every parameter, table order
  std::optional<PointParam> swept;  // the ladder's parameter at this point; nullopt without ladder
  RateFigures rate;                 // from the stream's bytes
  // Input vs Decode(bytes), never the encoder's reconstruction. Its per-frame
  // series are written in the file's "per_frame" section, not in the point.
  Distortion distortion;
  PointTimings timings;
  uint64_t peak_rss_bytes = 0;  // process peak resident set (getrusage ru_maxrss) after the point, bytes
};

// A point whose run failed (issue 17: a failed point does not end a sweep):
// its identity and why. It has no figures, so every table, plot and BD-rate
// leaves it out (and says how many it left out); `--resume` runs it again.
struct FailedPoint {
  std::string sequence;             // SequenceSpec::name
  std::string label;                // CoderSpec::label
  std::string coder;                // registry name
  std::string descriptor;           // the point's identity with sequence
  std::optional<PointParam> swept;  // the ladder's parameter, typed like PointResult::swept; nullopt without ladder
  std::string message;              // the error, as the sweep printed it
};

struct SequenceResult {
  std::string name;                           // SequenceSpec::name
  std::string data;                           // SequenceSpec::data ("" when given by path)
  std::string path;                           // SequenceSpec::path ("" when given by data name)
  std::optional<std::pair<int, int>> frames;  // [first, end) as configured; nullopt = all
  // SHA-256 of the frames used: F x V x 3 float64 little-endian positions,
  // then T x 3 int32 little-endian triangles (InputSha256 in sequence_input.h).
  std::string input_sha256;
  AnimationFacts facts;  // of the frames used (facts.source = the file read)
};

struct ResultsFile {
  Provenance provenance;
  FiguresJson config;  // the config as read
  std::vector<SequenceResult> sequences;
  std::vector<PointResult> points;
  std::vector<FailedPoint> failed;  // "failed_points": points that did not run through (sorted like points)
};

FiguresJson ToJson(const Machine& machine);
FiguresJson ToJson(const Versions& versions);
FiguresJson ToJson(const Provenance& provenance);
FiguresJson ToJson(const PointTimings& timings);
FiguresJson ToJson(const PointParam& param);  // the value alone: 8, 0.5 or "text"
// The point as "points" holds it: without the per-frame series, which are
// PerFrameJson's.
FiguresJson ToJson(const PointResult& point);
// The point's entry of "per_frame": {sequence, descriptor, per_frame_rmse,
// per_frame_surface_rms}.
FiguresJson PerFrameJson(const PointResult& point);
FiguresJson ToJson(const SequenceResult& sequence);
FiguresJson ToJson(const FailedPoint& failed);
FiguresJson ToJson(const ResultsFile& results);

// The "units" block of `results`: the unit of every figure of the points,
// their per-frame series and the sequences. The rates' fps is the points'
// common rate.fps (null when they differ, in a forced merge of configs).
FiguresJson UnitsJson(const ResultsFile& results);

// Reads what ToJson(ResultsFile) wrote, or a version 1 file (see the file
// comment; `registry` types a version 1 file's parameters: coders it does
// not know keep reals); `source` (the file name) starts every error. Checks
// the schema name and version.
StatusOr<ResultsFile> ResultsFileFromJson(const FiguresJson& json, const std::string& source,
                                          const CoderRegistry& registry = CoderRegistry::Builtin());
StatusOr<ResultsFile> ReadResultsFile(const std::string& path,
                                      const CoderRegistry& registry = CoderRegistry::Builtin());
// Atomic (AtomicFileWriter): a reader sees the old file or the new one.
Status WriteResultsFile(const std::string& path, const ResultsFile& results);

// Same identity and the same figures (params and swept by value, so 5 equals
// 5.0; rate, distortion with its per-frame series, and any other field of
// the point); timings and peak memory are not compared (they differ run to
// run).
bool SameFigures(const PointResult& a, const PointResult& b);

// Sorts into results order: config sequence order, coder (label) order,
// ladder order. Points whose sequence, label or swept value are not in
// `config` (a forced merge of different configs) go after the others,
// ordered by sequence, label, descriptor.
void SortPoints(const SweepConfig& config, std::vector<PointResult>* points);
void SortPoints(const SweepConfig& config, std::vector<FailedPoint>* points);

// The key of a point's identity (sequence, descriptor), for sets and maps:
// equal exactly when both parts are.
std::string PointIdentity(const std::string& sequence, const std::string& descriptor);

// The entries of `known` (by name) of the sequences that `points` use: in
// `config` sequence order, then those not in `config` (a forced merge) by
// name. Used names missing from `known` are left out.
std::vector<SequenceResult> UsedSequences(const SweepConfig& config, const std::map<std::string, SequenceResult>& known,
                                          const std::vector<PointResult>& points);

}  // namespace famc
