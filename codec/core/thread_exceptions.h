// Exceptions never leave a thread (STYLE.md lesson 1: errors are values).
//
// An exception that escapes a std::thread's function, or the structured
// block of an OpenMP region, calls std::terminate: the process aborts and a
// sweep loses its output. The codec does not throw, but the standard
// library does (std::bad_alloc when an input needs more memory than there
// is, std::length_error), and so may a coder added later. Work that a
// thread runs on user input therefore goes through CatchExceptions, which
// turns whatever it throws into a Status on the same thread; the caller
// then fails the point, or the frame, like any other error.
// Where this is used: docs/hostile_input.md ("Worker threads").
#pragma once

#include <string>
#include <type_traits>

#include "codec/core/status.h"

namespace famc {

// Precondition: called inside a catch block. The exception being handled as
// a kInternal Status, "<context>: out of memory (std::bad_alloc)" or
// "<context>: unexpected exception: <what()>" (no "<context>: " when
// `context` is empty).
Status StatusFromCurrentException(const std::string& context);

// f(), which returns Status or StatusOr<T>; an exception it throws is
// returned as StatusFromCurrentException(context).
template <class F>
auto CatchExceptions(const std::string& context, F&& f) -> std::invoke_result_t<F> {
  try {
    return f();
  } catch (...) {
    return StatusFromCurrentException(context);
  }
}

}  // namespace famc
