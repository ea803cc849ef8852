// Status and StatusOr<T>: errors are values (STYLE.md lesson 1).
//
// The codec never throws across its API. Every fallible function returns a
// [[nodiscard]] Status or StatusOr<T>; callers propagate with
// RETURN_IF_ERROR / ASSIGN_OR_RETURN. The message names what was wrong and
// where (file, frame, line, key, byte offset), because it is what the user
// reads on the command line.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace famc {

// A small, closed set of error kinds. The CLI maps every non-OK code to exit
// status 2 (bad input); kInternal is for broken invariants.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // bad option, unknown key or coder name, bad value
  kCorruptStream,       // a famc bitstream or an input file is malformed
  kUnsupportedVersion,  // a stream written by a format version we do not read
  kIoError,             // open/read/write/rename failed
  kUnimplemented,       // a feature that is not finished says so
  kInternal,            // an invariant of our own code failed
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "corrupt stream: chunk 3 (residual): CRC mismatch".
  std::string ToString() const;

  // Returns a copy whose message is "<prefix>: <message>", for adding the
  // outer context (usually the file name) as an error travels up.
  Status WithPrefix(const std::string& prefix) const;

  // Explicitly ignores a status (for best-effort cleanup paths).
  void IgnoreError() const {}

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgumentError(std::string m) { return Status(StatusCode::kInvalidArgument, std::move(m)); }
inline Status CorruptStreamError(std::string m) { return Status(StatusCode::kCorruptStream, std::move(m)); }
inline Status UnsupportedVersionError(std::string m) { return Status(StatusCode::kUnsupportedVersion, std::move(m)); }
inline Status IoError(std::string m) { return Status(StatusCode::kIoError, std::move(m)); }
inline Status UnimplementedError(std::string m) { return Status(StatusCode::kUnimplemented, std::move(m)); }
inline Status InternalError(std::string m) { return Status(StatusCode::kInternal, std::move(m)); }

// Either a value of type T or a non-OK Status.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(const Status& status) : status_(status) {  // NOLINT: implicit
    assert(!status_.ok() && "StatusOr built from an OK Status without a value");
    if (status_.ok()) status_ = InternalError("StatusOr: OK status without value");
  }
  StatusOr(Status&& status) : status_(std::move(status)) {  // NOLINT: implicit
    assert(!status_.ok() && "StatusOr built from an OK Status without a value");
    if (status_.ok()) status_ = InternalError("StatusOr: OK status without value");
  }
  StatusOr(const T& value) : value_(value) {}        // NOLINT: implicit
  StatusOr(T&& value) : value_(std::move(value)) {}  // NOLINT: implicit

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  // Precondition: ok().
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T& value() & {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }

  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace famc

#define FAMC_STATUS_CONCAT_INNER_(a, b) a##b
#define FAMC_STATUS_CONCAT_(a, b) FAMC_STATUS_CONCAT_INNER_(a, b)

// Returns from the enclosing function when `expr` (a Status) is not OK.
#define RETURN_IF_ERROR(expr)                            \
  do {                                                   \
    ::famc::Status famc_status_tmp_ = (expr);            \
    if (!famc_status_tmp_.ok()) return famc_status_tmp_; \
  } while (0)

// ASSIGN_OR_RETURN(lhs, expr): evaluates `expr` (a StatusOr<T>); on error
// returns its Status, else moves the value into `lhs` (which may declare a
// variable: ASSIGN_OR_RETURN(auto anim, ReadAnimation(path))).
#define ASSIGN_OR_RETURN(lhs, expr) ASSIGN_OR_RETURN_IMPL_(FAMC_STATUS_CONCAT_(famc_statusor_, __LINE__), lhs, expr)
#define ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                           \
  if (!tmp.ok()) return tmp.status();          \
  lhs = std::move(tmp).value()
