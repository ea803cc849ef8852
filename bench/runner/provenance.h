// Provenance of a results file (DESIGN.md §10, STYLE.md lesson 9): what built
// the binary, from which commit, when, with which config. Every field is
// documented in results/README.md ("provenance").
#pragma once

#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// One input of `famcbench merge`, recorded in the merged file.
struct MergedFrom {
  std::string file;           // path as given on the command line
  std::string git_commit;     // that file's provenance.git_commit
  bool git_dirty = false;     // that file's provenance.git_dirty
  std::string config_sha256;  // that file's provenance.config_sha256
  std::string shard;          // that file's provenance.shard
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
  std::vector<MergedFrom> merged_from;  // inputs of `merge` (empty otherwise)
  bool operator==(const Provenance&) const = default;
};

// Fills git_commit / git_dirty (by running git at run time in the source tree
// this binary was configured from: a commit baked in at configure time would
// be stale), compiler, flags and build_type (compile definitions) and date
// (now). The caller sets threads, config_path, config_sha256 and shard.
Provenance CurrentProvenance();

// "YYYY-MM-DDTHH:MM:SSZ" of the current time, UTC.
std::string UtcNow();

}  // namespace famc
