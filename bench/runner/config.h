// Sweep configurations (configs/*.json; every key documented in
// configs/README.md; DESIGN.md §10): which sequences, which coders with
// which parameter ladders, which metrics, how many timed repetitions.
//
// Validation is complete before anything runs: every unknown key, wrong type,
// empty list, duplicate name or label, unknown coder, unknown parameter and
// out-of-range value is an error (kInvalidArgument) whose message starts with
// the config's name for errors (its file name) and names the JSON path of the
// bad key, e.g.
//   configs/ci.json: coders[2].ladder.qCoord[3]: coder 'lift': parameter 'qCoord': value '30' is outside [1, 24] bits
// The text is read by ParseJsonText (json_text.h: depth, duplicate keys and
// number range are refused there, naming the line).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bench/runner/figures_json.h"
#include "bench/runner/json_text.h"
#include "codec/core/status.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/registry.h"

namespace famc {

// One input sequence of a sweep. Exactly one of `data` and `path` is set.
struct SequenceSpec {
  std::string name;  // unique in the config, no '/' (used by --filter SEQ/LABEL)
  std::string data;  // a name under the data folder (scripts/fetch-data.sh names), or ""
  std::string path;  // any file or folder ReadAnimation reads, relative to the
                     // current directory, or ""
  // Frame range [first, end), 0-based; nullopt = every frame.
  std::optional<std::pair<int, int>> frames;
  // This sequence's frames per second, Hz, (0, 1e6]: its rate figures and the
  // rate a scene asset (.gltf, .glb, .fbx, ...) is sampled at; nullopt = the
  // config's fps.
  std::optional<double> fps;
  // Scene assets only (ReadOptions::asset, docs/asset_formats.md): the
  // animation by name or index ("" = the first), the time range in seconds
  // (nullopt = the animation's), the weld (default on).
  std::string animation;
  std::optional<std::pair<double, double>> time;
  bool weld = true;
  // Made larger for scaling measurements (codec/mesh/refine.h), after the
  // frame range: each subdivide level splits every triangle into four
  // (0..6), stretch interpolates (F - 1) x stretch + 1 frames (1..64).
  int subdivide = 0;
  int stretch = 1;
};

// The swept parameter of a coder: one key, its values in config order.
struct LadderSpec {
  std::string key;                       // a key of the coder's Params()
  std::vector<double> values;            // non-empty, each valid for the coder
  std::vector<std::string> value_texts;  // the same values as canonical text (FormatParamValue)
};

struct CoderSpec {
  std::string coder;  // registry name ("lift")
  std::string label;  // unique curve name; defaults to `coder`; no '/'
  // Fixed parameters, in config order, as canonical text (FormatParamValue).
  std::vector<CoderParamValue> params;
  std::optional<LadderSpec> ladder;  // nullopt = one point with `params`
};

struct MetricsSpec {
  bool surface = false;         // compute da_surface (slow: seconds per point on Cow)
  double surface_step = 0.005;  // surface sampling step, fraction of diag0, [1e-4, 1]
};

struct SweepConfig {
  std::string name;         // required
  std::string description;  // optional, free text
  double fps = 25;          // frames per second for the rate figures, Hz, (0, 1e6]
  int threads = 0;          // OpenMP threads per point; 0 = unset (all cores, omp_get_num_procs)
  int repetitions = 1;      // timed runs per point (a warm-up run precedes them when > 1), >= 1
  MetricsSpec metrics;
  std::string anchor;                   // label of the BD-rate anchor curve, or "" (none named)
  std::vector<SequenceSpec> sequences;  // non-empty
  std::vector<CoderSpec> coders;        // non-empty
  FiguresJson json;                     // the config as read (results "config")
};

// Validates `json` (see the file comment); `source` starts every message.
StatusOr<SweepConfig> ParseConfig(const FiguresJson& json, const std::string& source,
                                  const CoderRegistry& registry = CoderRegistry::Builtin());

// Reads and parses a config file; `*file_bytes` (if given) receives the
// bytes read, for config_sha256. Bad JSON names the file and byte offset.
StatusOr<SweepConfig> ReadConfig(const std::string& path, const CoderRegistry& registry = CoderRegistry::Builtin(),
                                 std::string* file_bytes = nullptr);

// One (sequence, coder label, ladder value) of a sweep, in the order of the
// results file: config sequence order, then coder order, then ladder order.
struct PlannedPoint {
  size_t index = 0;                                     // position in the full plan (what --shard splits)
  size_t sequence_index = 0;                            // into SweepConfig::sequences
  size_t coder_index = 0;                               // into SweepConfig::coders
  size_t ladder_index = 0;                              // into the coder's ladder values (0 without ladder)
  std::string sequence;                                 // sequence name
  std::string label;                                    // coder label
  std::string coder;                                    // registry name
  std::string descriptor;                               // Coder::Descriptor(): every parameter
  std::vector<CoderParamValue> settings;                // fixed params then the swept one, as text
  std::optional<std::pair<std::string, double>> swept;  // (key, value), nullopt without ladder
};

// Every point of `config`, in results order (identity: sequence, descriptor).
// Fails if two points of one sequence get the same descriptor (a ladder value
// repeated, or two labels with identical parameters), naming both paths.
StatusOr<std::vector<PlannedPoint>> PlanPoints(const SweepConfig& config,
                                               const CoderRegistry& registry = CoderRegistry::Builtin());

}  // namespace famc
