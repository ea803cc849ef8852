#include "codec/signal/lifting_transform.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace famc {
namespace {

// Columns per thread work item: a group of 64 columns of a 400-frame block
// (2 x 200 KB of int64 scratch) stays in L2 through all levels.
constexpr int kLiftColumnGroup = 64;

// Prediction weights x16 on four consecutive evens (header table).
constexpr int64_t kLeft[4] = {5, 15, -5, 1};
constexpr int64_t kInterior[4] = {-1, 9, 9, -1};
constexpr int64_t kRight[4] = {1, -5, 15, 5};
constexpr int64_t kExtrapolate[4] = {-5, 21, -35, 35};

// Round(a / 2^shift), halves away from zero, exactly (the reference's Round
// of a dyadic value). Branch-free so the loops vectorize.
template <typename T>
inline T RoundShift(T a, int shift) {
  const T sign = a >> (sizeof(T) * 8 - 1);  // 0 or -1
  const T mag = (a ^ sign) - sign;
  const T r = (mag + (T{1} << (shift - 1))) >> shift;
  return (r ^ sign) - sign;
}

// The integer and real versions differ only in how a predict / update value
// is finished. Int32Ops is the fast path of the integer transform, used while
// a level's inputs are below kNarrowLimit in magnitude: then every
// intermediate (at most 96·2^23·1.5 < 2^31 in the inverse) fits in 32 bits.
// Int64Ops takes over for larger values (inputs < 2^31: intermediates < 2^38).
struct Int32Ops {
  using T = int32_t;
  static T Predict(T weighted16) { return RoundShift<T>(weighted16, 4); }
  static T Update(T sum) { return RoundShift<T>(sum, 2); }
};
struct Int64Ops {
  using T = int64_t;
  static T Predict(T weighted16) { return RoundShift<T>(weighted16, 4); }
  static T Update(T sum) { return RoundShift<T>(sum, 2); }
};
struct RealOps {
  using T = double;
  static T Predict(T weighted16) { return weighted16 * 0.0625; }
  static T Update(T sum) { return sum * 0.25; }
};
constexpr int64_t kNarrowLimit = int64_t{1} << 23;

template <typename T>
int64_t MaxAbs(const T* p, size_t count) {
  int64_t m = 0;
  for (size_t i = 0; i < count; ++i) {
    const int64_t v = p[i] < 0 ? -static_cast<int64_t>(p[i]) : static_cast<int64_t>(p[i]);
    m = v > m ? v : m;
  }
  return m;
}

// The lengths L_0 = n, L_1, ... at which a level runs (each >= 7).
std::vector<int> LevelLengths(int n) {
  std::vector<int> lengths;
  for (int len = n; len >= 7; len = (len + 1) / 2) lengths.push_back(len);
  return lengths;
}

// d[k] -/+= P_k for every odd k of one level; s is the level's scratch
// (rows x w, row-major), evens in rows [0, ne), odds in [ne, ne + no).
template <typename Ops, bool kForward>
void PredictRow(typename Ops::T* d, const typename Ops::T* e0, const int64_t* c, int w) {
  using T = typename Ops::T;
  const T c0 = static_cast<T>(c[0]), c1 = static_cast<T>(c[1]), c2 = static_cast<T>(c[2]), c3 = static_cast<T>(c[3]);
  const T* e1 = e0 + w;
  const T* e2 = e1 + w;
  const T* e3 = e2 + w;
  for (int q = 0; q < w; ++q) {
    const T p = Ops::Predict(c0 * e0[q] + c1 * e1[q] + c2 * e2[q] + c3 * e3[q]);
    d[q] = kForward ? d[q] - p : d[q] + p;
  }
}

template <typename Ops, bool kForward>
void PredictAll(typename Ops::T* s, int ne, int no, int w) {
  using T = typename Ops::T;
  const size_t ws = static_cast<size_t>(w);
  auto odd = [&](int k) { return s + static_cast<size_t>(ne + k) * ws; };
  auto even = [&](int k) { return s + static_cast<size_t>(k) * ws; };
  // Border rows (header table) with table weights ...
  PredictRow<Ops, kForward>(odd(0), even(0), kLeft, w);
  PredictRow<Ops, kForward>(odd(ne - 2), even(ne - 4), kRight, w);
  if (no == ne) PredictRow<Ops, kForward>(odd(ne - 1), even(ne - 4), kExtrapolate, w);
  // ... and the interior with constant weights (9·(b + c) - (a + d)) / 16.
  for (int k = 1; k <= ne - 3; ++k) {
    const T* e0 = even(k - 1);
    const T* e1 = e0 + ws;
    const T* e2 = e1 + ws;
    const T* e3 = e2 + ws;
    T* d = odd(k);
    for (int q = 0; q < w; ++q) {
      const T p = Ops::Predict(T{9} * (e1[q] + e2[q]) - (e0[q] + e3[q]));
      d[q] = kForward ? d[q] - p : d[q] + p;
    }
  }
}

template <typename Ops, bool kForward>
void UpdateAll(typename Ops::T* s, int ne, int w) {
  using T = typename Ops::T;
  for (int k = 1; k <= ne - 2; ++k) {
    T* e = s + static_cast<size_t>(k) * w;
    const T* d0 = s + static_cast<size_t>(ne + k - 1) * w;
    const T* d1 = d0 + w;
    for (int q = 0; q < w; ++q) {
      const T u = Ops::Update(d0[q] + d1[q]);
      e[q] = kForward ? e[q] + u : e[q] - u;
    }
  }
}

// One level of length len on scratch s (rows >= len, stride w); tmp is the
// same size.
template <typename Ops>
void ForwardLevel(int len, typename Ops::T* s, typename Ops::T* tmp, int w) {
  using T = typename Ops::T;
  const int ne = (len + 1) / 2, no = len / 2;
  const size_t row = static_cast<size_t>(w) * sizeof(T);
  for (int k = 0; k < ne; ++k) std::memcpy(tmp + static_cast<size_t>(k) * w, s + static_cast<size_t>(2 * k) * w, row);
  for (int k = 0; k < no; ++k)
    std::memcpy(tmp + static_cast<size_t>(ne + k) * w, s + static_cast<size_t>(2 * k + 1) * w, row);
  std::memcpy(s, tmp, row * len);
  PredictAll<Ops, true>(s, ne, no, w);
  UpdateAll<Ops, true>(s, ne, w);
}

template <typename Ops>
void InverseLevel(int len, typename Ops::T* s, typename Ops::T* tmp, int w) {
  using T = typename Ops::T;
  const int ne = (len + 1) / 2, no = len / 2;
  const size_t row = static_cast<size_t>(w) * sizeof(T);
  UpdateAll<Ops, false>(s, ne, w);
  PredictAll<Ops, false>(s, ne, no, w);
  for (int k = 0; k < ne; ++k) std::memcpy(tmp + static_cast<size_t>(2 * k) * w, s + static_cast<size_t>(k) * w, row);
  for (int k = 0; k < no; ++k)
    std::memcpy(tmp + static_cast<size_t>(2 * k + 1) * w, s + static_cast<size_t>(ne + k) * w, row);
  std::memcpy(s, tmp, row * len);
}

// Per-thread scratch of one column group.
struct Scratch {
  std::vector<int32_t> s32, t32;
  std::vector<int64_t> s64, t64;
  std::vector<double> sd, td;
};

// The integer transform of one group (n x w in g.s32 on entry and exit).
// Levels run in 32 bits while their inputs are below kNarrowLimit, then in
// 64 bits. Returns false if a value leaves the int32 range.
bool IntGroup(const std::vector<int>& lengths, bool forward, int n, int w, Scratch& g) {
  const size_t total = static_cast<size_t>(n) * w;
  bool wide = false;
  const size_t count = lengths.size();
  for (size_t i = 0; i < count; ++i) {
    const int len = forward ? lengths[i] : lengths[count - 1 - i];
    const size_t used = static_cast<size_t>(len) * w;
    if (!wide && MaxAbs(g.s32.data(), used) >= kNarrowLimit) {
      g.s64.assign(g.s32.begin(), g.s32.begin() + total);
      g.t64.resize(total);
      wide = true;
    }
    if (wide) {
      if (MaxAbs(g.s64.data(), used) > std::numeric_limits<int32_t>::max()) return false;
      if (forward)
        ForwardLevel<Int64Ops>(len, g.s64.data(), g.t64.data(), w);
      else
        InverseLevel<Int64Ops>(len, g.s64.data(), g.t64.data(), w);
    } else {
      if (forward)
        ForwardLevel<Int32Ops>(len, g.s32.data(), g.t32.data(), w);
      else
        InverseLevel<Int32Ops>(len, g.s32.data(), g.t32.data(), w);
    }
  }
  if (wide) {
    // INT32_MIN is representable but excluded, keeping T(-x) = -T(x) total.
    if (MaxAbs(g.s64.data(), total) > std::numeric_limits<int32_t>::max()) return false;
    for (size_t i = 0; i < total; ++i) g.s32[i] = static_cast<int32_t>(g.s64[i]);
  }
  return true;
}

template <typename Block>
Status CheckRows(const Block& block, const char* what) {
  if (block.rows() < 1) return InvalidArgumentError(std::string(what) + ": block has no rows");
  return Status::Ok();
}

// Runs the transform over fixed column groups of `block`. Returns false when
// a value left the int32 range (the block is then left partly transformed).
template <typename Ref>
bool RunGroups(Ref& block, bool forward) {
  using Scalar = typename std::remove_reference_t<Ref>::Scalar;
  const int n = static_cast<int>(block.rows());
  const int cols = static_cast<int>(block.cols());
  const std::vector<int> lengths = LevelLengths(n);
  const int groups = (cols + kLiftColumnGroup - 1) / kLiftColumnGroup;
  bool fits = true;
#pragma omp parallel if (groups > 1) reduction(&& : fits)
  {
    Scratch g;
    const size_t size = static_cast<size_t>(n) * kLiftColumnGroup;
    if constexpr (std::is_integral_v<Scalar>) {
      g.s32.resize(size);
      g.t32.resize(size);
    } else {
      g.sd.resize(size);
      g.td.resize(size);
    }
#pragma omp for schedule(static)
    for (int grp = 0; grp < groups; ++grp) {
      const int c0 = grp * kLiftColumnGroup;
      const int w = std::min(kLiftColumnGroup, cols - c0);
      Scalar* s = nullptr;
      if constexpr (std::is_integral_v<Scalar>)
        s = g.s32.data();
      else
        s = g.sd.data();
      for (int t = 0; t < n; ++t) std::memcpy(s + static_cast<size_t>(t) * w, &block(t, c0), w * sizeof(Scalar));
      if constexpr (std::is_integral_v<Scalar>) {
        if (!IntGroup(lengths, forward, n, w, g)) {
          fits = false;
          continue;
        }
      } else {
        for (size_t i = 0; i < lengths.size(); ++i) {
          if (forward)
            ForwardLevel<RealOps>(lengths[i], s, g.td.data(), w);
          else
            InverseLevel<RealOps>(lengths[lengths.size() - 1 - i], s, g.td.data(), w);
        }
      }
      for (int t = 0; t < n; ++t) std::memcpy(&block(t, c0), s + static_cast<size_t>(t) * w, w * sizeof(Scalar));
    }
  }
  return fits;
}

}  // namespace

