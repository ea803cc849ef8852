#include "codec/signal/coefficient_coding.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>

#include <omp.h>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"
#include "codec/signal/lifting_transform.h"

namespace famc {
namespace {

// Classes of the neighbourhood magnitude m = |(r-1, c)| + |(r, c-3)|: 0 for
// m = 0, else bit_width(m) capped, so big neighbours select contexts and a
// UEG order suited to big values.
constexpr int kNeighbourhoods = 8;

// Significance and sign contexts (coefficient_coding.h). Significance of
// (r, c): per (band, coordinate), the non-zero counts of (r-1, c) with the
// parent row (0..2), of the vertex's other coordinates coded before (0..2),
// of its earlier mesh neighbours at row r (0..3) and of all its mesh
// neighbours at row r-1 (0..4); without an adjacency the previous vertex
// (r, c-3) and (r-1, c±3) stand in for the mesh neighbours.
constexpr int kSigLevels[4] = {3, 3, 4, 5};
constexpr int kSigClasses = kSigLevels[0] * kSigLevels[1] * kSigLevels[2] * kSigLevels[3];
// Sign of (r, c): per band, the signs (-, 0, +) of the sum of its earlier
// mesh neighbours at row r (or of (r, c-3)), of (r, c-1) within the vertex
// and of (r-1, c) in the same band.
constexpr int kSignClasses = 27;

// The three contexts of one value.
struct LevelContexts {
  // Magnitude class: (band·3 + coordinate)·kNeighbourhoods + the class of
  // the neighbourhood magnitude m, 0 for m = 0, else bit_width(m) capped;
  // m sums |(r-1, c)| (same band), the rounded mean |.| of the earlier mesh
  // neighbours at row r (else |(r, c-3)|), |parent| and |(r, c-1)| (same vertex).
  size_t magnitude = 0;
  size_t significance = 0;
  size_t sign = 0;
};

uint64_t Magnitude(int32_t x) { return static_cast<uint64_t>(std::abs(int64_t{x})); }

// What the mesh neighbours of vertex v hold, per coordinate j: at row r its
// earlier neighbours (all coded before any coordinate of v), at row r-1 all
// of them (row r-1 is complete). One walk serves the three coordinates.
struct MeshNeighbourhood {
  int degree = 0;             // earlier neighbours
  uint64_t mean_abs[3] = {};  // their rounded mean |level| (degree > 0)
  int now[3] = {};            // how many are non-zero
  int64_t sum[3] = {};        // their sum
  int before[3] = {};         // non-zero among all neighbours at row r-1
};

template <bool kBins>
MeshNeighbourhood MeshNeighbourhoodOf(const int32_t* row, const int32_t* above, const CsrAdjacency& earlier,
                                      const CsrAdjacency& spatial, int v) {
  MeshNeighbourhood n;
  uint64_t abs_sum[3] = {};
  for (int32_t u : earlier.of(v)) {
    const int32_t* x = row + 3 * static_cast<size_t>(u);
    for (int j = 0; j < 3; ++j) {
      abs_sum[j] += Magnitude(x[j]);
      if constexpr (kBins) {
        n.now[j] += x[j] != 0;
        n.sum[j] += x[j];
      }
    }
  }
  n.degree = earlier.degree(v);
  if (n.degree > 0)
    for (int j = 0; j < 3; ++j)
      n.mean_abs[j] = (abs_sum[j] + static_cast<uint64_t>(n.degree) / 2) / static_cast<uint64_t>(n.degree);
  if constexpr (kBins) {
    if (above)
      for (int32_t u : spatial.of(v))
        for (int j = 0; j < 3; ++j) n.before[j] += above[3 * static_cast<size_t>(u) + static_cast<size_t>(j)] != 0;
  }
  return n;
}

// Visits row r of a block of `cols` columns in coding order and calls
// f(c, contexts) for every value (kBins: LevelContexts) or, without kBins,
// f(c, magnitude class) for the non-zero values only (the encoder's Rice
// statistics). row_of(i) points at row i of the block; it is read as it
// stands when each context is formed: the decoder's f may write (r, c)
// before the next value's contexts are formed. `earlier` and `spatial`:
// both or neither (EarlierNeighbours of the adjacency, and the adjacency).
template <bool kBins, class RowOf, class F>
void ForEachLevelContext(RowOf&& row_of, Eigen::Index cols, const CoefficientBands& bands, Eigen::Index r,
                         const CsrAdjacency* earlier, const CsrAdjacency* spatial, F&& f) {
  const int band = bands.band_of_row[static_cast<size_t>(r)];
  const bool same_band_above = r > 0 && bands.band_of_row[static_cast<size_t>(r - 1)] == band;
  const int parent = bands.parent_of_row.empty() ? -1 : bands.parent_of_row[static_cast<size_t>(r)];
  const int32_t* row = row_of(r);
  const int32_t* above = r > 0 ? row_of(r - 1) : nullptr;
  const int32_t* parent_row = parent >= 0 ? row_of(parent) : nullptr;
  auto sgn = [](int64_t x) { return x > 0 ? 2 : x < 0 ? 0 : 1; };
  MeshNeighbourhood mesh;
  int mesh_vertex = -1;
  for (Eigen::Index c = 0; c < cols; ++c) {
    if constexpr (!kBins) {
      if (row[c] == 0) continue;
    }
    const int j = static_cast<int>(c % 3);
    uint64_t m = 0;
    int now = 0, before = 0;
    int64_t sum = 0;
    if (earlier) {
      const int v = static_cast<int>(c / 3);
      if (v != mesh_vertex) mesh = MeshNeighbourhoodOf<kBins>(row, above, *earlier, *spatial, v), mesh_vertex = v;
      if (mesh.degree > 0)
        m = mesh.mean_abs[j];
      else if (c >= 3)
        m = Magnitude(row[c - 3]);
      now = mesh.now[j], sum = mesh.sum[j], before = mesh.before[j];
    } else {
      if (c >= 3) m = Magnitude(row[c - 3]), now = row[c - 3] != 0, sum = row[c - 3];
      if (above) before = (c >= 3 && above[c - 3] != 0) + (c + 3 < cols && above[c + 3] != 0);
    }
    if (same_band_above) m += Magnitude(above[c]);
    if (parent_row) m += Magnitude(parent_row[c]);
    if (j != 0) m += Magnitude(row[c - 1]);
    const size_t magnitude = static_cast<size_t>((band * 3 + j) * kNeighbourhoods +
                                                 std::min(kNeighbourhoods - 1, static_cast<int>(std::bit_width(m))));
    if constexpr (!kBins) {
      f(c, magnitude);
    } else {
      const int up = (same_band_above && above[c] != 0) + (parent_row && parent_row[c] != 0);
      int coords = 0;
      for (int i = 1; i <= j; ++i) coords += row[c - i] != 0;
      const int f0 = std::min(up, kSigLevels[0] - 1), f1 = std::min(coords, kSigLevels[1] - 1);
      const int f2 = std::min(now, kSigLevels[2] - 1), f3 = std::min(before, kSigLevels[3] - 1);
      LevelContexts k;
      k.magnitude = magnitude;
      k.significance = static_cast<size_t>(band * 3 + j) * kSigClasses +
                       static_cast<size_t>(((f0 * kSigLevels[1] + f1) * kSigLevels[2] + f2) * kSigLevels[3] + f3);
      const int s_left = j > 0 ? sgn(row[c - 1]) : 1;
      const int s_above = same_band_above ? sgn(above[c]) : 1;
      k.sign = static_cast<size_t>(band) * kSignClasses + static_cast<size_t>((sgn(sum) * 3 + s_left) * 3 + s_above);
      f(c, k);
    }
  }
}

// A level: significance bin, UEG of |v| - 1 (binarization.h), sign bin,
// each with the context given.
void EncodeLevel(ArithmeticEncoder& enc, ContextModel& sig, ValueContexts& ctx, const UegConfig& cfg,
                 ContextModel& sign, int32_t value) {
  enc.EncodeBin(sig, value != 0);
  if (value == 0) return;
  const uint32_t magnitude = value < 0 ? 0u - static_cast<uint32_t>(value) : static_cast<uint32_t>(value);
  EncodeUeg(enc, ctx, cfg, magnitude - 1);
  enc.EncodeBin(sign, value < 0);
}

int32_t DecodeLevel(ArithmeticDecoder& dec, ContextModel& sig, ValueContexts& ctx, const UegConfig& cfg,
                    ContextModel& sign) {
  if (!dec.DecodeBin(sig)) return 0;
  const uint64_t magnitude = uint64_t{DecodeUeg(dec, ctx, cfg)} + 1;
  const bool negative = dec.DecodeBin(sign);
  // |INT32_MIN| = 2^31 is the only magnitude above INT32_MAX, and only negative.
  if (magnitude > (uint64_t{1} << 31) || (magnitude == (uint64_t{1} << 31) && !negative)) {
    dec.ReportCorrupt("coefficient: magnitude does not fit in int32");
    return 0;
  }
  return static_cast<int32_t>(negative ? -static_cast<int64_t>(magnitude) : static_cast<int64_t>(magnitude));
}

// Spatial prediction (coefficient_coding.h): weights k/4, k in [0, kMaxWeight].
constexpr int kMaxWeight = 4;

// Visits every (row r, vertex v with earlier neighbours, coordinate j) of
// rows [first, end) (all rows by default) in coding order and calls f(r,
// band, j, i = 3v + j, sum of column 3u + j of row r over v's earlier
// neighbours u, their count), reading `block` as it stands when f runs: an
// in-place inverse sees the neighbours it has already restored (all of v's
// are, before any coordinate of v: one walk gives the three sums). f
// returns false to stop; then so does this. A prediction reads its own row
// only, so row ranges are independent of each other. kReverse: each row's
// vertices in reverse order, so that a forward prediction in place sees its
// earlier neighbours still as they were.
template <bool kReverse = false, class Block, class F>
bool ForEachPrediction(Block& block, const CoefficientBands& bands, const CsrAdjacency& earlier, F&& f,
                       Eigen::Index first = 0, Eigen::Index end = -1) {
  if (end < 0) end = block.rows();
  for (Eigen::Index r = first; r < end; ++r) {
    const int32_t* row = block.row(r).data();
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (int i = 0; i < earlier.size(); ++i) {
      const int v = kReverse ? earlier.size() - 1 - i : i;
      const int n = earlier.degree(v);
      if (n == 0) continue;
      int64_t sums[3] = {};
      for (int32_t u : earlier.of(v))
        for (int j = 0; j < 3; ++j) sums[j] += row[3 * static_cast<size_t>(u) + static_cast<size_t>(j)];
      for (int j = 0; j < 3; ++j)
        if (!f(r, band, j, 3 * static_cast<Eigen::Index>(v) + j, sums[j], n)) return false;
    }
  }
  return true;
}

// How many threads share the spatial prediction of a block: its rows are
// independent (ForEachPrediction), so they are split into one contiguous
// range per thread, which also spreads the first touch of a fresh block's
// pages (the kernel clears them on the thread that writes first). Small
// blocks take one.
int PredictionThreads(IntSignalBlockConstRef block) {
  constexpr Eigen::Index kMinValuesToShare = Eigen::Index{1} << 20;
  if (block.size() < kMinValuesToShare || block.rows() < 2) return 1;
  return static_cast<int>(std::min<Eigen::Index>(std::min(2, omp_get_max_threads()), block.rows()));
}

// The first row of part t when `rows` rows are split into `parts` contiguous parts.
Eigen::Index PartStart(Eigen::Index rows, int parts, int t) { return rows * t / parts; }

// Chooses the weight of every (band, coordinate) of `block`'s prediction.
std::vector<uint8_t> ChooseSpatialWeights(IntSignalBlockConstRef block, const CoefficientBands& bands,
                                          const CsrAdjacency& earlier) {
  const int groups = bands.num_bands * 3;
  const int threads = PredictionThreads(block);
  // cost[g][k]: Σ bit_width(|difference|); overflow[g][k]: a difference
  // leaves int32. One pair per thread over its rows; the sums are exact
  // integers, so their total does not depend on the split.
  const size_t entries = static_cast<size_t>(groups) * (kMaxWeight + 1);
  std::vector<std::vector<uint64_t>> costs(static_cast<size_t>(threads), std::vector<uint64_t>(entries, 0));
  std::vector<std::vector<char>> overflows(static_cast<size_t>(threads), std::vector<char>(entries, 0));
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int t = 0; t < threads; ++t) {
    std::vector<uint64_t>& cost = costs[static_cast<size_t>(t)];
    std::vector<char>& overflow = overflows[static_cast<size_t>(t)];
    ForEachPrediction(
        block, bands, earlier,
        [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
          const int64_t x = block(r, i);
          const size_t g = static_cast<size_t>(band * 3 + j) * (kMaxWeight + 1);
          for (int k = 0; k <= kMaxWeight; ++k) {
            const int64_t d = x - SpatialPrediction(sum, n, k);
            if (d < INT32_MIN || d > INT32_MAX) overflow[g + static_cast<size_t>(k)] = 1;
            cost[g + static_cast<size_t>(k)] +=
                static_cast<uint64_t>(std::bit_width(static_cast<uint64_t>(d < 0 ? -d : d)));
          }
          return true;
        },
        PartStart(block.rows(), threads, t), PartStart(block.rows(), threads, t + 1));
  }
  std::vector<uint64_t>& cost = costs[0];
  std::vector<char>& overflow = overflows[0];
  for (size_t t = 1; t < costs.size(); ++t)
    for (size_t e = 0; e < entries; ++e) {
      cost[e] += costs[t][e];
      overflow[e] = static_cast<char>(overflow[e] | overflows[t][e]);
    }
  std::vector<uint8_t> weights(static_cast<size_t>(groups), 0);
  for (int g = 0; g < groups; ++g) {
    const size_t base = static_cast<size_t>(g) * (kMaxWeight + 1);
    int best = 0;
    for (int k = 1; k <= kMaxWeight; ++k)
      if (!overflow[base + static_cast<size_t>(k)] &&
          cost[base + static_cast<size_t>(k)] < cost[base + static_cast<size_t>(best)])
        best = k;
    weights[static_cast<size_t>(g)] = static_cast<uint8_t>(best);
  }
  return weights;
}

// `block` minus its spatial predictions with `weights` (no weight leaves
// int32) into `out` (block's shape), each thread writing its own rows,
// copied first.
void ApplySpatialPrediction(IntSignalBlockConstRef block, const CoefficientBands& bands, const CsrAdjacency& earlier,
                            const std::vector<uint8_t>& weights, Eigen::Map<IntSignalBlock> out) {
  const int threads = PredictionThreads(block);
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int t = 0; t < threads; ++t) {
    const Eigen::Index first = PartStart(block.rows(), threads, t), end = PartStart(block.rows(), threads, t + 1);
    for (Eigen::Index r = first; r < end; ++r) out.row(r) = block.row(r);
    ForEachPrediction(
        block, bands, earlier,
        [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
          const int k = weights[static_cast<size_t>(band * 3 + j)];
          out(r, i) = static_cast<int32_t>(block(r, i) - SpatialPrediction(sum, n, k));
          return true;
        },
        first, end);
  }
}

