// What the arithmetic encoder and decoder must agree on (DESIGN.md §6,
// STYLE.md lesson 2): the range-coder constants and the adaptive probability
// model of a context.
//
// The coder is a 32-bit binary range coder of the CABAC family:
//   - state: `range` (32 bits, kept in [2^24, 2^32) by byte-wise
//     renormalization) and `low` (encoder) / `code` (decoder);
//   - a context-coded bin with P(bin = 1) = P / 2^15 splits the range at
//     bound = (range * P) >> 15 (64-bit product: (range >> 15) * P would lose
//     ~1e-4 bit/bin on saturated contexts); 1 -> [0, bound), 0 -> [bound, range);
//   - a bypass bin halves the range (range >>= 1); a 1 takes the upper half;
//   - carries propagate into the bytes already written.
//
// Probability model (one ContextModel per context): two estimators of
// P(bin = 1) in 15-bit fixed point, adapting at two speeds, mixed by
// averaging (the two-rate scheme of VVC/H.266 CABAC):
//   fast <- fast + ((2^15 - fast) >> 4)  after a 1,  fast - (fast >> 4)  after a 0
//   slow <- slow + ((2^15 - slow) >> 7)  after a 1,  slow - (slow >> 7)  after a 0
//   P     = (fast + slow) >> 1           (used for the next bin of this context)
// The fast estimator (window ~16 bins) follows changes, the slow one (~128
// bins) gives precision on stationary sources. Both stay inside [1, 2^15 - 1]
// whatever the bins, so neither sub-interval can become empty: with
// range >= 2^24, bound >= 2^9 and range - bound >= 2^9. The model saturates
// at P(MPS) = 32697/32768 = 0.9978 (0.0031 bit per bin at best).
//
// Ideal code length of this model (what the tests compare the coder with):
// sum over coded bins of -log2(P/2^15) for a 1 and -log2(1 - P/2^15) for a 0,
// plus one bit per bypass bin.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace famc {

// Probability precision: P(bin = 1) = P / 2^kProbBits.
inline constexpr int kProbBits = 15;
inline constexpr uint32_t kProbOne = 1u << kProbBits;
inline constexpr uint32_t kProbHalf = kProbOne / 2;
// Adaptation shifts of the two estimators (window ~2^shift bins).
inline constexpr int kFastRateShift = 4;
inline constexpr int kSlowRateShift = 7;
// Renormalization threshold: range is kept >= 2^24, one byte moves per shift.
inline constexpr uint32_t kRangeTop = 1u << 24;
// The decoder reads 4 bytes ahead of the encoder's output position. The
// encoder's flush writes exactly 1 byte of those 4, so after its last bin the
// decoder of a correct non-empty stream has read exactly 3 virtual
// (past-the-end, zero) bytes, and of the empty stream (no bin coded) 4
// (DESIGN.md §6 "termination").
inline constexpr size_t kDecoderLookaheadBytes = 4;

// The adaptive probability of one context. 4 bytes, trivially copyable.
class ContextModel {
 public:
  // P(bin = 1) = 1/2.
  constexpr ContextModel() = default;
  // P(bin = 1) = p1 / 2^15, clamped to [1, 2^15 - 1].
  explicit constexpr ContextModel(uint32_t p1) : fast_(Clamp(p1)), slow_(Clamp(p1)) {}

  // The model probability of a 1 for the next bin, in units of 2^-15;
  // always in [1, 2^15 - 1].
  uint32_t p1() const { return (uint32_t{fast_} + slow_) >> 1; }

  // The two-rate shift update (see the file comment).
  void Update(bool bin) {
    const uint32_t f = fast_, s = slow_;
    fast_ = static_cast<uint16_t>(bin ? f + ((kProbOne - f) >> kFastRateShift) : f - (f >> kFastRateShift));
    slow_ = static_cast<uint16_t>(bin ? s + ((kProbOne - s) >> kSlowRateShift) : s - (s >> kSlowRateShift));
  }

  friend bool operator==(const ContextModel&, const ContextModel&) = default;

 private:
  static constexpr uint16_t Clamp(uint32_t p) {
    return static_cast<uint16_t>(std::clamp<uint32_t>(p, 1, kProbOne - 1));
  }
  uint16_t fast_ = kProbHalf;
  uint16_t slow_ = kProbHalf;
};

// A run-time sized array of contexts, indexed by the coder that owns it
// (e.g. index = (level * 3 + coordinate) * per_stream + i). Encoder and
// decoder build the same set with the same initial probability.
class ContextSet {
 public:
  ContextSet() = default;
  explicit ContextSet(size_t count, uint32_t p1 = kProbHalf) : models_(count, ContextModel(p1)) {}

  ContextModel& operator[](size_t i) {
    assert(i < models_.size());
    return models_[i];
  }
  const ContextModel& operator[](size_t i) const {
    assert(i < models_.size());
    return models_[i];
  }
  size_t size() const { return models_.size(); }
  // `count` contexts from `first` (precondition: first + count <= size()).
  std::span<ContextModel> subset(size_t first, size_t count) {
    assert(first + count <= models_.size());
    return std::span<ContextModel>(models_).subspan(first, count);
  }
  // Back to the initial probability p1 for every context.
  void Reset(uint32_t p1 = kProbHalf) { std::fill(models_.begin(), models_.end(), ContextModel(p1)); }

 private:
  std::vector<ContextModel> models_;
};

}  // namespace famc