int LiftingLevels(int n) { return static_cast<int>(LevelLengths(n).size()); }

std::vector<LiftingSubband> LiftingSubbands(int n) {
  const std::vector<int> lengths = LevelLengths(n);
  const int levels = static_cast<int>(lengths.size());
  std::vector<LiftingSubband> bands;
  const int low = levels == 0 ? n : (lengths.back() + 1) / 2;
  bands.push_back({0, 0, low});
  for (int j = levels; j >= 1; --j) {
    const int len = lengths[j - 1];
    bands.push_back({j, (len + 1) / 2, len / 2});
  }
  return bands;
}

Status ForwardLiftingInt(IntSignalBlockRef block) {
  RETURN_IF_ERROR(CheckRows(block, "lifting forward"));
  if (!RunGroups(block, /*forward=*/true)) {
    return InvalidArgumentError("lifting forward: a coefficient of the " + std::to_string(block.rows()) +
                                "-row block does not fit in 32 bits (input too large)");
  }
  return Status::Ok();
}

Status InverseLiftingInt(IntSignalBlockRef block) {
  RETURN_IF_ERROR(CheckRows(block, "lifting inverse"));
  if (!RunGroups(block, /*forward=*/false)) {
    return CorruptStreamError("lifting inverse: a sample of the " + std::to_string(block.rows()) +
                              "-row block does not fit in 32 bits (corrupt coefficients)");
  }
  return Status::Ok();
}

