#include "fuzz/fuzz_util.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "codec/core/crc32.h"

namespace famc::fuzz {
namespace {

uint32_t GetU32(std::span<const uint8_t> b, size_t at) {
  return uint32_t{b[at]} | uint32_t{b[at + 1]} << 8 | uint32_t{b[at + 2]} << 16 | uint32_t{b[at + 3]} << 24;
}

void PutU32(std::span<uint8_t> b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

struct Scratch {
  std::string path;
  Scratch() {
    const char* shm = "/dev/shm";
    const char* base =
        std::filesystem::is_directory(shm) ? shm : (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
    std::string templ = std::string(base) + "/famc-fuzz-XXXXXX";
    if (mkdtemp(templ.data()) == nullptr) {
      std::perror("famc fuzz: mkdtemp");
      std::abort();
    }
    path = templ;
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

const std::string& ScratchDir() {
  static Scratch scratch;
  return scratch.path;
}

void ClearScratchDir() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScratchDir(), ec)) {
    std::filesystem::remove_all(entry.path(), ec);
  }
}

void WriteScratchFile(const std::string& name, std::string_view bytes) {
  std::ofstream out(ScratchDir() + "/" + name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "famc fuzz: cannot write %s/%s\n", ScratchDir().c_str(), name.c_str());
    std::abort();
  }
}

void FixStreamCrcs(std::span<uint8_t> stream) {
  // magic (4) + version (2) + header body length (4) + body + CRC (4).
  if (stream.size() < 10) return;
  const uint64_t body = GetU32(stream, 6);
  uint64_t at = 10 + body;
  if (at + 4 > stream.size()) return;
  PutU32(stream, at, Crc32(stream.first(at)));
  at += 4;
  // Chunks: type (1) + length (4) + payload + CRC (4).
  while (at + 5 <= stream.size()) {
    const uint64_t length = GetU32(stream, at + 1);
    const uint64_t end = at + 5 + length;
    if (end + 4 > stream.size()) return;
    PutU32(stream, end, Crc32(stream.subspan(at, end - at)));
    at = end + 4;
  }
}

}  // namespace famc::fuzz
