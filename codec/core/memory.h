// Handing memory that is no longer needed back to the system, for the
// stages whose peak is the encoder's on a large animation (docs/scaling.md,
// "Memory").
#pragma once

#include <cstddef>

namespace famc {

// Returns the whole pages inside [begin, begin + bytes) to the system while
// the memory stays allocated (Linux: madvise MADV_DONTNEED; they read as
// zeros if touched again). Elsewhere it does nothing: the memory then just
// stays resident. For memory the caller owns and will not read again.
void ReleasePages(void* begin, size_t bytes);

// Returns the free pages of the C heap to the system (glibc: malloc_trim).
// Blocks below the mmap threshold come from the heap, and once freed they
// stay resident wherever a live block above them keeps the heap from
// shrinking; the next allocations fault in what they touch. Process-wide
// and a walk over the heap's free blocks: for the few points where a stage
// has just freed a lot. Does nothing elsewhere and under a sanitizer (its
// allocator is not glibc's).
void ReturnFreedHeap();

}  // namespace famc
