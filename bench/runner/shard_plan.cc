#include "bench/runner/shard_plan.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <span>

#include "bench/runner/json_text.h"
#include "bench/runner/sha256.h"
#include "codec/core/file_io.h"

namespace famc {
namespace {

// Seconds per vertex-frame, from results/paper/results.json (commit in its
// provenance): the mean over Chicken and Cow of each coder's points'
// (encode + decode + metrics median) / (V x F), one thread per point.
struct CoderWeight {
  const char* coder;
  double seconds_per_vertex_frame;
};
constexpr CoderWeight kCoderWeights[] = {
    {"none", 0.20e-6},     {"dct", 1.35e-6},        {"lift", 1.15e-6},  {"ld", 0.66e-6},     {"pca", 2.58e-6},
    {"lift-opt", 0.98e-6}, {"quant-zstd", 2.74e-6}, {"draco", 0.28e-6}, {"kg-pca", 0.96e-6}, {"o3dgc", 0.38e-6},
};

std::string CostModelText() {
  return "cost = V x F x (w(coder) + [metrics.surface] x w_surface) x runs, seconds on one thread "
         "(bench/runner/shard_plan.h)";
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f s", s);
  return buf;
}

}  // namespace

double CoderCostWeight(const std::string& coder) {
  for (const CoderWeight& w : kCoderWeights)
    if (coder == w.coder) return w.seconds_per_vertex_frame;
  return kDefaultCostWeight;
}

double ExpectedPointSeconds(const SweepConfig& config, const PlannedPoint& point, uint64_t vertex_frames) {
  const double weight = CoderCostWeight(point.coder) + (config.metrics.surface ? kSurfaceCostWeight : 0.0);
  const int runs = config.repetitions + (config.repetitions > 1 ? 1 : 0);
  return static_cast<double>(vertex_frames) * weight * runs;
}

std::vector<int> BalanceByCost(const std::vector<double>& costs, int shards) {
  std::vector<size_t> order(costs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  // stable_sort by decreasing cost: equal costs keep the lower index first.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<size_t>(shards), 0.0);
  std::vector<int> shard_of(costs.size(), 1);
  for (size_t i : order) {
    // min_element returns the first of equal loads: the lower shard number.
    const size_t s = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[s] += costs[i];
    shard_of[i] = static_cast<int>(s) + 1;
  }
  return shard_of;
}

std::vector<double> ShardPlan::ShardCosts() const {
  std::vector<double> c(static_cast<size_t>(std::max(shards, 0)), 0.0);
  for (const ShardPlanPoint& p : points) c[static_cast<size_t>(p.shard - 1)] += p.cost;
  return c;
}

std::vector<size_t> ShardPlan::ShardPoints() const {
  std::vector<size_t> n(static_cast<size_t>(std::max(shards, 0)), 0);
  for (const ShardPlanPoint& p : points) ++n[static_cast<size_t>(p.shard - 1)];
  return n;
}

std::string ShardPlan::PointName(const std::string& sequence, const std::string& label, const std::string& descriptor) {
  return sequence + "/" + label + " (" + descriptor + ")";
}

StatusOr<ShardPlan> MakeShardPlan(const SweepConfig& config, const std::vector<PlannedPoint>& points,
                                  const std::vector<uint64_t>& vertex_frames, int shards,
                                  const std::string& config_path, const std::string& config_sha256) {
  if (shards < 1 || static_cast<size_t>(shards) > points.size())
    return InvalidArgumentError(config_path + ": --shards " + std::to_string(shards) + " is outside [1, " +
                                std::to_string(points.size()) + "] (the config has " + std::to_string(points.size()) +
                                " points; each shard runs at least one)");
  if (vertex_frames.size() != config.sequences.size())
    return InternalError("MakeShardPlan: " + std::to_string(vertex_frames.size()) + " sequence sizes for " +
                         std::to_string(config.sequences.size()) + " sequences");
  ShardPlan plan;
  plan.config_path = config_path;
  plan.config_sha256 = config_sha256;
  plan.shards = shards;
  std::vector<double> costs;
  for (const PlannedPoint& p : points)
    costs.push_back(ExpectedPointSeconds(config, p, vertex_frames[p.sequence_index]));
  const std::vector<int> shard_of = BalanceByCost(costs, shards);
  for (size_t i = 0; i < points.size(); ++i)
    plan.points.push_back(
        {points[i].index, points[i].sequence, points[i].label, points[i].descriptor, shard_of[i], costs[i]});
  return plan;
}

std::string ShardPlanSummary(const ShardPlan& plan) {
  const std::vector<double> costs = plan.ShardCosts();
  const std::vector<size_t> counts = plan.ShardPoints();
  const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
  std::string s = "shard plan: " + std::to_string(plan.points.size()) + " points in " + std::to_string(plan.shards) +
                  " shards balanced by expected cost (" + CostModelText() + "), " + Seconds(total) + " in all\n";
  for (size_t i = 0; i < costs.size(); ++i)
    s += "  shard " + std::to_string(i + 1) + ": " + std::to_string(counts[i]) + " points, " + Seconds(costs[i]) +
         " expected\n";
  if (!costs.empty() && total > 0) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "  largest shard: %.3f x the mean\n",
                  *std::max_element(costs.begin(), costs.end()) / (total / static_cast<double>(costs.size())));
    s += buf;
  }
  return s;
}

