// famcbench merge A.json B.json ... -o ALL.json: shard outputs into one results file.
#include <iostream>
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/merge.h"

namespace famc::cli {

CommandRunner AddMergeCommand(CLI::App& app) {
  auto options = std::make_shared<MergeOptions>();
  auto verbosity = std::make_shared<Verbosity>(Verbosity::kNormal);
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Merge results files (e.g. the shards of one sweep) into one, sorted in config order. Refuses files from "
      "different configs (provenance.config_sha256) or builds (git_commit, git_dirty) unless --force, and a point "
      "present twice with different figures.");
  cmd->add_option("INPUTS", options->inputs, "results files, JSON")->required();
  cmd->add_option("-o,--output", options->output_path,
                  "merged results file to write, JSON (written atomically; refused while a sweep writes it)")
      ->required();
  cmd->add_flag("--force", options->force,
                "merge even if the config hashes or git commits differ (default: off; each input is listed in "
                "provenance.merged_from either way)");
  cmd->add_option("--shard-plan", options->shard_plan_path,
                  "PLAN: also check completeness against this shard plan (famcbench slurm): every point in exactly "
                  "one input (a failed point counts, and is listed), every input from the plan's config; else exit 2 "
                  "listing each missing point with its shard task, and write nothing (default: none)");
  AddVerbosityFlags(cmd, verbosity.get(), "each input's shard, git commit and config hash");
  return [options, verbosity] {
    return RunCommand([&]() -> Status {
      ASSIGN_OR_RETURN(const ResultsFile merged, MergeResultsFiles(*options));
      for (const MergedFrom& in : merged.provenance.merged_from)
        Notes(*verbosity, Verbosity::kVerbose)
            << in.file << ": shard " << in.shard << ", git commit " << in.git_commit
            << (in.git_dirty ? " (with uncommitted changes)" : "") << ", config_sha256 " << in.config_sha256 << "\n";
      Notes(*verbosity) << options->output_path << ": " << merged.points.size() << " points from "
                        << options->inputs.size() << " files\n";
      if (!merged.failed.empty()) {
        std::cerr << "famcbench: " << merged.failed.size() << " failed point" << (merged.failed.size() == 1 ? "" : "s")
                  << " (in " << options->output_path << "'s failed_points; a resumed sweep runs them again):\n";
        for (const FailedPoint& f : merged.failed)
          std::cerr << "  " << f.sequence << "/" << f.label << " (" << f.descriptor << "): " << f.message << "\n";
      }
      return Status::Ok();
    });
  };
}

}  // namespace famc::cli
