#include "codec/baselines/kg_pca_shared.h"

#include <algorithm>
#include <cstdlib>

#include "codec/baselines/baseline_stream.h"

namespace famc {
namespace {

size_t LevelContext(int kind, int64_t previous) {
  const int64_t a = std::abs(previous);
  return static_cast<size_t>(kind) * KgPcaContexts::kNeighbours + static_cast<size_t>(a < 2 ? a : 2);
}

// The Rice split for a series: about log2 of its mean magnitude, less 2 (the
// adaptive unary prefix handles the few values above the split's range).
uint32_t ChooseRice(std::span<const int64_t> levels) {
  if (levels.empty()) return 0;
  double sum = 0;
  for (int64_t v : levels) sum += static_cast<double>(std::abs(v));
  const double mean = sum / static_cast<double>(levels.size());
  uint32_t rice = 0;
  while (rice < kKgPcaMaxRice && mean >= std::ldexp(1.0, static_cast<int>(rice) + 2)) ++rice;
  return rice;
}

}  // namespace

Status KgPcaOptions::Validate() const {
  RETURN_IF_ERROR(CheckBaselineRange("kg-pca", "q", q, kKgPcaMinBits, kKgPcaMaxBits));
  RETURN_IF_ERROR(CheckBaselineRange("kg-pca", "r", r, 0, kKgPcaMaxComponents));
  return CheckBaselineRange("kg-pca", "order", order, 0, kKgPcaMaxOrder);
}

UegConfig KgPcaUeg(uint32_t rice) {
  UegConfig cfg;
  cfg.k = 0;
  cfg.cutoff = 12;
  cfg.prefix_contexts = 6;
  cfg.rice_bits = rice;
  return cfg;
}

// The Rice split goes first so the decoder can validate it before the
// levels; contexts follow the previous level's magnitude (fields are smooth
// over the vertex order and over time, so magnitudes cluster).
void EncodeKgPcaSeries(ArithmeticEncoder& enc, KgPcaContexts& ctx, int kind, std::span<const int64_t> levels) {
  const uint32_t rice = ChooseRice(levels);
  EncodeUeg(enc, ctx.rice[kind], KgPcaUeg(0), rice);
  const UegConfig cfg = KgPcaUeg(rice);
  int64_t previous = 0;
  for (int64_t v : levels) {
    EncodeSigned(enc, ctx.levels[LevelContext(kind, previous)], cfg, static_cast<int32_t>(v));
    previous = v;
  }
}

void DecodeKgPcaSeries(ArithmeticDecoder& dec, KgPcaContexts& ctx, int kind, std::span<int64_t> out) {
  const uint32_t rice = DecodeUeg(dec, ctx.rice[kind], KgPcaUeg(0));
  if (rice > kKgPcaMaxRice) {
    dec.ReportCorrupt("kg-pca: Rice split above 24 bits");
    std::fill(out.begin(), out.end(), 0);
    return;
  }
  const UegConfig cfg = KgPcaUeg(rice);
  int64_t previous = 0;
  for (int64_t& v : out) {
    v = DecodeSigned(dec, ctx.levels[LevelContext(kind, previous)], cfg);
    if (std::abs(v) > kKgPcaMaxLevel) {
      dec.ReportCorrupt("kg-pca: level magnitude above 2^30");
      v = 0;
    }
    previous = v;
  }
}

namespace {

// P(v, c) of MeshDeltas from the levels of the vertices before v.
int64_t MeshPrediction(std::span<const int64_t> k, const CsrAdjacency& adjacency, int v, int c) {
  int64_t sum = 0, count = 0;
  if (v < adjacency.size())
    for (int32_t at = adjacency.offsets[v]; at < adjacency.offsets[v + 1]; ++at) {
      const int32_t u = adjacency.neighbours[at];
      if (u >= v) break;  // rows are sorted
      sum += k[3 * static_cast<size_t>(u) + c];
      ++count;
    }
  // Integer arithmetic: the prediction is exact on both sides.
  if (count > 0) return sum / count;
  return v > 0 ? k[3 * static_cast<size_t>(v - 1) + c] : 0;
}

}  // namespace

std::vector<int64_t> MeshDeltas(std::span<const int64_t> k, const CsrAdjacency& adjacency) {
  std::vector<int64_t> d(k.size());
  const int v_count = static_cast<int>(k.size() / 3);
  for (int v = 0; v < v_count; ++v)
    for (int c = 0; c < 3; ++c)
      d[3 * static_cast<size_t>(v) + c] = k[3 * static_cast<size_t>(v) + c] - MeshPrediction(k, adjacency, v, c);
  return d;
}

bool UndoMeshDeltas(std::span<int64_t> d, const CsrAdjacency& adjacency) {
  const int v_count = static_cast<int>(d.size() / 3);
  for (int v = 0; v < v_count; ++v)
    for (int c = 0; c < 3; ++c) {
      int64_t& x = d[3 * static_cast<size_t>(v) + c];
      x += MeshPrediction(d, adjacency, v, c);
      if (std::abs(x) > kKgPcaMaxLevel) return false;
    }
  return true;
}

void KgPcaReconstruct(std::span<const double> mean, std::span<const double> basis, std::span<const double> coefs, int n,
                      int d, int r, double* out) {
  // One frame per iteration and the components in order: every position is
  // summed the same way whatever the thread count.
#pragma omp parallel for schedule(static)
  for (int t = 0; t < n; ++t) {
    double* row = out + static_cast<size_t>(t) * d;
    std::copy(mean.begin(), mean.end(), row);
    for (int i = 0; i < r; ++i) {
      const double c = coefs[static_cast<size_t>(i) * n + t];
      const double* b = basis.data() + static_cast<size_t>(i) * d;
      for (int j = 0; j < d; ++j) row[j] += c * b[j];
    }
  }
}

}  // namespace famc
