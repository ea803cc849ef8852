// famcbench report RESULTS.json... -o DIR: the static site of
// bench/runner/report.h (interactive RD plots, tables and 3D players).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "bench/runner/report.h"

namespace famc::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> results;
  std::string output;
  std::vector<std::string> viewers;
  bool no_default_viewers = false;
  std::string data_dir = "data";
};

// The pages: $FAMC_REPORT_WEB_DIR, else the installed copy beside the binary
// (<prefix>/share/famcbench/report-web), else the source tree's report/web.
std::string WebDir() {
  if (const char* env = std::getenv("FAMC_REPORT_WEB_DIR"); env != nullptr && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "famcbench" / "report-web";
    if (std::filesystem::is_regular_file(installed / "index.html", ec)) return installed.string();
  }
  return FAMC_REPORT_SOURCE_WEB_DIR;
}

// three.js and Chart.js: $FAMC_JS_DIR, else Debian's /usr/share/javascript.
std::string JsDir() {
  if (const char* env = std::getenv("FAMC_JS_DIR"); env != nullptr && *env) return env;
  return "/usr/share/javascript";
}

Status RunReport(const ReportArgs& args) {
  ReportOptions options;
  options.results = args.results;
  options.output_dir = args.output;
  options.viewers = args.viewers;
  options.default_viewers = !args.no_default_viewers;
  options.data_dir = args.data_dir;
  options.assets = {WebDir(), JsDir()};
  options.progress = &std::cerr;
  ASSIGN_OR_RETURN(const ReportSummary summary, WriteReport(options));
  std::cerr << args.output << ": report of " << summary.runs << " results file(s), " << summary.sequences
            << " sequence(s), " << summary.points << " points, " << summary.viewers.size() << " 3D player(s), "
            << (summary.bytes + 512 * 1024) / (1024 * 1024) << " MiB; open " << args.output << "/index.html\n";
  return Status::Ok();
}

}  // namespace

CommandRunner AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write a static site of results files (opens from the file system, no server, no network): an index "
      "with provenance, sequences, every coder's descriptor and BD-rate tables; interactive RD plots per "
      "sequence and metric (hover for a point's descriptor, bytes by chunk and timings; click to open its "
      "player), per-frame errors, chunk shares, timings and rate-control accuracy; and 3D players of the "
      "original against the decoder's real output (each player's point is encoded and decoded again and "
      "must give the results file's figures). Pages from report/web, three.js and Chart.js from Debian's "
      "libjs-three and libjs-chart.js ($FAMC_REPORT_WEB_DIR and $FAMC_JS_DIR override the folders).");
  cmd->add_option("RESULTS", args->results,
                  "results files (results/README.md), each PATH or NAME=PATH; with several, curves are "
                  "NAME/label and the index compares every curve with its namesake in the first")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "the site's folder: created, or replaced when it is empty or an earlier report (a "
                  "temporary folder beside it is renamed into place only when complete)")
      ->required();
  cmd->add_option("--viewer", args->viewers,
                  "a point to give a 3D player, SEQ/LABEL:key=value (SEQ/LABEL without ladder; with several "
                  "files the label is NAME/label), e.g. 'chicken/pca:target_kbps=80'; repeatable")
      ->allow_extra_args(false);
  cmd->add_flag("--no-default-viewers", args->no_default_viewers,
                "leave out the default players (per sequence: the anchor and the best coder by kg BD-rate, "
                "each at the middle of the anchor's rate range)");
  cmd->add_option("--data-dir", args->data_dir,
                  "folder the sequences' data names are looked up in, as for sweep (default: data)");
  return [args] { return RunCommand([&] { return RunReport(*args); }); };
}

}  // namespace famc::cli