Status ForwardLiftingReal(SignalBlockRef block) {
  RETURN_IF_ERROR(CheckRows(block, "lifting forward"));
  RunGroups(block, /*forward=*/true);
  return Status::Ok();
}

Status InverseLiftingReal(SignalBlockRef block) {
  RETURN_IF_ERROR(CheckRows(block, "lifting inverse"));
  RunGroups(block, /*forward=*/false);
  return Status::Ok();
}

StatusOr<LiftingEnergies> ComputeLiftingEnergies(int n) {
  if (n < 1 || n > kMaxEnergyLength) {
    return InvalidArgumentError("lifting energies: length " + std::to_string(n) + " outside [1, " +
                                std::to_string(kMaxEnergyLength) + "]");
  }
  LiftingEnergies out;
  out.per_coefficient.assign(n, 0.0);
  // Impulses in column groups so memory stays O(n · group).
  const int group = kLiftColumnGroup;
  SignalBlock impulses(n, group);
  for (int c0 = 0; c0 < n; c0 += group) {
    const int w = std::min(group, n - c0);
    impulses.setZero();
    for (int q = 0; q < w; ++q) impulses(c0 + q, q) = 1.0;
    RETURN_IF_ERROR(InverseLiftingReal(impulses));
    for (int q = 0; q < w; ++q) out.per_coefficient[c0 + q] = impulses.col(q).squaredNorm();
  }
  for (const LiftingSubband& band : LiftingSubbands(n)) {
    double sum = 0;
    for (int i = band.offset; i < band.offset + band.length; ++i) sum += out.per_coefficient[i];
    out.per_subband.push_back(sum / band.length);
  }
  return out;
}

}  // namespace famc
