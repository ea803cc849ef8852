// Shard plans (issue 22 §1): a sweep's points split into N shards balanced
// by expected cost, computed once (by `famcbench slurm`, slurm.h) and
// written to a file that `famcbench sweep --shard-plan PLAN --shard i/N`
// and `famcbench merge --shard-plan PLAN` read back.
//
// The cost model. A point's expected cost is its expected wall time in
// seconds on one thread of the reference machine (the 2-core machine of
// results/paper/README.md, Release build):
//
//   cost = V x F x (w(coder) + [metrics.surface] x w_surface) x runs
//
// V and F the sequence's vertices and frames (frame range applied), w the
// coder's seconds per vertex-frame (CoderCostWeight), w_surface that of
// `da_surface` (kSurfaceCostWeight), runs = repetitions, plus the warm-up run
// when repetitions > 1. The weights are the mean encode + decode + metrics
// seconds per vertex-frame of each coder's points in results/paper/results.json
// (Chicken and Cow, every rung of the ladder, one thread per point); a coder
// they do not cover (external, a library user's own) gets kDefaultCostWeight.
// Costs only need to be right relative to each other: a shard's total is what
// the balance compares.
//
// Balance: the greedy longest-processing-time rule (Graham 1969), exact and
// deterministic: points by decreasing cost (ties: lower plan index first),
// each to the shard with the least cost so far (ties: the lower shard
// number). Graham's bound for any list schedule holds: the largest shard
// costs at most total / N + (1 - 1/N) x the largest point (and LPT's at
// most 4/3 of the optimum).
//
// The plan file (JSON, "famcbench-shard-plan" version 1):
//   { "schema": {"name": "famcbench-shard-plan", "version": 1},
//     "config_path": "configs/ci.json", "config_sha256": "<64 hex>",
//     "shards": 4, "cost_model": "<the formula above, as text>",
//     "shard_costs": [seconds per shard], "shard_points": [points per shard],
//     "points": [{"index": 0, "sequence": "cow100", "label": "none",
//                 "descriptor": "none", "shard": 1, "cost": 0.06}, ...] }
// `points` lists every point of the config once, in plan (results) order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/runner/config.h"
#include "bench/runner/figures_json.h"
#include "bench/runner/results.h"
#include "codec/core/status.h"

namespace famc {

inline constexpr const char* kShardPlanSchemaName = "famcbench-shard-plan";
inline constexpr int kShardPlanSchemaVersion = 1;

// Seconds per vertex-frame of `coder`'s encode + decode + metrics on one
// thread (see the file comment); kDefaultCostWeight for a coder not in the table.
double CoderCostWeight(const std::string& coder);
inline constexpr double kDefaultCostWeight = 1.0e-6;  // s per vertex-frame: about lift's
// da_surface at the default step, one thread as the coders' weights: the
// mean over Chicken and Cow of what it adds to a point's metrics seconds
// per vertex-frame, results/surface/results.json against the same points of
// results/paper/results.json (8.8e-6 on Chicken, 5.1e-6 on Cow).
inline constexpr double kSurfaceCostWeight = 7.0e-6;

// Expected seconds of `point` of `config` on a sequence of `vertex_frames` (V x F).
double ExpectedPointSeconds(const SweepConfig& config, const PlannedPoint& point, uint64_t vertex_frames);

// The greedy balance of the file comment: the shard (1-based) of each of
// `costs` among `shards`. Precondition: 1 <= shards; costs >= 0.
std::vector<int> BalanceByCost(const std::vector<double>& costs, int shards);

struct ShardPlanPoint {
  size_t index = 0;      // PlannedPoint::index: position in the config's full plan
  std::string sequence;  // the point's identity (with descriptor) and curve
  std::string label;
  std::string descriptor;
  int shard = 1;    // 1..ShardPlan::shards: the array task that runs it
  double cost = 0;  // expected seconds (the cost model)
};

struct ShardPlan {
  std::string config_path;             // as given when the plan was made
  std::string config_sha256;           // SHA-256 of the config file's bytes
  int shards = 1;                      // N
  std::vector<ShardPlanPoint> points;  // every point of the config once, plan order

  std::vector<double> ShardCosts() const;   // N totals of expected seconds
  std::vector<size_t> ShardPoints() const;  // N point counts
  // "cow100/lift (lift:qCoord=5,qAT=12)": how messages name a point.
  static std::string PointName(const std::string& sequence, const std::string& label, const std::string& descriptor);
};

// The plan of `points` (PlanPoints of the config, whole) split into `shards`:
// `vertex_frames[s]` is V x F of config.sequences[s]. Errors: shards outside
// [1, number of points], naming `config_path`.
StatusOr<ShardPlan> MakeShardPlan(const SweepConfig& config, const std::vector<PlannedPoint>& points,
                                  const std::vector<uint64_t>& vertex_frames, int shards,
                                  const std::string& config_path, const std::string& config_sha256);

// The plan's points, cost and count per shard, as lines of text ("shard 1:
// 17 points, 12.3 s expected"), then the spread (largest / mean).
std::string ShardPlanSummary(const ShardPlan& plan);

FiguresJson ToJson(const ShardPlan& plan);
// Reads what ToJson wrote; `source` starts every error, which names the key.
// Checks the schema, every shard in [1, shards] and each index once.
StatusOr<ShardPlan> ShardPlanFromJson(const FiguresJson& json, const std::string& source);
// Reads a plan file; `*sha256` (if given) receives the SHA-256 of its bytes,
// the provenance.shard_plan_sha256 of the shards it makes.
StatusOr<ShardPlan> ReadShardPlan(const std::string& path, std::string* sha256 = nullptr);
Status WriteShardPlan(const std::string& path, const ShardPlan& plan);

// Checks that `plan` (read from `plan_path`) is the plan of this config:
// the same config_sha256 (else "a plan from another config"), and exactly
// the points `points` has, with the same identity at each index.
Status CheckShardPlan(const ShardPlan& plan, const std::string& plan_path, const std::string& config_path,
                      const std::string& config_sha256, const std::vector<PlannedPoint>& points);

// The plan points of shard `shard` that `file` lacks or has as failed: what
// a rerun of that shard must still do (indices into plan.points).
std::vector<size_t> ShardPointsNotDone(const ShardPlan& plan, int shard, const ResultsFile& file);

}  // namespace famc
