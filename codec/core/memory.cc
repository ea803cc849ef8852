#include "codec/core/memory.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace famc {

void ReleasePages(void* begin, size_t bytes) {
#if defined(__linux__)
  const long page_size = ::sysconf(_SC_PAGESIZE);
  if (page_size <= 0 || bytes == 0) return;
  const uintptr_t page = static_cast<uintptr_t>(page_size);
  const uintptr_t start = reinterpret_cast<uintptr_t>(begin);
  const uintptr_t first = (start + page - 1) / page * page;  // the first whole page
  const uintptr_t end = (start + bytes) / page * page;       // past the last one
  // Advice: if the kernel declines, the pages just stay resident.
  if (end > first) (void)::madvise(reinterpret_cast<void*>(first), end - first, MADV_DONTNEED);
#else
  (void)begin;
  (void)bytes;
#endif
}

void ReturnFreedHeap() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  ::malloc_trim(0);
#endif
}

}  // namespace famc
