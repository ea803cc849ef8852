#include "bench/runner/provenance.h"

#include <cstdio>
#include <ctime>

namespace famc {
namespace {

// Runs a shell command, capturing its stdout into `out`; false when it could
// not run or exited non-zero (no git, not a checkout).
bool RunCapture(const std::string& command, std::string* out) {
  out->clear();
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return false;
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) out->append(buf, n);
  return ::pclose(pipe) == 0;
}

bool IsHex40(const std::string& s) {
  if (s.size() != 40) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

}  // namespace

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Provenance CurrentProvenance() {
  Provenance p;
  p.compiler = FAMC_PROVENANCE_COMPILER;
  p.flags = FAMC_PROVENANCE_FLAGS;
  p.build_type = FAMC_PROVENANCE_BUILD_TYPE;
  p.date = UtcNow();
  const std::string git = "git -C '" FAMC_PROVENANCE_SOURCE_DIR "' ";
  std::string out;
  if (RunCapture(git + "rev-parse HEAD 2>/dev/null", &out)) {
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    if (IsHex40(out)) {
      p.git_commit = out;
      // Untracked files count as dirty too (a new source file changes the
      // build), except under results/, where sweeps write their outputs.
      if (RunCapture(git + "status --porcelain -- . ':(exclude)results' 2>/dev/null", &out)) p.git_dirty = !out.empty();
    }
  }
  return p;
}

}  // namespace famc