FiguresJson ToJson(const ShardPlan& plan) {
  FiguresJson points = FiguresJson::array();
  for (const ShardPlanPoint& p : plan.points)
    points.push_back({{"index", p.index},
                      {"sequence", p.sequence},
                      {"label", p.label},
                      {"descriptor", p.descriptor},
                      {"shard", p.shard},
                      {"cost", p.cost}});
  FiguresJson costs = FiguresJson::array(), counts = FiguresJson::array();
  for (double c : plan.ShardCosts()) costs.push_back(c);
  for (size_t n : plan.ShardPoints()) counts.push_back(n);
  return {{"schema", {{"name", kShardPlanSchemaName}, {"version", kShardPlanSchemaVersion}}},
          {"config_path", plan.config_path},
          {"config_sha256", plan.config_sha256},
          {"shards", plan.shards},
          {"cost_model", CostModelText()},
          {"shard_costs", costs},
          {"shard_points", counts},
          {"points", points}};
}

StatusOr<ShardPlan> ShardPlanFromJson(const FiguresJson& json, const std::string& source) {
  auto bad = [&](const std::string& key, const std::string& what) {
    return InvalidArgumentError(source + ": " + key + ": " + what);
  };
  if (!json.is_object()) return bad("(top level)", "expected an object (a famcbench shard plan)");
  const auto schema = json.find("schema");
  if (schema == json.end() || !schema->is_object() || schema->value("name", FiguresJson()) != kShardPlanSchemaName ||
      schema->value("version", FiguresJson()) != kShardPlanSchemaVersion)
    return bad("schema", std::string("expected {\"name\": \"") + kShardPlanSchemaName +
                             "\", \"version\": " + std::to_string(kShardPlanSchemaVersion) +
                             "} (not a shard plan written by famcbench slurm)");
  ShardPlan plan;
  for (const auto& [key, out] : {std::pair<const char*, std::string*>{"config_path", &plan.config_path},
                                 std::pair<const char*, std::string*>{"config_sha256", &plan.config_sha256}}) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_string()) return bad(key, "expected a string");
    *out = it->get<std::string>();
  }
  const auto shards = json.find("shards");
  if (shards == json.end() || !shards->is_number_integer() || shards->get<int64_t>() < 1 ||
      shards->get<int64_t>() > (1 << 20))
    return bad("shards", "expected an integer in [1, 1048576]");
  plan.shards = static_cast<int>(shards->get<int64_t>());
  const auto points = json.find("points");
  if (points == json.end() || !points->is_array() || points->empty()) return bad("points", "expected a non-empty list");
  std::set<size_t> indices;
  for (size_t i = 0; i < points->size(); ++i) {
    const FiguresJson& e = (*points)[i];
    const std::string at = "points[" + std::to_string(i) + "]";
    if (!e.is_object()) return bad(at, "expected an object");
    ShardPlanPoint p;
    for (const auto& [key, out] : {std::pair<const char*, std::string*>{"sequence", &p.sequence},
                                   std::pair<const char*, std::string*>{"label", &p.label},
                                   std::pair<const char*, std::string*>{"descriptor", &p.descriptor}}) {
      const auto it = e.find(key);
      if (it == e.end() || !it->is_string()) return bad(at + "." + key, "expected a string");
      *out = it->get<std::string>();
    }
    const auto index = e.find("index");
    if (index == e.end() || !index->is_number_integer() || index->get<int64_t>() < 0)
      return bad(at + ".index", "expected an integer >= 0");
    p.index = static_cast<size_t>(index->get<int64_t>());
    if (!indices.insert(p.index).second) return bad(at + ".index", std::to_string(p.index) + " is listed twice");
    const auto shard = e.find("shard");
    if (shard == e.end() || !shard->is_number_integer() || shard->get<int64_t>() < 1 ||
        shard->get<int64_t>() > plan.shards)
      return bad(at + ".shard", "expected an integer in [1, " + std::to_string(plan.shards) + "]");
    p.shard = static_cast<int>(shard->get<int64_t>());
    const auto cost = e.find("cost");
    if (cost == e.end() || !cost->is_number() || !(cost->get<double>() >= 0))
      return bad(at + ".cost", "expected a number >= 0 (expected seconds)");
    p.cost = cost->get<double>();
    plan.points.push_back(std::move(p));
  }
  return plan;
}