// ApplySpatialPrediction in `block`'s own storage: each row in reverse
// vertex order, so that a vertex's earlier neighbours (u < v) still hold
// their own values when v's prediction reads them. The same differences.
void ApplySpatialPredictionInPlace(IntSignalBlock* block, const CoefficientBands& bands, const CsrAdjacency& earlier,
                                   const std::vector<uint8_t>& weights) {
  const int threads = PredictionThreads(*block);
  const Eigen::Index rows = block->rows();
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int t = 0; t < threads; ++t)
    ForEachPrediction<true>(
        *block, bands, earlier,
        [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
          const int k = weights[static_cast<size_t>(band * 3 + j)];
          (*block)(r, i) = static_cast<int32_t>((*block)(r, i) - SpatialPrediction(sum, n, k));
          return true;
        },
        PartStart(rows, threads, t), PartStart(rows, threads, t + 1));
}

// The decoder's inverse, in vertex order (earlier neighbours are final).
Status UndoSpatialPrediction(const CoefficientBands& bands, const CsrAdjacency& earlier,
                             std::span<const uint8_t> weights, const std::string& name, IntSignalBlock* block) {
  Status status = Status::Ok();
  ForEachPrediction(*block, bands, earlier, [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
    const int64_t x = int64_t{(*block)(r, i)} + SpatialPrediction(sum, n, weights[static_cast<size_t>(band * 3 + j)]);
    if (x < INT32_MIN || x > INT32_MAX) {
      status = CorruptStreamError(name + ": row " + std::to_string(r) + ", signal " + std::to_string(i) +
                                  ": spatially predicted value outside int32");
      return false;
    }
    (*block)(r, i) = static_cast<int32_t>(x);
    return true;
  });
  return status;
}

}  // namespace

