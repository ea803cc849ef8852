#include "codec/core/file_io.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <new>
#include <random>
#include <set>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace famc {
namespace {

namespace fs = std::filesystem;

std::string ErrnoText(int err) { return std::strerror(err); }

// The folder of `path` for openat-style use: "." when it has none.
std::string FolderOf(const std::string& path) {
  const std::string parent = fs::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

// `path` as the user gave it, with the file it resolves to when that differs.
std::string Shown(const std::string& path, const std::string& resolved) {
  return resolved.empty() || resolved == path ? path : path + " (a link to " + resolved + ")";
}

// 8 hex digits, different in every call of every thread and process: a
// splitmix64 of a per-process random seed plus a counter.
std::string RandomHex8() {
  static const uint64_t seed = [] {
    std::random_device rd;
    return (static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(::getpid()) ^
           static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  }();
  static std::atomic<uint64_t> counter{0};
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (counter.fetch_add(1) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  char buf[9];
  std::snprintf(buf, sizeof(buf), "%08x", static_cast<unsigned>(z));
  return buf;
}

size_t NameMax(const std::string& folder) {
  const long n = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<size_t>(n) : NAME_MAX;
}

// The first bytes of `name`, at most `max` of them, not cutting a UTF-8
// character in two.
std::string Prefix(const std::string& name, size_t max) {
  if (name.size() <= max) return name;
  size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(name[n]) & 0xC0) == 0x80) --n;
  return name.substr(0, n);
}

// ".<name prefix>.<8 hex>.<kind>" beside `path`, at most NAME_MAX bytes: the
// prefix says whose file a leftover is, the hex makes it unique.
std::string SiblingName(const std::string& path, const std::string& kind) {
  const std::string folder = FolderOf(path);
  const size_t fixed = 1 + 1 + 8 + 1 + kind.size();
  const size_t name_max = NameMax(folder);
  const std::string prefix = Prefix(fs::path(path).filename().string(), name_max > fixed ? name_max - fixed : 0);
  std::string name(1, '.');
  name += prefix;
  name += '.';
  name += RandomHex8();
  name += '.';
  name += kind;
  return (fs::path(path).parent_path() / name).string();
}

// fsync of a folder, so the renames in it survive a power loss. Best effort:
// some file systems refuse fsync on a folder.
void SyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool NoHardLinks(int err) {
  return err == EPERM || err == ENOTSUP || err == EOPNOTSUPP || err == EXDEV || err == EMLINK || err == ENOSYS;
}

// Keeps the old content of `path` under a new backup name: a hard link, so
// `path` never disappears; where the file system has no hard links, a rename.
Status MakeBackup(const std::string& path, std::string* backup) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string b = SiblingName(path, "old");
    if (::link(path.c_str(), b.c_str()) == 0) {
      *backup = b;
      return Status::Ok();
    }
    const int err = errno;
    if (err == EEXIST) continue;
    if (!NoHardLinks(err)) return IoError(path + ": cannot keep a backup of the old file: " + ErrnoText(err));
    struct stat st;
    if (::lstat(b.c_str(), &st) == 0) continue;  // rename would replace it
    if (::rename(path.c_str(), b.c_str()) != 0)
      return IoError(path + ": cannot keep a backup of the old file: " + ErrnoText(errno));
    *backup = b;
    return Status::Ok();
  }
  return IoError(path + ": cannot find a free backup name");
}

// "<name>.lock" beside `resolved`, hidden; a name too long for NAME_MAX keeps
// its first bytes and ends in the FNV-1a hash of the whole name, so every
// process computes the same lock for the same output.
std::string LockPathFor(const std::string& resolved) {
  const std::string name = fs::path(resolved).filename().string();
  const size_t name_max = NameMax(FolderOf(resolved));
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string lock(1, '.');
  if (name.size() + 6 <= name_max) {
    lock += name;
  } else {
    uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ull;
    char hex[18];
    std::snprintf(hex, sizeof(hex), "~%016llx", static_cast<unsigned long long>(h));
    const size_t fixed = 1 + 17 + 5;
    lock += Prefix(name, name_max > fixed ? name_max - fixed : 0);
    lock += hex;
  }
  lock += ".lock";
  return (fs::path(resolved).parent_path() / lock).string();
}

}  // namespace

StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return IoError(path + ": is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return IoError(path + ": cannot open: " + ErrnoText(errno));
  std::vector<uint8_t> bytes;
  long size = -1;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    size = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
  }
  // A file larger than the memory can give (a huge or sparse file) is bad
  // input for every reader, not an internal error.
  try {
    if (size > 0) bytes.reserve(static_cast<size_t>(size));
    uint8_t buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  } catch (const std::bad_alloc&) {
    std::fclose(f);
    return InvalidArgumentError(path + ": " + (size > 0 ? std::to_string(size) + " bytes" : std::string("the file")) +
                                ": too large to read into memory");
  }
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return IoError(path + ": read failed");
  return bytes;
}

