// End-to-end tests of `famcbench slurm` (FAMC_CLI_PATH) without a cluster:
// a fake `sbatch` first on PATH records what is submitted (its arguments,
// the dependency) and prints job ids; the batch scripts it was given are
// then run here as Slurm would run them (SLURM_ARRAY_TASK_ID set), so the
// whole path, the merge's completeness check and --resume are tested in
// ctest. scripts/test-slurm.sh does the same on a real one-node Slurm.
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/cli/sweep_config.h"

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;

// A fake sbatch in <dir>/bin: appends its arguments (one line per call,
// each argument between < >) to <dir>/sbatch.log and prints job ids 1001,
// 1002, ... as `sbatch --parsable` does.
void InstallFakeSbatch(const ScratchDir& dir) {
  fs::create_directories(dir.Path("bin"));
  const std::string fake = dir.Write("bin/sbatch", R"(#!/bin/sh
log=')" + dir.Path("sbatch.log") + R"('
n=$(( $(cat "$log" 2>/dev/null | wc -l) + 1001 ))
for a in "$@"; do printf '<%s> ' "$a"; done >> "$log"
echo >> "$log"
echo "$n;cluster"
)");
  fs::permissions(fake, fs::perms::owner_all);
}

// famcbench slurm ARGS with the fake sbatch first on PATH.
RunResult Slurm(const ScratchDir& dir, const std::string& args) {
  return dir.Exec("/usr/bin/env", "PATH='" + dir.Path("bin") + "':\"$PATH\" '" FAMC_CLI_PATH "' slurm " + args);
}

// Runs a batch script as Slurm would: bash, with the array task id set.
RunResult RunScript(const ScratchDir& dir, const std::string& script, int task = 0) {
  return dir.Exec("/usr/bin/env", (task > 0 ? "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " " : std::string()) +
                                      "bash '" + script + "'");
}

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ScratchDir::Slurp(path)); }

}  // namespace

TEST_CASE("slurm cli: submits the array and the merge after it, and the scripts give the local sweep's points",
          "[cli]") {
  ScratchDir dir("famc_slurm_cli");
  InstallFakeSbatch(dir);
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4, 5, 6, 7]"));
  const std::string out = dir.Path("out.json");
  const std::string job = out + ".slurm";
  RunResult r =
      Slurm(dir, "'" + cfg + "' -o '" + out + "' --shards 3 --partition debug --time 10 --sbatch-arg=--qos=low");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("5 points in 3 shards"));
  CHECK_THAT(r.out, Catch::Contains("array job: 1001 (tasks 1-3 of 3"));
  CHECK_THAT(r.out, Catch::Contains("merge job: 1002 ") && Catch::Contains("afterany:1001"));
  CHECK_THAT(r.out, Catch::Contains("squeue -j 1001,1002") && Catch::Contains("sacct -j 1001,1002"));
  const std::string log = ScratchDir::Slurp(dir.Path("sbatch.log"));
  const std::string array_call = log.substr(0, log.find('\n'));
  const std::string merge_call = log.substr(log.find('\n') + 1);
  for (const std::string& a :
       std::vector<std::string>{"<--parsable>", "<--array=1-3>", "<--partition=debug>", "<--time=10>", "<--qos=low>",
                                "<--cpus-per-task=1>", "<" + job + "/array.sh>"})
    CHECK_THAT(array_call, Catch::Contains(a));
  CHECK_THAT(array_call, !Catch::Contains("--dependency"));
  for (const std::string& a : std::vector<std::string>{"<--parsable>", "<--dependency=afterany:1001>",
                                                       "<--partition=debug>", "<--qos=low>", "<" + job + "/merge.sh>"})
    CHECK_THAT(merge_call, Catch::Contains(a));
  CHECK(fs::exists(job + "/plan.json"));
  CHECK_THAT(ScratchDir::Slurp(job + "/jobs.txt"), Catch::Contains(" array 1001 shards 1-3 merge 1002"));
  CHECK_FALSE(fs::exists(out));  // the merge job writes it

  // The tasks and the merge, run here as Slurm would run them.
  for (int task = 1; task <= 3; ++task) {
    const RunResult t = RunScript(dir, job + "/array.sh", task);
    INFO("task " << task << ": " << t.err);
    REQUIRE(t.exit_status == 0);
  }
  RunResult m = RunScript(dir, job + "/merge.sh");
  INFO(m.err);
  REQUIRE(m.exit_status == 0);
  REQUIRE(dir.Exec(FAMC_CLI_PATH, "sweep '" + cfg + "' -o '" + dir.Path("local.json") + "'").exit_status == 0);
  const RunResult check = dir.Exec(FAMC_CLI_PATH, "check '" + out + "' --against '" + dir.Path("local.json") +
                                                      "' --tolerances '" + dir.Write("zero.json", R"({"bytes_rel": 0,
    "distortion_rel": 0, "distortion_metrics": ["kg", "kg_vertex_mean", "rmse_rel", "da_vertex"],
    "bd_rate_margin_pct": 0, "require_all_points": true})") +
                                                      "'");
  INFO(check.out << check.err);
  CHECK(check.exit_status == 0);
  CHECK(ReadJson(out)["points"].size() == 5);

  // A second submission into the same output is refused; nothing overwritten.
  const std::string before = ScratchDir::Slurp(out);
  r = Slurm(dir, "'" + cfg + "' -o '" + out + "' --shards 3");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("already exists: use --resume"));
  CHECK(ScratchDir::Slurp(out) == before);
  // Resumed when everything is there: nothing to submit.
  r = Slurm(dir, "'" + cfg + "' -o '" + out + "' --resume");
  INFO(r.out << r.err);
  CHECK(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("nothing to submit"));
}

