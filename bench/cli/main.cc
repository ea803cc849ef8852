// famcbench: the command-line front end. Each subcommand lives in its own
// file and registers itself through commands.h.
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <CLI/CLI.hpp>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"

namespace famc::cli {

int ReportError(const Status& status) {
  std::cerr << "famcbench: error: " << status.ToString() << "\n";
  return status.code() == StatusCode::kInternal ? 1 : 2;
}

namespace {

// Large animations: the matrices of a 46k-vertex x 200-frame encode are
// hundreds of MB each, fresh from mmap, and every 4 KiB page of them faults
// on first touch. On this machine's kernel (transparent huge pages in
// "madvise" mode) glibc's malloc asks for 2 MiB pages only with the tunable
// glibc.malloc.hugetlb=1, which must be in the environment when the process
// starts. So famcbench starts itself again once with it: measured on the
// twice-subdivided Chicken (46k vertices x 200 frames, pca at 2 bpvf), a
// decode in 3.2 s instead of 1.6 s and an encode 64 s instead of 110 s on
// the 4x larger one; small inputs do not change. Not when the kernel already
// uses huge pages for everything ("always") or never does, not under a
// sanitizer (its allocator is not glibc's), not when FAMC_NO_HUGE_PAGES is
// set, and not when the tunable is already given; if the exec fails the
// command just runs as it is.
void StartAgainWithHugePages(char** argv) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return;
#endif
  if (std::getenv("FAMC_NO_HUGE_PAGES") != nullptr) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(mode_file, mode);
  if (mode.find("[madvise]") == std::string::npos) return;
  std::string value = tunables != nullptr && *tunables != '\0' ? std::string(tunables) + ":" : std::string();
  value += "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Still here: the exec failed; run without (and do not hand the tunable on).
  if (tunables != nullptr)
    ::setenv("GLIBC_TUNABLES", tunables, 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
}

// glibc raises its mmap threshold to the size of every mmapped block that
// is freed (up to 32 MiB), so after the readers' and coders' temporaries of
// a few MiB the next ones come from the heap, whose freed holes stay
// resident: 4.5 bytes per vertex position of peak memory at 182k x 200 (a
// lift encode, 1,484 MB against 1,350 with the threshold held; the same
// time). Held at the dynamic maximum it keeps every block above 32 MiB
// in mmap and returns it whole.
void HoldMmapThreshold() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

}  // namespace

}  // namespace famc::cli

int main(int argc, char** argv) {
  using namespace famc::cli;
  StartAgainWithHugePages(argv);
  HoldMmapThreshold();
  CLI::App app{"famcbench: rate-distortion benchmarking of animated-mesh coders (MPEG-4 FAMC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText,
                       "print famcbench's version, the git commit of its source tree (read now), the stream format "
                       "version and the compiler, then exit");
  app.failure_message(UsageFailureMessage);
  std::vector<std::pair<CLI::App*, CommandRunner>> commands;
  auto add = [&](CommandRunner (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    CommandRunner run = adder(app);
    const auto subs = app.get_subcommands({});
    if (subs.size() > before) commands.emplace_back(subs.back(), std::move(run));
  };
  add(&AddInfoCommand);
  add(&AddEncodeCommand);
  add(&AddDecodeCommand);
  add(&AddMetricsCommand);
  add(&AddConvertCommand);
  add(&AddBdrateCommand);
  add(&AddSweepCommand);
  add(&AddMergeCommand);
  add(&AddSlurmCommand);
  add(&AddCompareCommand);
  add(&AddCheckCommand);
  add(&AddExportCommand);
  add(&AddReportCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and exit 0; a usage error exits 2 like any
    // bad input, naming a mistyped command or option with its nearest name.
    if (e.get_exit_code() == 0) return app.exit(e);
    if (const std::string unknown = UnknownNameMessage(app, argc, argv); !unknown.empty()) {
      std::cerr << "famcbench: error: " << unknown << "\n";
      return 2;
    }
    app.exit(e);
    return 2;
  }
  for (auto& [sub, run] : commands) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::cerr << "famcbench: internal error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  return 2;
}
