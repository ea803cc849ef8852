// Shard plans (bench/runner/shard_plan.h): the greedy balance (every point
// once, deterministic, within Graham's bound), the cost model, the plan
// file, and `sweep --shard-plan` + `merge --shard-plan` on slices of the
// Faerie MD2 model: the planned shards merged equal one run, and a missing
// shard, a point twice, another config or another plan are refused naming
// the shard or the point.
#include "bench/runner/shard_plan.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>
#include <span>
#include <string>

#include <catch2/catch.hpp>

#include "bench/runner/merge.h"
#include "bench/runner/sha256.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/sweep_test_util.h"

using namespace famc;
namespace fs = std::filesystem;

namespace {

using famc::test::ScratchDir;
using famc::testing::MustReadResults;
using famc::testing::MustRunSweep;
using famc::testing::SweepOptionsFor;

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";

// Two Faerie slices of different lengths x (none + lift at 3 ladder values)
// = 8 points whose expected costs differ by sequence and coder.
std::string ConfigText(const std::string& ladder = "[4, 5, 6]") {
  return R"({"name": "plan", "threads": 1,
    "sequences": [{"name": "f0", "path": ")" +
         kFaerie + R"(", "frames": [0, 16]},
                  {"name": "f1", "path": ")" +
         kFaerie + R"(", "frames": [16, 40]}],
    "coders": [{"coder": "none"}, {"coder": "lift", "params": {"clusters": 4}, "ladder": {"qCoord": )" +
         ladder + "}}]}";
}

std::string WriteConfig(const ScratchDir& dir, const std::string& name = "cfg.json",
                        const std::string& ladder = "[4, 5, 6]") {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  return dir.Write(name, ConfigText(ladder));
}

std::string FileSha256(const std::string& path) {
  const std::string bytes = ScratchDir::Slurp(path);
  return Sha256Hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

// The plan of `config_path` (V x F of Faerie: 366 vertices) in `shards`, written to `plan_path`.
ShardPlan MustPlan(const std::string& config_path, int shards, const std::string& plan_path) {
  auto config = ReadConfig(config_path);
  REQUIRE(config.ok());
  auto points = PlanPoints(*config);
  REQUIRE(points.ok());
  auto plan = MakeShardPlan(*config, *points, {366 * 16, 366 * 24}, shards, config_path, FileSha256(config_path));
  INFO(plan.status().ToString());
  REQUIRE(plan.ok());
  REQUIRE(WriteShardPlan(plan_path, *plan).ok());
  return *plan;
}

StatusOr<ResultsFile> MergeWithPlan(const std::vector<std::string>& inputs, const std::string& output,
                                    const std::string& plan) {
  MergeOptions m;
  m.inputs = inputs;
  m.output_path = output;
  m.shard_plan_path = plan;
  return MergeResultsFiles(m);
}

}  // namespace

TEST_CASE("shard plan: the greedy balance puts every point in one shard, within Graham's bound", "[runner]") {
  std::mt19937 rng(22);
  std::lognormal_distribution<double> cost(0.0, 1.5);
  for (int n : {1, 2, 3, 4, 7, 16}) {
    std::vector<double> costs(66);
    for (double& c : costs) c = cost(rng);
    const std::vector<int> shard = BalanceByCost(costs, n);
    REQUIRE(shard.size() == costs.size());
    std::vector<double> load(static_cast<size_t>(n), 0.0);
    for (size_t i = 0; i < costs.size(); ++i) {
      REQUIRE(shard[i] >= 1);
      REQUIRE(shard[i] <= n);
      load[static_cast<size_t>(shard[i] - 1)] += costs[i];
    }
    const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
    const double largest_point = *std::max_element(costs.begin(), costs.end());
    const double largest_shard = *std::max_element(load.begin(), load.end());
    INFO("N = " << n << ": largest shard " << largest_shard << ", mean " << total / n);
    // Graham: any list schedule is within total/N + (1 - 1/N) x the largest job.
    CHECK(largest_shard <= total / n + (1.0 - 1.0 / n) * largest_point + 1e-9);
    // Deterministic: the same costs give the same plan.
    CHECK(BalanceByCost(costs, n) == shard);
    // Every shard gets work when there are at least N points.
    CHECK(*std::min_element(load.begin(), load.end()) > 0);
  }
  // Longest first, to the least-loaded shard, ties to the lower shard and index:
  // 5 -> 1; 4 -> 2; 3 -> 2 (4 < 5); 3 -> 1 (5 < 7); 3 -> 2 (7 < 8).
  CHECK(BalanceByCost({3, 5, 3, 4, 3}, 2) == std::vector<int>{2, 1, 1, 2, 2});
  CHECK(BalanceByCost({1, 1, 1, 1}, 4) == std::vector<int>{1, 2, 3, 4});
}

TEST_CASE("shard plan: costs follow V x F x the coder's weight, and --shards outside [1, points] is refused",
          "[runner]") {
  ScratchDir dir("famc_shard_plan");
  const std::string cfg = WriteConfig(dir);
  auto config = ReadConfig(cfg);
  REQUIRE(config.ok());
  auto points = PlanPoints(*config);
  REQUIRE(points.ok());
  REQUIRE(points->size() == 8);
  CHECK(CoderCostWeight("lift") > CoderCostWeight("none"));
  CHECK(CoderCostWeight("my-own-coder") == kDefaultCostWeight);
  const double none_f0 = ExpectedPointSeconds(*config, (*points)[0], 366 * 16);
  CHECK(none_f0 == Approx(366.0 * 16 * CoderCostWeight("none")));
  SweepConfig surface = *config;
  surface.metrics.surface = true;
  surface.repetitions = 3;  // 3 timed runs and the warm-up
  CHECK(ExpectedPointSeconds(surface, (*points)[0], 100) ==
        Approx(100 * 4 * (CoderCostWeight("none") + kSurfaceCostWeight)));

  const std::string sha = FileSha256(cfg);
  for (int bad : {0, -1, 9}) {
    auto plan = MakeShardPlan(*config, *points, {366 * 16, 366 * 24}, bad, cfg, sha);
    REQUIRE_FALSE(plan.ok());
    CHECK(plan.status().code() == StatusCode::kInvalidArgument);
    CHECK_THAT(plan.status().message(), Catch::Contains("--shards " + std::to_string(bad) + " is outside [1, 8]"));
  }
  auto plan = MakeShardPlan(*config, *points, {366 * 16, 366 * 24}, 3, cfg, sha);
  REQUIRE(plan.ok());
  REQUIRE(plan->points.size() == 8);
  for (size_t i = 0; i < 8; ++i) CHECK(plan->points[i].index == i);
  const std::vector<size_t> counts = plan->ShardPoints();
  CHECK(std::accumulate(counts.begin(), counts.end(), size_t{0}) == 8);
  CHECK_THAT(ShardPlanSummary(*plan), Catch::Contains("8 points in 3 shards") && Catch::Contains("shard 3: "));
}

TEST_CASE("shard plan: the file reads back, and a broken or foreign plan is refused naming the key", "[runner]") {
  ScratchDir dir("famc_shard_plan");
  const std::string cfg = WriteConfig(dir);
  const ShardPlan plan = MustPlan(cfg, 2, dir.Path("plan.json"));
  std::string sha;
  auto back = ReadShardPlan(dir.Path("plan.json"), &sha);
  INFO(back.status().ToString());
  REQUIRE(back.ok());
  CHECK(sha == FileSha256(dir.Path("plan.json")));
  CHECK(back->shards == 2);
  REQUIRE(back->points.size() == plan.points.size());
  for (size_t i = 0; i < plan.points.size(); ++i) {
    CHECK(back->points[i].descriptor == plan.points[i].descriptor);
    CHECK(back->points[i].shard == plan.points[i].shard);
  }
  auto config = ReadConfig(cfg);
  auto points = PlanPoints(*config);
  REQUIRE(points.ok());
  CHECK(CheckShardPlan(*back, "plan.json", cfg, FileSha256(cfg), *points).ok());
  // Another config (its hash differs): refused, naming both.
  const Status other = CheckShardPlan(*back, "plan.json", "other.json", std::string(64, 'e'), *points);
  CHECK_THAT(other.message(),
             Catch::Contains("plan.json: a plan from another config") && Catch::Contains("other.json"));
  // The same hash but other points (a plan edited by hand).
  ShardPlan edited = *back;
  edited.points.pop_back();
  CHECK_THAT(CheckShardPlan(edited, "plan.json", cfg, FileSha256(cfg), *points).message(),
             Catch::Contains("is in no shard"));

  FiguresJson j = ToJson(plan);
  j["points"][1]["shard"] = 3;
  CHECK_THAT(ShardPlanFromJson(j, "p.json").status().message(),
             Catch::Contains("p.json: points[1].shard: expected an integer in [1, 2]"));
  j = ToJson(plan);
  j["points"][2]["index"] = 1;
  CHECK_THAT(ShardPlanFromJson(j, "p.json").status().message(), Catch::Contains("points[2].index: 1 is listed twice"));
  j = ToJson(plan);
  j["schema"]["name"] = "famcbench-results";
  CHECK_THAT(ShardPlanFromJson(j, "p.json").status().message(), Catch::Contains("p.json: schema: expected"));
}

TEST_CASE("shard plan: planned shards merged with the completeness check equal one run", "[runner]") {
  ScratchDir dir("famc_shard_plan");
  const std::string cfg = WriteConfig(dir);
  const std::string plan_path = dir.Path("plan.json");
  const ShardPlan plan = MustPlan(cfg, 3, plan_path);
  MustRunSweep(SweepOptionsFor(cfg, dir.Path("whole.json")));
  std::vector<std::string> shards;
  for (int i = 1; i <= 3; ++i) {
    SweepOptions o = SweepOptionsFor(cfg, dir.Path("s" + std::to_string(i) + ".json"));
    o.shard_index = i;
    o.shard_count = 3;
    o.shard_plan_path = plan_path;
    const SweepSummary s = MustRunSweep(o);
    // Exactly the plan's points of shard i.
    CHECK(s.selected == plan.ShardPoints()[static_cast<size_t>(i - 1)]);
    shards.push_back(o.output_path);
    const ResultsFile r = MustReadResults(o.output_path);
    CHECK(r.provenance.shard == std::to_string(i) + "/3");
    CHECK(r.provenance.shard_plan_sha256 == FileSha256(plan_path));
    for (const PointResult& p : r.points)
      for (const ShardPlanPoint& q : plan.points)
        if (q.descriptor == p.descriptor && q.sequence == p.sequence) CHECK(q.shard == i);
  }
  auto merged = MergeWithPlan(shards, dir.Path("merged.json"), plan_path);
  INFO(merged.status().ToString());
  REQUIRE(merged.ok());
  const ResultsFile whole = MustReadResults(dir.Path("whole.json"));
  const ResultsFile back = MustReadResults(dir.Path("merged.json"));
  REQUIRE(back.points.size() == whole.points.size());
  for (size_t i = 0; i < whole.points.size(); ++i) CHECK(SameFigures(back.points[i], whole.points[i]));
  CHECK(back.provenance.shard == "merged");
  CHECK(back.provenance.shard_plan_sha256.empty());
  REQUIRE(back.provenance.merged_from.size() == 3);
  CHECK(back.provenance.merged_from[0].shard_plan_sha256 == FileSha256(plan_path));
  // --shard alone (modulo) writes no plan field: its files keep their bytes.
  CHECK(ScratchDir::Slurp(dir.Path("whole.json")).find("shard_plan_sha256") == std::string::npos);

  SECTION("a shard file missing: exit 2 listing its points with their task, nothing written, shards kept") {
    fs::remove(shards[1]);
    auto m = MergeWithPlan(shards, dir.Path("m2.json"), plan_path);
    REQUIRE_FALSE(m.ok());
    CHECK(m.status().code() == StatusCode::kInvalidArgument);
    const std::string text = m.status().message();
    INFO(text);
    CHECK_THAT(text, Catch::Contains(std::to_string(plan.ShardPoints()[1]) + " of 8 points of the plan"));
    CHECK_THAT(text, Catch::Contains("shard tasks 2)"));
    CHECK_THAT(text, Catch::Contains("input " + shards[1] + " does not exist"));
    for (const ShardPlanPoint& p : plan.points)
      if (p.shard == 2)
        CHECK_THAT(text,
                   Catch::Contains(ShardPlan::PointName(p.sequence, p.label, p.descriptor) + ": shard task 2 of 3"));
    CHECK_FALSE(fs::exists(dir.Path("m2.json")));
    CHECK(fs::exists(shards[0]));
    CHECK(fs::exists(shards[2]));
  }
  SECTION("a point twice: refused naming the point and both files") {
    auto m = MergeWithPlan({shards[0], shards[1], shards[2], dir.Path("whole.json")}, dir.Path("m3.json"), plan_path);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.status().message(), Catch::Contains("is twice: in ") && Catch::Contains(dir.Path("whole.json")));
    CHECK_FALSE(fs::exists(dir.Path("m3.json")));
  }
  SECTION("shard files of another config: refused naming the file") {
    const std::string other = WriteConfig(dir, "other.json", "[4, 5, 7]");
    MustRunSweep(SweepOptionsFor(other, dir.Path("other_out.json")));
    auto m = MergeWithPlan({shards[0], dir.Path("other_out.json")}, dir.Path("m4.json"), plan_path);
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.status().message(),
               Catch::Contains(dir.Path("other_out.json") + " is from another config: its config_sha256 is"));
  }
  SECTION("a shard resumed with another plan is refused") {
    MustPlan(cfg, 2, dir.Path("plan2.json"));
    SweepOptions o = SweepOptionsFor(cfg, shards[0]);
    o.shard_index = 1;
    o.shard_count = 2;
    o.shard_plan_path = dir.Path("plan2.json");
    o.resume = true;
    auto s = RunSweep(o);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.status().message(), Catch::Contains("cannot resume: provenance.shard"));
    // And merged against it: the file names the plan that made it.
    auto m = MergeWithPlan(shards, dir.Path("m5.json"), dir.Path("plan2.json"));
    REQUIRE_FALSE(m.ok());
    CHECK_THAT(m.status().message(), Catch::Contains("was made with another shard plan"));
  }
}

TEST_CASE("shard plan: a sweep with a plan of another config or shard count is refused", "[runner]") {
  ScratchDir dir("famc_shard_plan");
  const std::string cfg = WriteConfig(dir);
  MustPlan(cfg, 2, dir.Path("plan.json"));
  const std::string other = WriteConfig(dir, "other.json", "[4, 5, 7]");
  SweepOptions o = SweepOptionsFor(other, dir.Path("out.json"));
  o.shard_index = 1;
  o.shard_count = 2;
  o.shard_plan_path = dir.Path("plan.json");
  auto s = RunSweep(o);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.status().message(), Catch::Contains("plan.json: a plan from another config"));
  o = SweepOptionsFor(cfg, dir.Path("out.json"));
  o.shard_index = 1;
  o.shard_count = 3;
  o.shard_plan_path = dir.Path("plan.json");
  s = RunSweep(o);
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.status().message(), Catch::Contains("the plan has 2 shards, but --shard is 1/3"));
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
}
