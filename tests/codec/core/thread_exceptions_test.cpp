// CatchExceptions (codec/core/thread_exceptions.h): whatever a worker throws
// becomes a Status on its own thread, inside an OpenMP region and in a
// std::thread, so nothing reaches std::terminate.
#include "codec/core/thread_exceptions.h"

#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

Status Work(int i) {
  if (i % 3 == 1) throw std::runtime_error("bad item " + std::to_string(i));
  if (i % 3 == 2) throw std::bad_alloc();
  return Status::Ok();
}

}  // namespace

TEST_CASE("thread exceptions: each kind becomes a kInternal status naming the context", "[core]") {
  CHECK(CatchExceptions("x", [] { return Work(0); }).ok());
  const Status runtime = CatchExceptions("frame 7", [] { return Work(1); });
  CHECK(runtime.code() == StatusCode::kInternal);
  CHECK(runtime.message() == "frame 7: unexpected exception: bad item 1");
  CHECK(CatchExceptions("", [] { return Work(2); }).message() == "out of memory (std::bad_alloc)");
  const StatusOr<int> other = CatchExceptions("f", []() -> StatusOr<int> { throw 42; });
  CHECK(other.status().message() == "f: unexpected exception of a type that is not std::exception");
  const StatusOr<int> value = CatchExceptions("f", []() -> StatusOr<int> { return 3; });
  CHECK(*value == 3);
}

TEST_CASE("thread exceptions: throws inside an OpenMP region and a std::thread are kept as statuses", "[core]") {
  const int n = 64;
  std::vector<Status> status(n);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) status[i] = CatchExceptions("item " + std::to_string(i), [&] { return Work(i); });
  for (int i = 0; i < n; ++i) CHECK(status[i].ok() == (i % 3 == 0));
  CHECK(status[4].message() == "item 4: unexpected exception: bad item 4");
  CHECK(status[5].message() == "item 5: out of memory (std::bad_alloc)");

  Status from_thread;
  std::thread t([&] { from_thread = CatchExceptions("worker", [] { return Work(1); }); });
  t.join();
  CHECK(from_thread.message() == "worker: unexpected exception: bad item 1");
}
