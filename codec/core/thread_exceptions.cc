#include "codec/core/thread_exceptions.h"

#include <exception>
#include <new>

namespace famc {

Status StatusFromCurrentException(const std::string& context) {
  std::string what;
  try {
    throw;
  } catch (const std::bad_alloc&) {
    what = "out of memory (std::bad_alloc)";
  } catch (const std::exception& e) {
    what = std::string("unexpected exception: ") + e.what();
  } catch (...) {
    what = "unexpected exception of a type that is not std::exception";
  }
  return InternalError(context.empty() ? what : context + ": " + what);
}

}  // namespace famc