TEST_CASE("slurm cli: a lost shard makes the merge exit 2 naming its points and task, and --resume reruns it",
          "[cli]") {
  ScratchDir dir("famc_slurm_cli");
  InstallFakeSbatch(dir);
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4, 5, 6, 7]"));
  const std::string out = dir.Path("out.json");
  const std::string job = out + ".slurm";
  RunResult r = Slurm(dir, "'" + cfg + "' -o '" + out + "' --shards 2");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  REQUIRE(RunScript(dir, job + "/array.sh", 1).exit_status == 0);  // task 2 never ran (killed, say)
  const RunResult m = RunScript(dir, job + "/merge.sh");
  INFO(m.err);
  CHECK(m.exit_status == 2);
  CHECK_THAT(m.err, Catch::Contains("merge: incomplete: ") && Catch::Contains("(shard tasks 2)"));
  CHECK_THAT(m.err, Catch::Contains(": shard task 2 of 2"));
  CHECK_THAT(m.err, Catch::Contains("input " + job + "/shard-2.json does not exist"));
  CHECK_FALSE(fs::exists(out));
  CHECK(fs::exists(job + "/shard-1.json"));

  r = Slurm(dir, "'" + cfg + "' -o '" + out + "' --resume");
  INFO(r.out << r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out,
             Catch::Contains("shard 1: complete") && Catch::Contains("shard 2: ") && Catch::Contains("resubmitted"));
  const std::string log = ScratchDir::Slurp(dir.Path("sbatch.log"));
  CHECK_THAT(log, Catch::Contains("<--array=2>"));
  CHECK_THAT(log, Catch::Contains("<--dependency=afterany:1003>"));
  REQUIRE(RunScript(dir, job + "/array.sh", 2).exit_status == 0);
  const RunResult m2 = RunScript(dir, job + "/merge.sh");
  INFO(m2.err);
  REQUIRE(m2.exit_status == 0);
  CHECK(ReadJson(out)["points"].size() == 5);
}

TEST_CASE("slurm cli: no sbatch on PATH, --shards out of range and a dry run", "[cli]") {
  ScratchDir dir("famc_slurm_cli");
  const std::string cfg = dir.Write("c.json", famc::test::FaerieConfig("[4, 5]"));
  const std::string out = dir.Path("out.json");
  RunResult r =
      dir.Exec("/usr/bin/env", "PATH=/nonexistent '" FAMC_CLI_PATH "' slurm '" + cfg + "' -o '" + out + "' --shards 2");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("no 'sbatch' on PATH") && Catch::Contains("scripts/install-deps.sh --slurm") &&
                        Catch::Contains("famcbench sweep"));
  r = dir.Exec(FAMC_CLI_PATH, "slurm '" + cfg + "' -o '" + out + "' --shards 4 --dry-run");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--shards 4 is more than the config's 3 points"));
  r = dir.Exec(FAMC_CLI_PATH, "slurm '" + cfg + "' -o '" + out + "' --shards 0 --dry-run");
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("--shards 0 is below 1"));
  r = dir.Exec(FAMC_CLI_PATH, "slurm '" + cfg + "' -o '" + out + "' --shards 2 --dry-run");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  CHECK_THAT(r.out, Catch::Contains("3 points in 2 shards") && Catch::Contains("expected"));
  CHECK_THAT(r.out, Catch::Contains("#!/bin/bash") && Catch::Contains(" sweep ") && Catch::Contains(" merge "));
  CHECK_FALSE(fs::exists(out + ".slurm"));
}