// |v| - 1 = q·2^b + r: q (typically 0..3) through 16 context-coded unary
// bins, an Exp-Golomb-0 escape beyond, r in b bypass bits. With b from the
// class's mean magnitude the contexts see the shape of the distribution at
// every rate, where a fixed unary cut-off would saturate at high rates.
UegConfig RiceLevelConfig(int b) {
  UegConfig c;
  c.k = 0;
  c.cutoff = 16;
  c.prefix_contexts = 16;
  c.rice_bits = static_cast<uint32_t>(b);
  return c;
}

int RiceSplitForMean(double mean, int max_split) {
  const int k = mean > 2.0 ? static_cast<int>(std::floor(std::log2(mean))) - 1 : 0;
  return std::clamp(k, 0, max_split);
}

CoefficientBands DctBands(int n) {
  CoefficientBands b;
  b.band_of_row.resize(static_cast<size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) {
    b.band_of_row[static_cast<size_t>(k)] = static_cast<int>(std::bit_width(static_cast<unsigned>(k)));
    b.num_bands = std::max(b.num_bands, b.band_of_row[static_cast<size_t>(k)] + 1);
  }
  return b;
}

CoefficientBands LiftingBands(int n) {
  CoefficientBands b;
  b.band_of_row.resize(static_cast<size_t>(std::max(n, 0)));
  if (n < 1) return b;
  b.parent_of_row.assign(static_cast<size_t>(n), -1);
  const std::vector<LiftingSubband> subbands = LiftingSubbands(n);
  for (size_t i = 0; i < subbands.size(); ++i) {
    const LiftingSubband& s = subbands[i];
    for (int r = s.offset; r < s.offset + s.length; ++r) b.band_of_row[static_cast<size_t>(r)] = s.level;
    b.num_bands = std::max(b.num_bands, s.level + 1);
    if (i == 0) continue;  // the low band has no parent
    // Row order A_J, H_J, ..., H_1: the coarser band is the previous one.
    const LiftingSubband& coarser = subbands[i - 1];
    // H_J and A_J have the same time grid; H_j has twice H_{j+1}'s.
    for (int k = 0; k < s.length; ++k) {
      const int at = coarser.level == 0 ? k : k / 2;
      b.parent_of_row[static_cast<size_t>(s.offset + k)] = coarser.offset + std::min(at, coarser.length - 1);
    }
  }
  return b;
}

