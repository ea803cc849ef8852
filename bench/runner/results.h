// The results schema "famcbench-results" version 1 (DESIGN.md §10; every
// field is documented in results/README.md): defined here once, serialized
// only through ToJson below (which uses figures_json.h for the rate,
// distortion and sequence figures: one name per figure everywhere).
//
//   { "schema": {"name": "famcbench-results", "version": 1},
//     "provenance": {...},            // Provenance (provenance.h)
//     "config": {...},                // the config JSON as read
//     "sequences": [SequenceResult],  // the sequences that have points, config order
//     "points": [PointResult],        // sorted: config sequence, coder, ladder order
//     "failed_points": [FailedPoint] } // points whose run failed, same order (absent = none)
//
// A point's identity (resume, merge, check) is (sequence, descriptor).
// Reading validates every field it needs and names the file and the JSON
// path of what is missing or mistyped ("r.json: points[3].rate.kbps: ...").
// NaN figures are written as null and read back as NaN.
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
#include "codec/core/status.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"

namespace famc {

inline constexpr const char* kResultsSchemaName = "famcbench-results";
inline constexpr int kResultsSchemaVersion = 1;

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

struct PointResult {
  std::string sequence;                                 // SequenceSpec::name
  std::string label;                                    // CoderSpec::label
  std::string coder;                                    // registry name
  std::string descriptor;                               // Coder::Descriptor(): every parameter; reproduces the point
  std::vector<std::pair<std::string, double>> params;   // every parameter, table order
  std::optional<std::pair<std::string, double>> swept;  // (key, value); nullopt without ladder
  RateFigures rate;                                     // from the stream's bytes
  Distortion distortion;                                // input vs Decode(bytes), never the encoder's reconstruction
  PointTimings timings;
  uint64_t peak_rss_bytes = 0;  // process peak resident set (getrusage ru_maxrss) after the point, bytes
};

// A point whose run failed (issue 17: a failed point does not end a sweep):
// its identity and why. It has no figures, so every table, plot and BD-rate
// leaves it out (and says how many it left out); `--resume` runs it again.
struct FailedPoint {
  std::string sequence;                                 // SequenceSpec::name
  std::string label;                                    // CoderSpec::label
  std::string coder;                                    // registry name
  std::string descriptor;                               // the point's identity with sequence
  std::optional<std::pair<std::string, double>> swept;  // (key, value); nullopt without ladder
  std::string message;                                  // the error, as the sweep printed it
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

FiguresJson ToJson(const Provenance& provenance);
FiguresJson ToJson(const PointTimings& timings);
FiguresJson ToJson(const PointResult& point);
FiguresJson ToJson(const SequenceResult& sequence);
FiguresJson ToJson(const FailedPoint& failed);
FiguresJson ToJson(const ResultsFile& results);

// Reads what ToJson(ResultsFile) wrote; `source` (the file name) starts every
// error. Checks the schema name and version.
StatusOr<ResultsFile> ResultsFileFromJson(const FiguresJson& json, const std::string& source);
StatusOr<ResultsFile> ReadResultsFile(const std::string& path);
// Atomic (AtomicFileWriter): a reader sees the old file or the new one.
Status WriteResultsFile(const std::string& path, const ResultsFile& results);

// Same identity and the same figures (params, swept, rate, distortion);
// timings and peak memory are not compared (they differ run to run).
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
