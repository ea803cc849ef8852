// Whole-file reads and atomic writes.
//
// Every output file of famcbench is written through AtomicFileWriter: the
// bytes go to a temporary file beside the target, which is renamed over the
// target only on Commit(). A failed run therefore leaves no partial file and
// never replaces a user's file with garbage; an uncommitted writer removes its
// temporary file when destroyed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

// Reads a whole file. Errors name the file.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path);

class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string target_path);
  ~AtomicFileWriter();  // removes the temporary file unless committed
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  // Opens the temporary file (same folder as the target).
  Status Open();
  Status Write(std::span<const uint8_t> bytes);
  Status Write(const std::string& text);
  // Flushes, closes and renames the temporary file over the target.
  Status Commit();

  const std::string& target_path() const { return target_; }
  const std::string& temp_path() const { return temp_; }

 private:
  std::string target_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Convenience: atomically writes `bytes` to `path`.
Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
Status WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace famc
