// famcbench slurm's logic (bench/runner/slurm.h) without a cluster: the
// batch scripts and sbatch commands, the dry run, and every bad input
// (--shards out of range, no sbatch, existing outputs, resume without a plan
// or with a plan of another config). Submitting through a fake sbatch is in
// tests/bench/cli/slurm_cli_test.cpp.
#include "bench/runner/slurm.h"

#include <filesystem>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"

using namespace famc;
namespace fs = std::filesystem;

namespace {

using famc::test::ScratchDir;

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";

// Faerie frames [0, 16) x (none + lift at 3 ladder values) = 4 points.
std::string WriteConfig(const ScratchDir& dir, const std::string& name = "cfg.json",
                        const std::string& ladder = "[4, 5, 6]") {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  return dir.Write(name, R"({"name": "slurm test", "threads": 1,
    "sequences": [{"name": "f0", "path": ")" +
                             kFaerie +
                             R"(", "frames": [0, 16]}],
    "coders": [{"coder": "none"}, {"coder": "lift", "params": {"clusters": 4}, "ladder": {"qCoord": )" +
                             ladder + "}}]}");
}

SlurmOptions OptionsFor(const ScratchDir& dir, const std::string& config, int shards) {
  SlurmOptions o;
  o.config_path = config;
  o.output_path = dir.Path("out.json");
  o.shards = shards;
  o.famcbench_path = "/opt/famc/bin/famcbench";
  o.data_dir = "/data";
  return o;
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

TEST_CASE("slurm: array specs and shell quoting", "[runner]") {
  CHECK(ArraySpec({1, 2, 3, 4}) == "1-4");
  CHECK(ArraySpec({2, 4}) == "2,4");
  CHECK(ArraySpec({1, 2, 4, 5, 6, 9}) == "1-2,4-6,9");
  CHECK(ArraySpec({7}) == "7");
  CHECK(ShellCommandLine({"sbatch", "--chdir=/a b", "it's"}) == "sbatch '--chdir=/a b' 'it'\\''s'");
}

TEST_CASE("slurm: the batch scripts run the planned shard with --resume and the checked merge", "[runner]") {
  ScratchDir dir("famc_slurm");
  const std::string cfg = WriteConfig(dir);
  SlurmOptions o = OptionsFor(dir, cfg, 2);
  o.partition = "short";
  o.time = "0:30:00";
  o.mem = "4G";
  o.jobs = 2;
  o.sbatch_args = {"--account=proj", "--requeue"};
  const JobFolder folder = JobFolderFor(o.output_path);
  CHECK(folder.dir == dir.Path("out.json") + ".slurm");
  CHECK(folder.ShardFile(3) == folder.dir + "/shard-3.json");
  ShardPlan plan;
  plan.shards = 2;
  const SlurmBatch b = MakeSlurmBatch(o, folder, plan, {1, 2}, 1, "slurm test", "/work/here");
  CHECK(b.array_spec == "1-2");
  CHECK_THAT(b.array_script,
             Catch::Contains("exec /opt/famc/bin/famcbench sweep " + cfg + " --shard-plan " + folder.plan +
                             " --shard \"${SLURM_ARRAY_TASK_ID}/2\" --resume -o " + folder.dir +
                             "/shard-\"${SLURM_ARRAY_TASK_ID}\".json --jobs 2 --data-dir /data\n"));
  CHECK_THAT(b.merge_script,
             Catch::Contains("exec /opt/famc/bin/famcbench merge --shard-plan " + folder.plan + " " +
                             folder.ShardFile(1) + " " + folder.ShardFile(2) + " -o " + dir.Path("out.json") + "\n"));
  CHECK(b.array_command.front() == "sbatch");
  CHECK(b.array_command.back() == folder.array_script);
  for (const char* a :
       {"--parsable", "--array=1-2", "--job-name=famc-slurm_test", "--chdir=/work/here", "--partition=short",
        "--time=0:30:00", "--mem=4G", "--cpus-per-task=2", "--account=proj", "--requeue", "--open-mode=append"})
    CHECK(Contains(b.array_command, a));
  CHECK(Contains(b.array_command, "--output=" + folder.logs + "/shard-%a.out"));
  CHECK(b.merge_command.back() == folder.merge_script);
  CHECK(Contains(b.merge_command, "--job-name=famc-slurm_test-merge"));
  CHECK(Contains(b.merge_command, "--cpus-per-task=1"));
  CHECK(Contains(b.merge_command, "--account=proj"));
  // --cpus-per-task given wins over jobs x threads.
  o.cpus_per_task = 8;
  CHECK(Contains(MakeSlurmBatch(o, folder, plan, {2}, 1, "x", "/w").array_command, "--cpus-per-task=8"));
}

TEST_CASE("slurm: a dry run prints the plan, the commands and the scripts and writes nothing", "[runner]") {
  ScratchDir dir("famc_slurm");
  const std::string cfg = WriteConfig(dir);
  SlurmOptions o = OptionsFor(dir, cfg, 2);
  o.dry_run = true;
  o.sbatch = "famc-no-such-sbatch";  // a dry run needs no sbatch
  std::ostringstream out;
  auto sub = SubmitSlurmSweep(o, out);
  INFO(sub.status().ToString() << "\n" << out.str());
  REQUIRE(sub.ok());
  CHECK(sub->array_job_id.empty());
  CHECK(sub->shards == std::vector<int>{1, 2});
  const std::string text = out.str();
  CHECK_THAT(text, Catch::Contains("shard plan: 4 points in 2 shards balanced by expected cost"));
  CHECK_THAT(text, Catch::Contains("shard 1: ") && Catch::Contains("shard 2: "));
  CHECK_THAT(text, Catch::Contains("--array=1-2") && Catch::Contains("--dependency=afterany:"));
  CHECK_THAT(text, Catch::Contains("==> " + dir.Path("out.json") + ".slurm/array.sh <==\n#!/bin/bash\n"));
  CHECK_THAT(text, Catch::Contains(" merge --shard-plan "));
  CHECK_FALSE(fs::exists(dir.Path("out.json.slurm")));
  CHECK_FALSE(fs::exists(dir.Path("out.json")));
}

TEST_CASE("slurm: bad input exits with a message naming the cause and writes nothing", "[runner]") {
  ScratchDir dir("famc_slurm");
  const std::string cfg = WriteConfig(dir);
  auto fails = [](const SlurmOptions& o, const std::string& expected) {
    std::ostringstream out;
    auto sub = SubmitSlurmSweep(o, out);
    REQUIRE_FALSE(sub.ok());
    CHECK(sub.status().code() == StatusCode::kInvalidArgument);
    CHECK_THAT(sub.status().message(), Catch::Contains(expected));
  };
  SlurmOptions o = OptionsFor(dir, cfg, 2);
  o.dry_run = true;
  o.shards = 0;
  fails(o, "--shards 0 is below 1");
  o.shards = 5;
  fails(o, "--shards 5 is more than the config's 4 points");
  o.shards = 2;
  o.sbatch_args = {"account=proj"};
  fails(o, "--sbatch-arg 'account=proj': expected one sbatch option");
  o.sbatch_args.clear();
  o.dry_run = false;
  o.sbatch = "famc-no-such-sbatch";
  fails(o, "no 'famc-no-such-sbatch' on PATH");
  fails(o, "scripts/install-deps.sh --slurm");
  fails(o, "famcbench sweep " + cfg + " -o " + dir.Path("out.json"));
  o.sbatch = "/bin/true";  // found; the checks below come before any submission
  o.resume = true;
  fails(o, "cannot resume: " + dir.Path("out.json") + ".slurm/plan.json does not exist");
  o.resume = false;
  dir.Write("out.json", "mine");
  fails(o, "out.json: already exists: use --resume");
  CHECK(ScratchDir::Slurp(dir.Path("out.json")) == "mine");
  fs::remove(dir.Path("out.json"));
  fs::create_directories(dir.Path("out.json.slurm"));
  fails(o, "out.json.slurm: already exists (an earlier submission)");
  CHECK(fs::is_empty(dir.Path("out.json.slurm")));

  SECTION("resume with a plan of another config") {
    SlurmOptions d = OptionsFor(dir, cfg, 2);
    d.dry_run = true;
    const std::string other = WriteConfig(dir, "other.json", "[4, 5, 7]");
    d.output_path = dir.Path("o2.json");
    // A real plan for cfg in o2.json.slurm/, then a resume with another config.
    fs::create_directories(dir.Path("o2.json.slurm"));
    {
      std::ostringstream out;
      SlurmOptions w = d;
      w.dry_run = false;
      w.sbatch = "/bin/false";  // plan and scripts are written, then sbatch fails
      auto sub = SubmitSlurmSweep(w, out);
      REQUIRE_FALSE(sub.ok());  // the folder exists: refused before anything
    }
    fs::remove(dir.Path("o2.json.slurm"));
    SlurmOptions w = d;
    w.dry_run = false;
    w.sbatch = "/bin/false";
    std::ostringstream out;
    auto sub = SubmitSlurmSweep(w, out);
    REQUIRE_FALSE(sub.ok());
    CHECK_THAT(sub.status().message(), Catch::Contains("the job array: sbatch exited with status 1"));
    REQUIRE(fs::exists(dir.Path("o2.json.slurm/plan.json")));
    d.config_path = other;
    d.resume = true;
    fails(d, "plan.json: a plan from another config");
    d.config_path = cfg;
    d.shards = 3;
    fails(d, "cannot resume with --shards 3: ");
  }
}
