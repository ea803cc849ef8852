#include "bench/runner/provenance.h"

#include <charconv>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/utsname.h>
#include <unistd.h>
#include <utility>

#include <Eigen/Core>
#include <draco/core/draco_version.h>
#include <nlohmann/json.hpp>
#include <zstd.h>

#include "codec/pipeline/stream_ids.h"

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

// /proc files report a size of 0, so they are read to the end, not by size;
// "" when unreadable (then every field they give stays unknown).
std::string ReadText(const char* path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return in ? s.str() : std::string();
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Calls `line(key, value)` for every "key : value" line, and `block_end()`
// after each blank-line-separated block (one per logical CPU in cpuinfo).
template <class Line, class BlockEnd>
void ForEachField(std::string_view text, Line line, BlockEnd block_end) {
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    const std::string_view l = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    const size_t colon = l.find(':');
    if (Trim(l).empty())
      block_end();
    else if (colon != std::string_view::npos)
      line(Trim(l.substr(0, colon)), Trim(l.substr(colon + 1)));
  }
  block_end();
}

// The spec an _OPENMP date names (OpenMP's own table of release dates).
std::string OpenMpVersion(long date) {
  static constexpr std::pair<long, const char*> kSpecs[] = {{200505, "2.5"}, {200805, "3.0"}, {201107, "3.1"},
                                                            {201307, "4.0"}, {201511, "4.5"}, {201811, "5.0"},
                                                            {202011, "5.1"}, {202111, "5.2"}};
  for (const auto& [d, spec] : kSpecs)
    if (d == date) return std::string(spec) + " (" + std::to_string(date) + ")";
  return std::to_string(date);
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

void ParseCpuInfo(std::string_view cpuinfo, Machine* machine) {
  // x86 names the model in "model name"; older ARM kernels in "Processor",
  // MIPS in "cpu model". The first one wins (every CPU repeats it).
  std::string model;
  std::set<std::pair<std::string, std::string>> cores;  // (physical id, core id)
  std::string physical, core;
  bool in_block = false, every_block_has_ids = true;
  ForEachField(
      cpuinfo,
      [&](std::string_view key, std::string_view value) {
        in_block = true;
        if (model.empty() && !value.empty() && (key == "model name" || key == "Processor" || key == "cpu model"))
          model = value;
        if (key == "physical id") physical = value;
        if (key == "core id") core = value;
      },
      [&] {
        if (!in_block) return;
        if (physical.empty() || core.empty())
          every_block_has_ids = false;
        else
          cores.insert({physical, core});
        physical.clear();
        core.clear();
        in_block = false;
      });
  if (!model.empty()) machine->cpu_model = model;
  // Without ids on every CPU (ARM, some VMs) the count would be a guess.
  if (every_block_has_ids && !cores.empty()) machine->physical_cores = static_cast<int>(cores.size());
}

void ParseMemInfo(std::string_view meminfo, Machine* machine) {
  ForEachField(
      meminfo,
      [&](std::string_view key, std::string_view value) {
        if (key != "MemTotal") return;
        uint64_t kib = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), kib);
        if (r.ec == std::errc() && Trim(std::string_view(r.ptr, value.data() + value.size() - r.ptr)) == "kB" &&
            kib > 0 && kib <= UINT64_MAX / 1024)
          machine->memory_total_bytes = kib * 1024;
      },
      [] {});
}

Machine CurrentMachine() {
  Machine m;
  ParseCpuInfo(ReadText("/proc/cpuinfo"), &m);
  ParseMemInfo(ReadText("/proc/meminfo"), &m);
  if (const long n = ::sysconf(_SC_NPROCESSORS_ONLN); n > 0) m.logical_cores = static_cast<int>(n);
  if (!m.memory_total_bytes) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) m.memory_total_bytes = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page);
  }
  utsname u{};
  if (::uname(&u) == 0) {
    m.os = u.sysname;
    m.kernel = u.release;
    m.arch = u.machine;
  }
  return m;
}

Versions CurrentVersions() {
  Versions v;
  v.famcbench = FAMC_PROVENANCE_VERSION;
  v.stream_format = kFormatVersion;
  v.zstd = ZSTD_versionString();
  v.draco = draco::kDracoVersion;
  v.eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
            std::to_string(EIGEN_MINOR_VERSION);
  v.nlohmann_json = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                    "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
#ifdef _OPENMP
  v.openmp = OpenMpVersion(_OPENMP);
#endif
  v.cli11 = FAMC_PROVENANCE_CLI11_VERSION;
  if (v.cli11.empty()) v.cli11 = kUnknown;
  return v;
}

Provenance CurrentProvenance() {
  Provenance p;
  p.compiler = FAMC_PROVENANCE_COMPILER;
  p.flags = FAMC_PROVENANCE_FLAGS;
  p.build_type = FAMC_PROVENANCE_BUILD_TYPE;
  p.machine = CurrentMachine();
  p.versions = CurrentVersions();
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