namespace {

// The payload of `block` (already spatially predicted with `weights`, empty
// without an adjacency).
// The block of one coding trial without a copy of it: the rows of the bands
// below `predicted_bands` from the spatially predicted block, the others as
// they are in the input (a weight of 0 predicts nothing).
class TrialRows {
 public:
  TrialRows(IntSignalBlockConstRef predicted, IntSignalBlockConstRef input, const CoefficientBands& bands,
            int predicted_bands)
      : predicted_(predicted), input_(input), bands_(bands), predicted_bands_(predicted_bands) {}
  Eigen::Index rows() const { return input_.rows(); }
  Eigen::Index cols() const { return input_.cols(); }
  const int32_t* row(Eigen::Index r) const {
    const bool predicted = bands_.band_of_row[static_cast<size_t>(r)] < predicted_bands_;
    return predicted ? predicted_.row(r).data() : input_.row(r).data();
  }

 private:
  IntSignalBlockConstRef predicted_;  // views (no copy: the blocks are contiguous)
  IntSignalBlockConstRef input_;
  const CoefficientBands& bands_;
  int predicted_bands_;
};

// With `give_up_at`, the coding stops (nullopt) at the first row after which
// the payload already has at least that many bytes: the whole payload would
// be at least as long (coding only appends bytes, and Finish() adds one).
std::optional<std::vector<uint8_t>> EncodePredicted(const TrialRows& block, const CoefficientBands& bands,
                                                    const std::vector<uint8_t>& weights, const CsrAdjacency* earlier,
                                                    const CsrAdjacency* spatial,
                                                    const std::atomic<size_t>* give_up_at = nullptr) {
  const int classes = bands.num_bands * 3 * kNeighbourhoods;
  // The order k of each class: a UEG-k suffix is cheapest when 2^k is near
  // the typical magnitude of the values that reach it.
  std::vector<double> sum(static_cast<size_t>(classes), 0.0);
  std::vector<double> count(static_cast<size_t>(classes), 0.0);
  const auto row_of = [&block](Eigen::Index i) { return block.row(i); };
  for (Eigen::Index r = 0; r < block.rows(); ++r)
    ForEachLevelContext<false>(row_of, block.cols(), bands, r, earlier, spatial, [&](Eigen::Index c, size_t cls) {
      sum[cls] += std::abs(static_cast<double>(block.row(r)[c])) - 1.0;
      count[cls] += 1.0;
    });
  std::vector<uint8_t> out;
  std::vector<UegConfig> configs;
  for (int i = 0; i < classes; ++i) {
    const double mean =
        count[static_cast<size_t>(i)] > 0 ? sum[static_cast<size_t>(i)] / count[static_cast<size_t>(i)] : 0.0;
    const int k = RiceSplitForMean(mean, kMaxCoefficientOrder);
    out.push_back(static_cast<uint8_t>(k));
    configs.push_back(RiceLevelConfig(k));
  }
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  std::vector<ContextModel> sig_ctx(static_cast<size_t>(bands.num_bands) * 3 * kSigClasses);
  std::vector<ContextModel> sign_ctx(static_cast<size_t>(bands.num_bands) * kSignClasses);
  ArithmeticEncoder enc(static_cast<size_t>(block.rows() * block.cols() / 4 + 16));
  // The weights, the class orders and the coded length come before the
  // arithmetic-coded bytes.
  const size_t framing = weights.size() + out.size() + 4;
  for (Eigen::Index r = 0; r < block.rows(); ++r) {
    if (give_up_at && framing + enc.bytes_written() >= give_up_at->load(std::memory_order_relaxed)) return std::nullopt;
    const int32_t* row = block.row(r);
    ForEachLevelContext<true>(
        row_of, block.cols(), bands, r, earlier, spatial, [&](Eigen::Index c, const LevelContexts& k) {
          EncodeLevel(enc, sig_ctx[k.significance], ctx[k.magnitude], configs[k.magnitude], sign_ctx[k.sign], row[c]);
        });
  }
  const std::vector<uint8_t> coded = enc.Finish();
  ByteWriter w;
  w.PutBytes(weights);
  w.PutBytes(out);
  // The coded length, so a cut or padded payload is always detected (an
  // arithmetic stream's last bytes are not always needed to decode it).
  w.PutU32LE(static_cast<uint32_t>(coded.size()));
  w.PutBytes(coded);
  return w.Take();
}

}  // namespace