StatusOr<SequentialFile> SequentialFile::Open(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return IoError(path + ": is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return IoError(path + ": cannot open: " + ErrnoText(errno));
  long size = -1;
  if (std::fseek(f, 0, SEEK_END) == 0) size = std::ftell(f);
  if (size < 0 || std::fseek(f, 0, SEEK_SET) != 0) {
    std::fclose(f);
    return IoError(path + ": cannot find the file's size (not a regular file?)");
  }
  return SequentialFile(path, f, static_cast<uint64_t>(size));
}

SequentialFile::SequentialFile(SequentialFile&& other) noexcept
    : path_(std::move(other.path_)), file_(other.file_), size_(other.size_), read_(other.read_) {
  other.file_ = nullptr;
}

SequentialFile::~SequentialFile() {
  if (file_ != nullptr) std::fclose(file_);
}

Status SequentialFile::Read(std::span<uint8_t> out) {
  const size_t n = out.empty() ? 0 : std::fread(out.data(), 1, out.size(), file_);
  if (n != out.size()) {
    if (std::ferror(file_)) return IoError(path_ + ": read failed at byte " + std::to_string(read_ + n));
    return IoError(path_ + ": the file ends at byte " + std::to_string(read_ + n) + ", not at the " +
                   std::to_string(size_) + " it had when opened (it changed while read)");
  }
  read_ += n;
  return Status::Ok();
}

StatusOr<std::string> ResolveOutputPath(const std::string& path) {
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops == 40) return IoError(path + ": more than 40 symbolic links to follow (a loop?)");
    std::error_code ec;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return IoError(p + ": cannot read the symbolic link: " + ec.message());
    p = target.is_absolute() ? target.string() : (fs::path(p).parent_path() / target).string();
  }
}

Status CheckOutputPath(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string resolved, ResolveOutputPath(path));
  std::error_code ec;
  if (fs::is_directory(resolved, ec))
    return InvalidArgumentError(Shown(path, resolved) + ": is a folder; the output must be a file");
  const std::string folder = fs::path(resolved).parent_path().string();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    return IoError(Shown(path, resolved) + ": folder " + folder + " does not exist");
  return Status::Ok();
}

AtomicFileWriter::AtomicFileWriter(std::string target_path) : target_(std::move(target_path)) {}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

Status AtomicFileWriter::Open() {
  if (fd_ >= 0 || !temp_.empty()) return InternalError(target_ + ": Open() called twice");
  ASSIGN_OR_RETURN(resolved_, ResolveOutputPath(target_));
  struct stat st;
  const bool exists = ::stat(resolved_.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    return InvalidArgumentError(Shown(target_, resolved_) + ": is a folder; the output must be a file");
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    const std::string temp = SiblingName(resolved_, "tmp");
    // 0666 and the umask, as for any new file; O_EXCL: never someone else's file.
    fd_ = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      temp_ = temp;
    } else if (errno != EEXIST) {
      return IoError(Shown(target_, resolved_) + ": cannot create a temporary file in folder " + FolderOf(resolved_) +
                     ": " + ErrnoText(errno));
    }
  }
  if (fd_ < 0) return IoError(target_ + ": cannot find a free temporary file name");
  // A replaced file keeps its permissions; best effort (some file systems
  // have none), the content matters more.
  if (exists && S_ISREG(st.st_mode)) (void)::fchmod(fd_, st.st_mode & 07777);
  return Status::Ok();
}

Status AtomicFileWriter::Write(std::span<const uint8_t> bytes) {
  if (fd_ < 0) return InternalError(target_ + ": write before Open() or after Close()");
  const uint8_t* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return IoError(target_ + ": write failed: " + ErrnoText(errno));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  return Status::Ok();
}

