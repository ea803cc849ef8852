// Provenance of a results file (DESIGN.md §10, STYLE.md lesson 9): what built
// the binary, from which commit, with which libraries, on which machine,
// when, with which config. Every field is documented in results/README.md
// ("provenance").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// What a field reads when the machine does not say (no /proc, a CPU that
// does not name itself): written as the string "unknown", never a failure.
inline constexpr const char* kUnknown = "unknown";

// The machine a sweep ran on: its timings and peak memory are this
// machine's. Every field may be unknown (an ARM board without "model name",
// a container without /proc): reading them never fails a sweep.
struct Machine {
  std::string cpu_model = kUnknown;            // /proc/cpuinfo "model name" (else "Processor"/"cpu model")
  std::optional<int> logical_cores;            // sysconf(_SC_NPROCESSORS_ONLN), online logical CPUs
  std::optional<int> physical_cores;           // distinct (physical id, core id) of /proc/cpuinfo
  std::optional<uint64_t> memory_total_bytes;  // /proc/meminfo MemTotal, else sysconf pages x page size, bytes
  std::string os = kUnknown;                   // uname(2) sysname, "Linux"
  std::string kernel = kUnknown;               // uname(2) release, "6.1.0-18-amd64"
  std::string arch = kUnknown;                 // uname(2) machine, "x86_64"
  bool operator==(const Machine&) const = default;
};

// Versions of what made the figures: famcbench itself and every library a
// figure goes through. Libraries linked at run time give their run-time
// version (zstd), header-only ones the version compiled in. The compiler is
// Provenance::compiler and the source commit Provenance::git_commit.
struct Versions {
  std::string famcbench = kUnknown;      // CMake PROJECT_VERSION, "0.1.0"
  std::optional<int> stream_format;      // kFormatVersion of the streams it writes (codec/pipeline/stream_ids.h)
  std::string zstd = kUnknown;           // ZSTD_versionString() of the loaded libzstd, "1.5.4"
  std::string draco = kUnknown;          // draco::kDracoVersion of the headers built against, "1.5.5"
  std::string eigen = kUnknown;          // EIGEN_WORLD.MAJOR.MINOR_VERSION, "3.4.0"
  std::string nlohmann_json = kUnknown;  // NLOHMANN_JSON_VERSION_MAJOR.MINOR.PATCH, "3.11.2"
  std::string openmp = kUnknown;         // the _OPENMP date and the spec it names, "4.5 (201511)"
  std::string cli11 = kUnknown;          // CLI11 version of the command-line front end, "2.1.2"
  bool operator==(const Versions&) const = default;
};

// One input of `famcbench merge`, recorded in the merged file.
struct MergedFrom {
  std::string file;           // path as given on the command line
  std::string git_commit;     // that file's provenance.git_commit
  bool git_dirty = false;     // that file's provenance.git_dirty
  std::string config_sha256;  // that file's provenance.config_sha256
  std::string shard;          // that file's provenance.shard
  Machine machine;            // that file's provenance.machine (a shard may run on another node)
  std::string shard_plan_sha256;  // that file's provenance.shard_plan_sha256 ("" when it has none)
  bool operator==(const MergedFrom&) const = default;
};

struct Provenance {
  std::string git_commit = "unknown";   // 40 hex digits of HEAD, or "unknown" (no git / no checkout)
  bool git_dirty = false;               // `git status --porcelain` printed anything outside results/
  std::string compiler;                 // "GNU 12.2.0" (CMake compiler id and version)
  std::string flags;                    // CMAKE_CXX_FLAGS + build-type flags (+ sanitizer flags)
  std::string build_type;               // CMAKE_BUILD_TYPE, "Release"
  int threads = 1;                      // OpenMP threads per point
  std::string date;                     // UTC start of the run, "2026-12-13T18:00:00Z"
  std::string config_path;              // as given on the command line
  std::string config_sha256;            // SHA-256 of the config file's bytes, 64 hex digits
  std::string shard = "1/1";            // "i/N" of --shard, or "merged"
  // SHA-256 of the --shard-plan file that chose this shard's points
  // (shard_plan.h); "" for --shard alone (index modulo N) and not written then.
  std::string shard_plan_sha256;
  Machine machine;                      // where the points ran (a v1 file: every field unknown)
  Versions versions;                    // what made the figures (a v1 file: every field unknown)
  std::vector<MergedFrom> merged_from;  // inputs of `merge` (empty otherwise)
  bool operator==(const Provenance&) const = default;
};

// Fills git_commit / git_dirty (by running git at run time in the source tree
// this binary was configured from: a commit baked in at configure time would
// be stale), compiler, flags and build_type (compile definitions), machine,
// versions and date (now). The caller sets threads, config_path,
// config_sha256 and shard.
Provenance CurrentProvenance();

// This machine (CurrentMachine) and this binary's versions (CurrentVersions).
Machine CurrentMachine();
Versions CurrentVersions();

// The parsers behind CurrentMachine, for any text (tests give their own):
// fill what the text states and leave the rest as it was. `cpuinfo` is
// /proc/cpuinfo's text (cpu_model, physical_cores), `meminfo` /proc/meminfo's
// (memory_total_bytes from "MemTotal: N kB").
void ParseCpuInfo(std::string_view cpuinfo, Machine* machine);
void ParseMemInfo(std::string_view meminfo, Machine* machine);

// "YYYY-MM-DDTHH:MM:SSZ" of the current time, UTC.
std::string UtcNow();

}  // namespace famc