std::vector<uint8_t> EncodeCoefficients(IntSignalBlockConstRef input, const CoefficientBands& bands,
                                        const CsrAdjacency* spatial, bool try_weights, std::span<int32_t> scratch) {
  if (!spatial) return *EncodePredicted(TrialRows(input, input, bands, 0), bands, {}, nullptr, nullptr);
  const CsrAdjacency earlier = EarlierNeighbours(*spatial);
  std::vector<uint8_t> weights;
  // The one predicted copy of the levels (the encoder's peak memory); every
  // trial below reads it and the input, and writes neither.
  weights = ChooseSpatialWeights(input, bands, earlier);
  IntSignalBlock fresh;
  if (scratch.size() < static_cast<size_t>(input.size())) fresh.resize(input.rows(), input.cols());
  const Eigen::Map<IntSignalBlock> predicted(fresh.size() > 0 ? fresh.data() : scratch.data(), input.rows(),
                                             input.cols());
  ApplySpatialPrediction(input, bands, earlier, weights, predicted);
  const int num_bands = bands.num_bands;
  // Trial B predicts the bands below B with the chosen weights and the
  // others not at all (their weights 0).
  // A trial other than B = num_bands gives up once its payload reaches
  // give_up[B] bytes (see `finished`).
  std::vector<std::atomic<size_t>> give_up(static_cast<size_t>(num_bands) + 1);
  for (std::atomic<size_t>& g : give_up) g.store(std::numeric_limits<size_t>::max(), std::memory_order_relaxed);
  const auto code = [&](int b) {
    std::vector<uint8_t> trial = weights;
    std::fill(trial.begin() + 3 * b, trial.end(), uint8_t{0});
    return EncodePredicted(TrialRows(predicted, input, bands, b), bands, trial, &earlier, spatial,
                           b == num_bands ? nullptr : &give_up[static_cast<size_t>(b)]);
  };
  const bool trials = try_weights && std::any_of(weights.begin(), weights.end(), [](uint8_t k) { return k != 0; });
  if (!trials) return *code(num_bands);
  // The bit-width proxy cannot see what the sign and significance contexts
  // take from neighbours of equal sign in the sparse bands (coarse levels,
  // where prediction mostly turns +-1 into 0 and 0 into -+1): the encoder
  // also tries predicting only the bands below B, B = num_bands - 1, ...
  // while that shortens the payload, and B = 0 (no prediction); the
  // shortest payload wins. The trials depend on nothing but the blocks, so
  // two threads take them in the order B = num_bands, num_bands - 1, 0,
  // num_bands - 2, ..., 1: the same bytes on any number of threads. The
  // first two read the same rows but the finest band's, at about the same
  // time: on a large mesh, where two trials' rows outgrow the last-level
  // cache, two trials that read different rows (B = num_bands and 0) each
  // took nearly as long as both in turn.
  std::vector<int> order = {num_bands};
  if (num_bands > 1) order.push_back(num_bands - 1);
  order.push_back(0);
  for (int b = num_bands - 2; b >= 1; --b) order.push_back(b);
  std::vector<std::vector<uint8_t>> coded(static_cast<size_t>(num_bands) + 1);
  std::vector<size_t> size(coded.size(), 0);
  std::vector<char> done(coded.size(), 0), taken(coded.size(), 0);
  bool failed = false;
  std::mutex lock;                  // guards the five above
  std::condition_variable changed;  // a trial finished or failed
  // The rule's walk over what is done (lock held): the best trial so far of
  // B = num_bands, num_bands - 1, ..., and where the walk ends: at the
  // first trial that failed to shorten the payload (stopped) or at the
  // first not yet done.
  struct Walk {
    int best = -1, end = -1;
    bool stopped = false;
  };
  const auto walk = [&]() {
    Walk w;
    if (!done[static_cast<size_t>(num_bands)]) return Walk{-1, num_bands, false};
    w.best = num_bands;
    for (w.end = num_bands - 1; w.end >= 1; --w.end) {
      if (!done[static_cast<size_t>(w.end)]) return w;
      if (size[static_cast<size_t>(w.end)] >= size[static_cast<size_t>(w.best)]) {
        w.stopped = true;
        return w;
      }
      w.best = w.end;
    }
    return w;
  };
  // A trial's payload is kept only while the rule may still choose it (lock
  // held). A trial that gave up (nullopt) counts as the longest payload.
  //
  // Then the bounds at which the trials still running give up, each no
  // larger than the payload it would have to beat: B = 0 is chosen only if
  // shorter than the walk's final best, which is never longer than its
  // best so far; 1 <= B < num_bands only matters if the walk reaches it,
  // and then only if shorter than every trial above it, so any of those
  // that is done bounds it. A trial that gives up thus leaves the rule's
  // choice, and the bytes, as they were.
  const auto finished = [&](int b, std::optional<std::vector<uint8_t>> bytes) {
    size[static_cast<size_t>(b)] = bytes ? bytes->size() : std::numeric_limits<size_t>::max();
    done[static_cast<size_t>(b)] = 1;
    if (bytes) coded[static_cast<size_t>(b)] = std::move(*bytes);
    const Walk w = walk();
    for (int x = num_bands; x >= 1; --x) {
      const bool passed = w.best >= 0 && x > w.best;  // a later trial beat it
      const bool beyond = w.stopped && x <= w.end;    // the rule stops above it
      if (passed || beyond) std::vector<uint8_t>().swap(coded[static_cast<size_t>(x)]);
    }
    size_t above = std::numeric_limits<size_t>::max();  // the shortest done of the trials above x
    for (int x = num_bands - 1; x >= 1; --x) {
      if (done[static_cast<size_t>(x) + 1]) above = std::min(above, size[static_cast<size_t>(x) + 1]);
      give_up[static_cast<size_t>(x)].store(above, std::memory_order_relaxed);
    }
    if (w.best >= 0) give_up[0].store(size[static_cast<size_t>(w.best)], std::memory_order_relaxed);
  };
  // What a free thread does next (lock held): the first trial in `order`
  // not yet taken that the rule may read and that is worth coding now, -1
  // to wait for a trial to finish, or -2 when nothing is left. B =
  // num_bands, 0 and num_bands - 1 are always read; a lower B is coded once
  // the walk has reached it, or on speculation while the trial above it
  // runs, once some trial has shortened the payload (where the first one
  // does not, the walk stops at once, and a speculative trial would only
  // take memory bandwidth from the one that matters).
  const auto next_trial = [&]() {
    if (failed) return -2;
    const Walk w = walk();
    const bool improving = w.best >= 0 && w.best < num_bands;  // some trial shortened the payload
    bool waiting = false;
    for (const int b : order) {
      if (taken[static_cast<size_t>(b)]) continue;
      if (b == 0 || b >= num_bands - 1) return b;
      if (w.stopped && w.end > b) continue;  // the rule stops above it
      if (!w.stopped && (w.end == b || (w.end == b + 1 && improving))) return b;
      waiting = true;
    }
    return waiting ? -1 : -2;
  };
  std::vector<std::exception_ptr> failure(2);
  const int threads = std::min(2, omp_get_max_threads());
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    std::exception_ptr& mine = failure[static_cast<size_t>(omp_get_thread_num())];
    std::unique_lock<std::mutex> guard(lock);
    for (;;) {
      const int b = next_trial();
      if (b == -2) break;
      if (b == -1) {
        changed.wait(guard);
        continue;
      }
      taken[static_cast<size_t>(b)] = 1;
      guard.unlock();
      std::optional<std::vector<uint8_t>> bytes;
      try {
        bytes = code(b);
      } catch (...) {  // nothing may leave an OpenMP region (thread_exceptions.h)
        mine = std::current_exception();
      }
      guard.lock();
      if (mine) {
        failed = true;
      } else {
        finished(b, std::move(bytes));
      }
      changed.notify_all();
    }
  }
  for (const std::exception_ptr& f : failure)
    if (f) std::rethrow_exception(f);
  const Walk w = walk();
  const size_t best = static_cast<size_t>(w.best);
  return size[0] < size[best] ? std::move(coded[0]) : std::move(coded[best]);
}