Status AtomicFileWriter::Write(const std::string& text) {
  return Write(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status AtomicFileWriter::Close() {
  if (closed_) return Status::Ok();
  if (fd_ < 0) return InternalError(target_ + ": Close() before Open()");
  const int fd = fd_;
  fd_ = -1;
  // Some file systems (NFS, delayed allocation) report a full disk only here.
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return IoError(target_ + ": write failed (fsync): " + ErrnoText(err));
  }
  if (::close(fd) != 0) return IoError(target_ + ": write failed (close): " + ErrnoText(errno));
  closed_ = true;
  return Status::Ok();
}

Status AtomicFileWriter::Commit() {
  RETURN_IF_ERROR(Close());
  if (::rename(temp_.c_str(), resolved_.c_str()) != 0)
    return IoError(Shown(target_, resolved_) + ": cannot rename the temporary file " + temp_ +
                   " over it: " + ErrnoText(errno));
  committed_ = true;
  SyncFolder(FolderOf(resolved_));
  return Status::Ok();
}

AtomicFileWriter& AtomicFileGroup::Add(std::string target_path) {
  writers_.push_back(std::make_unique<AtomicFileWriter>(std::move(target_path)));
  return *writers_.back();
}

void AtomicFileGroup::Remove(std::string path) { removals_.push_back(std::move(path)); }

Status AtomicFileGroup::Commit() {
  for (const auto& w : writers_)
    if (!w->closed_) return InternalError(w->target_ + ": AtomicFileGroup::Commit with a writer not closed");
  // What was done, in order, and how to undo it.
  struct Done {
    std::string path;
    std::string backup;  // "" = `path` did not exist before
  };
  std::vector<Done> done;
  auto undo = [&](Status failure) {
    std::string notes;
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      const bool ok = it->backup.empty() ? ::unlink(it->path.c_str()) == 0 || errno == ENOENT
                                         : ::rename(it->backup.c_str(), it->path.c_str()) == 0;
      if (!ok)
        notes += "; could not put back " + it->path +
                 (it->backup.empty() ? "" : " (its old content is in " + it->backup + ")");
    }
    return notes.empty() ? failure : Status(failure.code(), failure.message() + notes);
  };
  for (const auto& w : writers_) {
    const std::string& path = w->resolved_;
    const std::string shown = Shown(w->target_, path);
    struct stat st;
    std::string backup;
    if (::lstat(path.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) return undo(InvalidArgumentError(shown + ": is a folder; the output must be a file"));
      if (Status s = MakeBackup(path, &backup); !s.ok()) return undo(s);
      done.push_back({path, backup});
    }
    if (::rename(w->temp_.c_str(), path.c_str()) != 0) {
      const Status s =
          IoError(shown + ": cannot rename the temporary file " + w->temp_ + " over it: " + ErrnoText(errno));
      return undo(s);
    }
    w->committed_ = true;
    if (backup.empty()) done.push_back({path, ""});
  }
  for (const std::string& path : removals_) {
    std::string backup;
    for (int attempt = 0; attempt < 100 && backup.empty(); ++attempt) {
      const std::string b = SiblingName(path, "old");
      struct stat st;
      if (::lstat(b.c_str(), &st) == 0) continue;
      if (::rename(path.c_str(), b.c_str()) == 0) {
        backup = b;
      } else if (errno == ENOENT) {
        break;  // already gone
      } else {
        return undo(IoError(path + ": cannot remove: " + ErrnoText(errno)));
      }
    }
    if (!backup.empty()) done.push_back({path, backup});
  }
  // Everything is in place: the backups go (best effort: a leftover is a
  // hidden file, never a wrong frame).
  std::set<std::string> folders;
  for (const Done& d : done) {
    if (!d.backup.empty()) ::unlink(d.backup.c_str());
    folders.insert(FolderOf(d.path));
  }
  for (const std::string& f : folders) SyncFolder(f);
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

StatusOr<std::unique_ptr<OutputLock>> OutputLock::Acquire(const std::string& output_path) {
  ASSIGN_OR_RETURN(const std::string resolved, ResolveOutputPath(output_path));
  const std::string lock = LockPathFor(resolved);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return IoError(output_path + ": cannot create the lock file " + lock + ": " + ErrnoText(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EINTR) {
        ::close(fd);
        continue;
      }
      if (err != EWOULDBLOCK) {
        ::close(fd);
        return IoError(output_path + ": cannot lock " + lock + ": " + ErrnoText(err));
      }
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
      ::close(fd);
      const long pid = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
      return IoError(output_path + ": another process" + (pid > 0 ? " (pid " + std::to_string(pid) + ")" : "") +
                     " is writing it (lock file " + lock + "); wait until it ends, or write another file");
    }
    // The holder before us may have removed the file between our open and
    // our flock: then this lock is on a name nobody else sees; take it again.
    struct stat held, now;
    if (::fstat(fd, &held) != 0 || ::stat(lock.c_str(), &now) != 0 || held.st_ino != now.st_ino ||
        held.st_dev != now.st_dev) {
      ::close(fd);
      continue;
    }
    // Only for the message of a refused process; a full disk must not stop us.
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
    return std::unique_ptr<OutputLock>(new OutputLock(lock, fd));
  }
  return IoError(output_path + ": cannot lock " + lock + ": it keeps being replaced");
}

OutputLock::~OutputLock() {
  // Removed while still held, so the next process never locks a name that is
  // about to disappear (it checks the inode after locking).
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

}  // namespace famc