StatusOr<ShardPlan> ReadShardPlan(const std::string& path, std::string* sha256) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  if (sha256 != nullptr) *sha256 = Sha256Hex(std::span<const uint8_t>(bytes));
  ASSIGN_OR_RETURN(const FiguresJson json,
                   ParseJsonText(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path));
  return ShardPlanFromJson(json, path);
}

Status WriteShardPlan(const std::string& path, const ShardPlan& plan) {
  return WriteFileAtomic(path, JsonText(ToJson(plan), 1) + "\n");
}

Status CheckShardPlan(const ShardPlan& plan, const std::string& plan_path, const std::string& config_path,
                      const std::string& config_sha256, const std::vector<PlannedPoint>& points) {
  if (plan.config_sha256 != config_sha256)
    return InvalidArgumentError(plan_path + ": a plan from another config: its config_sha256 is " + plan.config_sha256 +
                                " (" + plan.config_path + "), but " + config_path + " has " + config_sha256 +
                                " (make a new plan: famcbench slurm into a new output)");
  std::map<size_t, const ShardPlanPoint*> by_index;
  for (const ShardPlanPoint& p : plan.points) by_index[p.index] = &p;
  for (const PlannedPoint& p : points) {
    const auto it = by_index.find(p.index);
    if (it == by_index.end())
      return InvalidArgumentError(plan_path + ": point " + std::to_string(p.index) + " of " + config_path + ", " +
                                  ShardPlan::PointName(p.sequence, p.label, p.descriptor) + ", is in no shard");
    const ShardPlanPoint& q = *it->second;
    if (q.sequence != p.sequence || q.descriptor != p.descriptor || q.label != p.label)
      return InvalidArgumentError(plan_path + ": point " + std::to_string(p.index) + " is " +
                                  ShardPlan::PointName(q.sequence, q.label, q.descriptor) + " there but " +
                                  ShardPlan::PointName(p.sequence, p.label, p.descriptor) + " in " + config_path);
    by_index.erase(it);
  }
  if (!by_index.empty())
    return InvalidArgumentError(plan_path + ": point " + std::to_string(by_index.begin()->first) + " (" +
                                by_index.begin()->second->sequence + "/" + by_index.begin()->second->label +
                                ") is not a point of " + config_path + " (it has " + std::to_string(points.size()) +
                                ")");
  return Status::Ok();
}

std::vector<size_t> ShardPointsNotDone(const ShardPlan& plan, int shard, const ResultsFile& file) {
  std::set<std::string> done;
  for (const PointResult& p : file.points) done.insert(PointIdentity(p.sequence, p.descriptor));
  std::vector<size_t> missing;
  for (size_t i = 0; i < plan.points.size(); ++i)
    if (plan.points[i].shard == shard && !done.count(PointIdentity(plan.points[i].sequence, plan.points[i].descriptor)))
      missing.push_back(i);
  return missing;
}

}  // namespace famc
