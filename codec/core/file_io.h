// Whole-file reads, atomic writes and the output lock (docs/hostile_input.md,
// "Output files").
//
// Every output file of famcbench is written through AtomicFileWriter: the
// bytes go to a temporary file beside the target, flushed to disk (fsync)
// and renamed over the target only on Commit(). A failed run therefore
// leaves no partial file and never replaces a user's file with garbage; an
// uncommitted writer removes its temporary file when destroyed. Every write,
// fsync, close and rename is checked; errors name the target as given.
//
// Policies shared by every writer:
//  - Temporary names are short (".<name prefix>.<8 hex>.tmp", at most
//    NAME_MAX bytes whatever the target's length) and created with O_EXCL,
//    so two processes never share one.
//  - A symlink given as the target is written through: the link is resolved
//    (also a dangling one, whose target is then created, as `>` in a shell
//    does) and the temporary is renamed over the link's final target, in
//    that target's folder; the link itself stays. A folder as the target is
//    an error saying so.
//  - A replaced file keeps its permission bits (owner and hard links do not
//    carry over: other hard links keep the old content).
//
// Several files replaced together (an OBJ sequence) go through
// AtomicFileGroup: every temporary is written first; then each old file is
// kept under a backup name until all new files are in place, and put back if
// any rename fails, so after a failure every old file is intact.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// Reads a whole file. Errors name the file.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path);

// Reads a file front to back in pieces, for a reader that converts as it
// goes rather than holding the file's bytes beside what it makes of them.
// Errors name the file; a file that ends before size() bytes (it changed
// while read) is an error saying so.
class SequentialFile {
 public:
  static StatusOr<SequentialFile> Open(const std::string& path);
  SequentialFile(SequentialFile&& other) noexcept;
  SequentialFile& operator=(SequentialFile&&) = delete;
  SequentialFile(const SequentialFile&) = delete;
  ~SequentialFile();

  uint64_t size() const { return size_; }  // at Open
  // The next out.size() bytes.
  Status Read(std::span<uint8_t> out);

 private:
  SequentialFile(std::string path, std::FILE* file, uint64_t size) : path_(std::move(path)), file_(file), size_(size) {}
  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t size_ = 0;
  uint64_t read_ = 0;
};

// The path that writing to `path` changes: `path` itself, or, when it is a
// symlink, the end of its chain of links (relative link text is taken from
// the link's folder; a dangling link resolves to the missing file). Only the
// last component is resolved here: links in the folders are the kernel's.
// Errors: a loop of more than 40 links, an unreadable link.
StatusOr<std::string> ResolveOutputPath(const std::string& path);

// Checks, before any work, that `path` can be an output file: it is not a
// folder (also through a link) and its folder exists. Errors name `path`
// (and the link's target when they differ).
Status CheckOutputPath(const std::string& path);

class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string target_path);
  ~AtomicFileWriter();  // closes and removes the temporary file unless committed
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  // Resolves the target (ResolveOutputPath), refuses a folder, and creates
  // the temporary file in the resolved target's folder.
  Status Open();
  Status Write(std::span<const uint8_t> bytes);
  Status Write(const std::string& text);
  // Flushes the temporary file to disk (fsync) and closes it; Commit() calls
  // it when the caller did not.
  Status Close();
  // Renames the closed temporary file over the resolved target.
  Status Commit();

  const std::string& target_path() const { return target_; }
  const std::string& resolved_path() const { return resolved_; }  // set by Open()
  const std::string& temp_path() const { return temp_; }          // set by Open()

 private:
  friend class AtomicFileGroup;
  std::string target_;
  std::string resolved_;
  std::string temp_;
  int fd_ = -1;
  bool closed_ = false;     // Close() succeeded: the temporary is complete on disk
  bool committed_ = false;  // the temporary is the target now (or was removed)
};

// Files created or replaced together, and files removed with them: all of it
// happens, or (on any failure of Commit) none of it. What is not atomic is
// only a SIGKILL or a power loss in the middle of Commit's renames (a few
// microseconds per file): then some targets are new, and the old content of
// the others is in their ".<name>.<hex>.old" backups.
class AtomicFileGroup {
 public:
  AtomicFileGroup() = default;
  AtomicFileGroup(const AtomicFileGroup&) = delete;
  AtomicFileGroup& operator=(const AtomicFileGroup&) = delete;

  // A writer for `target_path`, owned by the group (the reference stays
  // valid). The caller Open()s, Write()s and Close()s it; different writers
  // may be used from different threads, Add may not.
  AtomicFileWriter& Add(std::string target_path);
  // An existing file (or symlink, removed itself) to remove on Commit.
  void Remove(std::string path);
  // Every writer must be closed. Renames each temporary over its target (an
  // old target is kept as a backup until all are in place), then removes the
  // Remove() files; on a failure puts every old file back and removes every
  // temporary. Errors name the file that failed.
  Status Commit();

 private:
  std::vector<std::unique_ptr<AtomicFileWriter>> writers_;
  std::vector<std::string> removals_;
};

// Convenience: atomically writes `bytes` to `path`.
Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
Status WriteFileAtomic(const std::string& path, const std::string& text);

// An exclusive lock on an output file for as long as the object lives, so two
// processes never write the same output (issue 19: two sweeps into one
// results file). The lock is flock(2) on a sidecar ".<name>.lock" beside the
// resolved output (a hash replaces the tail of a name too long for NAME_MAX);
// the kernel releases it when the process ends, also by SIGKILL, so a lock
// file left behind is never a stale lock. The holder's pid is written into
// the lock file for the message of the process that is refused; the file is
// removed on release.
class OutputLock {
 public:
  // Takes the lock without waiting. Held by another process: an error naming
  // `output_path`, the holder's pid and the lock file.
  static StatusOr<std::unique_ptr<OutputLock>> Acquire(const std::string& output_path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& lock_path() const { return lock_path_; }

 private:
  OutputLock(std::string lock_path, int fd) : lock_path_(std::move(lock_path)), fd_(fd) {}
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace famc
