#include "codec/core/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace famc {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

}  // namespace

StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return IoError(path + ": is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return IoError(path + ": cannot open: " + ErrnoText());
  std::vector<uint8_t> bytes;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.reserve(static_cast<size_t>(size));
    std::fseek(f, 0, SEEK_SET);
  }
  uint8_t buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return IoError(path + ": read failed");
  return bytes;
}

AtomicFileWriter::AtomicFileWriter(std::string target_path) : target_(std::move(target_path)) {
  // Hidden temporary beside the target so the rename stays on one filesystem.
  const std::filesystem::path p(target_);
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string&&.
  std::string name = ".";
  name += p.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  temp_ = (p.parent_path() / name).string();
}

AtomicFileWriter::~AtomicFileWriter() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
}

Status AtomicFileWriter::Open() {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) return IoError(target_ + ": cannot create temporary file " + temp_ + ": " + ErrnoText());
  return Status::Ok();
}

Status AtomicFileWriter::Write(std::span<const uint8_t> bytes) {
  if (!file_) return InternalError(target_ + ": write before Open()");
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    return IoError(target_ + ": write failed: " + ErrnoText());
  return Status::Ok();
}

Status AtomicFileWriter::Write(const std::string& text) {
  return Write(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status AtomicFileWriter::Commit() {
  if (!file_) return InternalError(target_ + ": commit before Open()");
  const bool flush_failed = std::fflush(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (flush_failed || close_failed) return IoError(target_ + ": write failed: " + ErrnoText());
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    return IoError(target_ + ": cannot rename temporary file: " + ErrnoText());
  committed_ = true;
  return Status::Ok();
}

Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes) {
  AtomicFileWriter w(path);
  RETURN_IF_ERROR(w.Open());
  RETURN_IF_ERROR(w.Write(bytes));
  return w.Commit();
}

Status WriteFileAtomic(const std::string& path, const std::string& text) {
  AtomicFileWriter w(path);
  RETURN_IF_ERROR(w.Open());
  RETURN_IF_ERROR(w.Write(text));
  return w.Commit();
}

}  // namespace famc