std::vector<uint8_t> EncodeCoefficientTrial(IntSignalBlockConstRef input, const CoefficientBands& bands,
                                            const CsrAdjacency& spatial, int predicted_bands) {
  const CsrAdjacency earlier = EarlierNeighbours(spatial);
  std::vector<uint8_t> weights = ChooseSpatialWeights(input, bands, earlier);
  IntSignalBlock copy(input.rows(), input.cols());
  const Eigen::Map<IntSignalBlock> predicted(copy.data(), input.rows(), input.cols());
  ApplySpatialPrediction(input, bands, earlier, weights, predicted);
  const int b = std::clamp(predicted_bands, 0, bands.num_bands);
  std::fill(weights.begin() + 3 * b, weights.end(), uint8_t{0});
  return *EncodePredicted(TrialRows(copy, input, bands, b), bands, weights, &earlier, &spatial);
}

std::vector<uint8_t> EncodeCoefficientsInPlace(IntSignalBlock* block, const CoefficientBands& bands,
                                               const CsrAdjacency* spatial) {
  if (!spatial) return *EncodePredicted(TrialRows(*block, *block, bands, 0), bands, {}, nullptr, nullptr);
  const CsrAdjacency earlier = EarlierNeighbours(*spatial);
  const std::vector<uint8_t> weights = ChooseSpatialWeights(*block, bands, earlier);
  ApplySpatialPredictionInPlace(block, bands, earlier, weights);
  // EncodeCoefficients without trials: every band predicted.
  return *EncodePredicted(TrialRows(*block, *block, bands, bands.num_bands), bands, weights, &earlier, spatial);
}

