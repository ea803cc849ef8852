#include "codec/segmentation/transpose.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace famc {
namespace {

// i / d and i % d for 0 <= i < 2^52 without a division instruction (the
// cycles below compute one per element): the quotient from the double
// reciprocal, off by at most one, then corrected.
struct Divider {
  explicit Divider(int64_t d) : d(d), inverse(1.0 / static_cast<double>(d)) {}
  void Split(int64_t i, int64_t* q, int64_t* r) const {
    int64_t quotient = static_cast<int64_t>(static_cast<double>(i) * inverse);
    int64_t rest = i - quotient * d;
    while (rest < 0) --quotient, rest += d;
    while (rest >= d) ++quotient, rest -= d;
    *q = quotient;
    *r = rest;
  }
  int64_t d;
  double inverse;
};

}  // namespace

void TransposeVectorsInPlace(double* data, int64_t rows, int64_t cols) {
  const int64_t n = rows * cols;
  if (rows <= 1 || cols <= 1) return;  // a single row or column: the same layout
  // Element i = r * cols + c goes to c * rows + r.
  const Divider by_cols(cols);
  auto destination = [&](int64_t i) {
    int64_t r = 0, c = 0;
    by_cols.Split(i, &r, &c);
    return c * rows + r;
  };
  std::vector<uint64_t> moved(static_cast<size_t>((n + 63) / 64), 0);
  auto is_moved = [&moved](int64_t i) { return (moved[static_cast<size_t>(i >> 6)] >> (i & 63)) & 1; };
  auto mark = [&moved](int64_t i) { moved[static_cast<size_t>(i >> 6)] |= uint64_t{1} << (i & 63); };
  // A cycle visits its elements in an order known in advance (the indices
  // do not depend on the data), each far from the last: the element
  // kAhead steps on is fetched while this one moves, so that many misses
  // are in flight instead of one (a large animation's transposition was
  // bound by one miss per element). The indices wait in a ring.
  constexpr int kAhead = 16;
  int64_t ring[kAhead];
  for (int64_t start = 0; start < n; ++start) {
    if (is_moved(start)) continue;
    // The element at `start` goes to its destination, the one found there to
    // its own, and so on around the cycle back to `start`. The ring runs
    // on past the cycle's end when it is shorter than kAhead: harmless
    // prefetches of elements already moved.
    int64_t ahead = start;
    for (int k = 0; k < kAhead; ++k) {
      ahead = destination(ahead);
      ring[k] = ahead;
      __builtin_prefetch(data + 3 * ahead, 1);
    }
    double carry[3];
    std::memcpy(carry, data + 3 * start, sizeof(carry));
    int64_t i = start;
    int slot_in_ring = 0;
    do {
      const int64_t j = ring[slot_in_ring];  // destination(i)
      ahead = destination(ahead);
      ring[slot_in_ring] = ahead;
      __builtin_prefetch(data + 3 * ahead, 1);
      slot_in_ring = slot_in_ring + 1 == kAhead ? 0 : slot_in_ring + 1;
      double* slot = data + 3 * j;
      for (int k = 0; k < 3; ++k) std::swap(carry[k], slot[k]);
      mark(j);
      i = j;
    } while (i != start);
  }
}

}  // namespace famc
