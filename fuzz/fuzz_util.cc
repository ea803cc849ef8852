#include "fuzz/fuzz_util.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace famc::fuzz {
namespace {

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

}  // namespace famc::fuzz