Status CheckCoefficientCount(std::span<const uint8_t> bytes, int64_t rows, int64_t cols, const std::string& name) {
  // rows, cols < 2^31: the product fits in 64 bits.
  return CheckCodedCount(rows * cols, bytes.size(), name,
                         "coefficients (" + std::to_string(rows) + " x " + std::to_string(cols) + ")");
}

Status DecodeCoefficients(std::span<const uint8_t> bytes, const CoefficientBands& bands, Eigen::Index cols,
                          const std::string& name, IntSignalBlock* out, const CsrAdjacency* spatial) {
  const int classes = bands.num_bands * 3 * kNeighbourhoods;
  const size_t weight_bytes = spatial ? static_cast<size_t>(bands.num_bands) * 3 : 0;
  if (bytes.size() < weight_bytes + static_cast<size_t>(classes) + 4)
    return CorruptStreamError(name + ": coefficient payload has " + std::to_string(bytes.size()) +
                              " bytes, fewer than its " + std::to_string(weight_bytes + classes) +
                              " weight and order bytes and length");
  ByteReader reader(bytes, name);
  std::span<const uint8_t> weights, splits, coded;
  RETURN_IF_ERROR(reader.GetSpan(weight_bytes, &weights));
  for (size_t i = 0; i < weights.size(); ++i)
    if (weights[i] > kMaxWeight)
      return CorruptStreamError(name + ": byte " + std::to_string(i) + ": spatial weight " +
                                std::to_string(weights[i]) + " above " + std::to_string(kMaxWeight));
  uint32_t coded_size = 0;
  RETURN_IF_ERROR(reader.GetSpan(static_cast<size_t>(classes), &splits));
  RETURN_IF_ERROR(reader.GetU32LE(&coded_size));
  if (coded_size != reader.remaining())
    return CorruptStreamError(name + ": coefficient payload announces " + std::to_string(coded_size) +
                              " coded bytes, " + std::to_string(reader.remaining()) + " follow (truncated or padded)");
  RETURN_IF_ERROR(reader.GetSpan(reader.remaining(), &coded));
  const Eigen::Index rows = static_cast<Eigen::Index>(bands.band_of_row.size());
  if (cols < 0) return InternalError(name + ": coefficient block with a negative column count");
  RETURN_IF_ERROR(CheckCoefficientCount(coded, rows, cols, name));
  std::vector<UegConfig> configs;
  for (int i = 0; i < classes; ++i) {
    const uint8_t split = splits[static_cast<size_t>(i)];
    if (split > kMaxCoefficientOrder)
      return CorruptStreamError(name + ": byte " + std::to_string(weight_bytes + i) + ": Rice split " +
                                std::to_string(split) + " above " + std::to_string(kMaxCoefficientOrder));
    configs.push_back(RiceLevelConfig(split));
  }
  if (spatial && 3 * spatial->size() != cols) return InternalError(name + ": adjacency does not match the block");
  out->resize(rows, cols);
  const CsrAdjacency earlier_list = spatial ? EarlierNeighbours(*spatial) : CsrAdjacency{};
  const CsrAdjacency* earlier = spatial ? &earlier_list : nullptr;
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  std::vector<ContextModel> sig_ctx(static_cast<size_t>(bands.num_bands) * 3 * kSigClasses);
  std::vector<ContextModel> sign_ctx(static_cast<size_t>(bands.num_bands) * kSignClasses);
  ArithmeticDecoder dec(coded, name);
  IntSignalBlock& b = *out;
  const auto row_of = [&b](Eigen::Index i) -> const int32_t* { return b.row(i).data(); };
  for (Eigen::Index r = 0; r < b.rows(); ++r) {
    int32_t* row = b.row(r).data();
    ForEachLevelContext<true>(row_of, cols, bands, r, earlier, spatial, [&](Eigen::Index c, const LevelContexts& k) {
      row[c] = DecodeLevel(dec, sig_ctx[k.significance], ctx[k.magnitude], configs[k.magnitude], sign_ctx[k.sign]);
    });
    // A hostile stream can claim anything; stop early once it has run out
    // (bounded work either way, but this keeps fuzz loops fast).
    if (dec.overrun()) break;
  }
  RETURN_IF_ERROR(dec.Finish());
  if (!spatial) return Status::Ok();
  return UndoSpatialPrediction(bands, earlier_list, weights, name, out);
}

CsrAdjacency EarlierNeighbours(const CsrAdjacency& a) {
  CsrAdjacency e;
  e.offsets.assign(a.offsets.size(), 0);
  for (int v = 0; v < a.size(); ++v) {
    for (int32_t u : a.of(v))
      if (u < v) e.neighbours.push_back(u);
    e.offsets[static_cast<size_t>(v) + 1] = static_cast<int32_t>(e.neighbours.size());
  }
  return e;
}

int64_t SpatialPrediction(int64_t sum, int n, int k) {
  const int64_t num = sum * k, den = int64_t{4} * n;
  return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

}  // namespace famc
