#include "codec/segmentation/transpose.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace famc {

void TransposeVectorsInPlace(double* data, int64_t rows, int64_t cols) {
  const int64_t n = rows * cols;
  if (rows <= 1 || cols <= 1) return;  // a single row or column: the same layout
  // Element i = r * cols + c goes to c * rows + r.
  auto destination = [rows, cols](int64_t i) { return (i % cols) * rows + i / cols; };
  std::vector<uint64_t> moved(static_cast<size_t>((n + 63) / 64), 0);
  auto is_moved = [&moved](int64_t i) { return (moved[static_cast<size_t>(i >> 6)] >> (i & 63)) & 1; };
  auto mark = [&moved](int64_t i) { moved[static_cast<size_t>(i >> 6)] |= uint64_t{1} << (i & 63); };
  for (int64_t start = 0; start < n; ++start) {
    if (is_moved(start)) continue;
    // The element at `start` goes to its destination, the one found there to
    // its own, and so on around the cycle back to `start`.
    double carry[3];
    std::memcpy(carry, data + 3 * start, sizeof(carry));
    int64_t i = start;
    do {
      const int64_t j = destination(i);
      double* slot = data + 3 * j;
      for (int k = 0; k < 3; ++k) std::swap(carry[k], slot[k]);
      mark(j);
      i = j;
    } while (i != start);
  }
}

}  // namespace famc
