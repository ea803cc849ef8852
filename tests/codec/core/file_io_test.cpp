// AtomicFileWriter, AtomicFileGroup and OutputLock (codec/core/file_io.h):
// long names, symlinks, folders, permissions, the group's rollback, the lock.
#include "codec/core/file_io.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

namespace {

namespace fs = std::filesystem;
using famc::AtomicFileGroup;
using famc::AtomicFileWriter;
using famc::OutputLock;
using famc::Status;
using famc::StatusCode;
using famc::WriteFileAtomic;

// A fresh folder per test case, removed at the end.
struct Folder {
  fs::path dir;
  Folder() {
    static int counter = 0;
    dir = fs::temp_directory_path() /
          ("famc_file_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
  // Every name in the folder (hidden ones too), sorted.
  std::vector<std::string> Names(const fs::path& sub = {}) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / sub)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

}  // namespace

TEST_CASE("file_io: names of 246 to 255 bytes are written (the temporary name stays within NAME_MAX)", "[core]") {
  Folder f;
  for (size_t length = 246; length <= 255; ++length) {
    const std::string name = std::string(length - 5, 'n') + ".famc";
    const std::string text = std::to_string(length);
    REQUIRE(WriteFileAtomic(f / name, text).ok());
    CHECK(Slurp(f / name) == text);
    REQUIRE(WriteFileAtomic(f / name, std::string("again")).ok());  // replacing an existing file too
    CHECK(Slurp(f / name) == "again");
  }
  CHECK(f.Names().size() == 10);  // no temporary left
  // A name of 256 bytes is the file system's error, naming the file.
  const std::string too_long = f / std::string(256, 'x');
  const Status s = WriteFileAtomic(too_long, std::string("x"));
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.message(), Catch::Contains(too_long));
  CHECK(f.Names().size() == 10);
  // A multibyte name is cut on a character boundary in the temporary name.
  std::string utf8;
  while (utf8.size() + 2 <= 250) utf8 += "\xc3\xa9";  // U+00E9
  REQUIRE(WriteFileAtomic(f / (utf8 + ".x"), std::string("e")).ok());
  CHECK(Slurp(f / (utf8 + ".x")) == "e");
}

TEST_CASE("file_io: a symlink is written through, also a dangling one, and the link stays", "[core]") {
  Folder f;
  fs::create_directories(f.dir / "real");
  Put(f / "real/target.bin", "old");
  fs::create_symlink("real/target.bin", f.dir / "link.bin");  // relative to the link's folder
  REQUIRE(WriteFileAtomic(f / "link.bin", std::string("new")).ok());
  CHECK(fs::is_symlink(f.dir / "link.bin"));
  CHECK(Slurp(f / "real/target.bin") == "new");
  CHECK(f.Names("real") == std::vector<std::string>{"target.bin"});  // the temporary was beside the target

  // A chain of two links, the last one absolute.
  fs::create_symlink(fs::absolute(f.dir / "link.bin"), f.dir / "link2.bin");
  REQUIRE(WriteFileAtomic(f / "link2.bin", std::string("newer")).ok());
  CHECK(Slurp(f / "real/target.bin") == "newer");
  CHECK(fs::is_symlink(f.dir / "link2.bin"));

  // Dangling: the target is created, as `>` in a shell does.
  fs::create_symlink("real/created.bin", f.dir / "dangling.bin");
  REQUIRE(WriteFileAtomic(f / "dangling.bin", std::string("made")).ok());
  CHECK(fs::is_symlink(f.dir / "dangling.bin"));
  CHECK(Slurp(f / "real/created.bin") == "made");

  // Dangling into a missing folder: an error naming the link and its target.
  fs::create_symlink("nowhere/x.bin", f.dir / "lost.bin");
  const Status lost = famc::CheckOutputPath(f / "lost.bin");
  REQUIRE_FALSE(lost.ok());
  CHECK_THAT(lost.message(), Catch::Contains("lost.bin (a link to ") && Catch::Contains("nowhere does not exist"));
  CHECK_FALSE(WriteFileAtomic(f / "lost.bin", std::string("x")).ok());

  // A loop.
  fs::create_symlink("loop_b", f.dir / "loop_a");
  fs::create_symlink("loop_a", f.dir / "loop_b");
  const Status loop = WriteFileAtomic(f / "loop_a", std::string("x"));
  REQUIRE_FALSE(loop.ok());
  CHECK_THAT(loop.message(), Catch::Contains("symbolic links"));
}

TEST_CASE("file_io: a folder as output is refused saying so, before and at Open()", "[core]") {
  Folder f;
  fs::create_directories(f.dir / "sub.famc");
  fs::create_directory_symlink("sub.famc", f.dir / "to_sub");
  for (const char* name : {"sub.famc", "to_sub"}) {
    const Status check = famc::CheckOutputPath(f / name);
    CHECK(check.code() == StatusCode::kInvalidArgument);
    CHECK_THAT(check.message(), Catch::Contains(name) && Catch::Contains("is a folder"));
    AtomicFileWriter w(f / name);
    const Status open = w.Open();
    CHECK_THAT(open.message(), Catch::Contains("is a folder"));
  }
  const Status missing = famc::CheckOutputPath(f / "no/such/out.famc");
  CHECK_THAT(missing.message(), Catch::Contains("folder ") && Catch::Contains("does not exist"));
  CHECK(famc::CheckOutputPath(f / "fine.famc").ok());
  CHECK(f.Names() == std::vector<std::string>{"sub.famc", "to_sub"});
}

TEST_CASE("file_io: a replaced file keeps its permission bits", "[core]") {
  Folder f;
  Put(f / "p.bin", "old");
  fs::permissions(f.dir / "p.bin", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  REQUIRE(WriteFileAtomic(f / "p.bin", std::string("new")).ok());
  CHECK(fs::status(f.dir / "p.bin").permissions() ==
        (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
}

TEST_CASE("file_io: AtomicFileGroup replaces, creates and removes together", "[core]") {
  Folder f;
  Put(f / "a", "old a");
  Put(f / "stale", "old stale");
  AtomicFileGroup group;
  for (const std::string name : {"a", "b"}) {
    AtomicFileWriter& w = group.Add(f / name);
    REQUIRE(w.Open().ok());
    REQUIRE(w.Write("new " + name).ok());
    REQUIRE(w.Close().ok());
  }
  group.Remove(f / "stale");
  group.Remove(f / "already_gone");
  CHECK(Slurp(f / "a") == "old a");  // nothing visible before Commit
  REQUIRE(group.Commit().ok());
  CHECK(Slurp(f / "a") == "new a");
  CHECK(Slurp(f / "b") == "new b");
  CHECK(f.Names() == std::vector<std::string>{"a", "b"});
}

TEST_CASE("file_io: a failed AtomicFileGroup commit puts every old file back", "[core]") {
  Folder f;
  Put(f / "a", "old a");
  Put(f / "stale", "old stale");
  {
    AtomicFileGroup group;
    for (const std::string name : {"a", "b", "c"}) {
      AtomicFileWriter& w = group.Add(f / name);
      REQUIRE(w.Open().ok());
      REQUIRE(w.Write("new " + name).ok());
      REQUIRE(w.Close().ok());
    }
    group.Remove(f / "stale");
    // "c" becomes a folder after the writers were opened: the third rename fails.
    fs::create_directories(f.dir / "c" / "inside");
    const Status s = group.Commit();
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Catch::Contains("c: is a folder"));
  }
  CHECK(Slurp(f / "a") == "old a");
  CHECK(Slurp(f / "stale") == "old stale");
  CHECK(f.Names() == std::vector<std::string>{"a", "c", "stale"});  // no "b", no temporary, no backup
  CHECK(fs::is_directory(f.dir / "c" / "inside"));
}

TEST_CASE("file_io: an uncommitted group writer leaves nothing", "[core]") {
  Folder f;
  Put(f / "a", "old a");
  {
    AtomicFileGroup group;
    AtomicFileWriter& w = group.Add(f / "a");
    REQUIRE(w.Open().ok());
    REQUIRE(w.Write(std::string("partial")).ok());
    CHECK(group.Commit().code() == StatusCode::kInternal);  // not closed
  }
  CHECK(Slurp(f / "a") == "old a");
  CHECK(f.Names() == std::vector<std::string>{"a"});
}

TEST_CASE("file_io: OutputLock refuses a second holder naming the output and the pid", "[core]") {
  Folder f;
  const std::string out = f / "results.json";
  {
    auto first = OutputLock::Acquire(out);
    REQUIRE(first.ok());
    CHECK(fs::exists((*first)->lock_path()));
    CHECK(fs::path((*first)->lock_path()).filename() == ".results.json.lock");
    // flock locks belong to the open file, so a second open in this process conflicts like another process.
    auto second = OutputLock::Acquire(out);
    REQUIRE_FALSE(second.ok());
    CHECK_THAT(second.status().message(), Catch::Contains(out) &&
                                              Catch::Contains("(pid " + std::to_string(::getpid()) + ")") &&
                                              Catch::Contains(".results.json.lock"));
    // Through a symlink: the same lock.
    fs::create_symlink("results.json", f.dir / "alias.json");
    CHECK_FALSE(OutputLock::Acquire(f / "alias.json").ok());
  }
  CHECK(f.Names() == std::vector<std::string>{"alias.json"});  // the lock file is removed on release
  auto again = OutputLock::Acquire(out);
  CHECK(again.ok());
  // A lock file left behind (a SIGKILLed holder) is not a lock.
  Put(f / ".left.json.lock", "99999\n");
  CHECK(OutputLock::Acquire(f / "left.json").ok());
  // A name too long for ".<name>.lock": a hashed name, still one lock per output.
  const std::string long_out = f / (std::string(250, 'r') + ".json");
  auto long_lock = OutputLock::Acquire(long_out);
  REQUIRE(long_lock.ok());
  CHECK(fs::path((*long_lock)->lock_path()).filename().string().size() <= 255);
  CHECK_FALSE(OutputLock::Acquire(long_out).ok());
}
