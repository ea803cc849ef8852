#include "codec/residual/pca_shared.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <limits>

#include "codec/signal/coefficient_coding.h"

namespace famc {

DeadZoneQuantizer PcaQuantizer(int index) {
  DeadZoneParams p;
  p.step = PcaStep(index);
  p.dead_zone = kPcaDeadZone;
  p.reconstruction = kPcaReconstruction;
  // The grid keeps every step finite and > 0 and the constants are valid, so
  // Create cannot fail here.
  return *DeadZoneQuantizer::Create(p);
}

StatusOr<std::vector<std::vector<int>>> PcaClusterColumns(std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                                          int cols, const std::string& name) {
  if (num_clusters < 1)
    return InvalidArgumentError(name + ": " + std::to_string(num_clusters) + " clusters, need >= 1");
  if (cols < 3 || cols % 3 != 0 || static_cast<size_t>(cols / 3) != cluster_of_vertex.size())
    return InvalidArgumentError(name + ": partition has " + std::to_string(cluster_of_vertex.size()) +
                                " vertices, the block " + std::to_string(cols) + " columns");
  // Ascending vertex order: both sides derive the same layout from the partition alone.
  std::vector<std::vector<int>> columns(static_cast<size_t>(num_clusters));
  for (size_t v = 0; v < cluster_of_vertex.size(); ++v) {
    const int32_t k = cluster_of_vertex[v];
    if (k < 0 || k >= num_clusters)
      return InvalidArgumentError(name + ": vertex " + std::to_string(v) + " has cluster " + std::to_string(k) +
                                  " outside [0, " + std::to_string(num_clusters) + ")");
    for (int j = 0; j < 3; ++j) columns[static_cast<size_t>(k)].push_back(static_cast<int>(3 * v) + j);
  }
  for (int k = 0; k < num_clusters; ++k)
    if (columns[static_cast<size_t>(k)].empty())
      return InvalidArgumentError(name + ": cluster " + std::to_string(k) + " has no vertex");
  return columns;
}

namespace {

// Columns per tile and rows per pass of ReconstructPcaCluster: a tile's part
// of the basis and the rows' sums stay in the first-level cache.
constexpr size_t kTile = 256;
constexpr size_t kRows = 4;

// Wider packs where the CPU has them (GCC on x86-64; the function is
// compiled once per target and chosen at load time). Every value is the
// same IEEE multiply and add in the same order whatever the width (no fused
// multiply-add: ISO C++ mode does not contract), so all give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FAMC_PCA_CLONES __attribute__((target_clones("avx512f", "avx2", "default"), optimize("fp-contract=off")))
#else
#define FAMC_PCA_CLONES
#endif

// acc[k·kTile + c] += coef[i·rows + t0 + k] · basis[i·d + c0 + c] for
// i = 0 .. r-1 in order, k < nt, c < w, skipping a zero coefficient.
FAMC_PCA_CLONES void AccumulateTile(const double* coef, size_t rows, const double* basis, size_t d, size_t r, size_t t0,
                                    size_t nt, size_t c0, size_t w, double* acc) {
  for (size_t i = 0; i < r; ++i) {
    const double* b = basis + i * d + c0;
    for (size_t k = 0; k < nt; ++k) {
      const double a = coef[i * rows + t0 + k];
      if (a == 0.0) continue;
      double* sum = acc + k * kTile;
      for (size_t c = 0; c < w; ++c) sum[c] += a * b[c];
    }
  }
}

}  // namespace

bool ReconstructPcaCluster(const PcaClusterCode& code, std::span<const int> columns, SignalBlock* out) {
  const size_t rows = static_cast<size_t>(out->rows());
  const size_t d = columns.size();
  const size_t r = code.components.size();
  // Dequantized factors, then a plain ordered sum: the same operations in the
  // same order on both sides, whatever the compiler does with Eigen products.
  std::vector<double> basis(r * d), coef(r * rows);
  for (size_t i = 0; i < r; ++i) {
    const PcaComponentCode& c = code.components[i];
    const DeadZoneQuantizer qe = PcaQuantizer(c.eigen_step), qc = PcaQuantizer(c.coef_step);
    for (size_t k = 0; k < d; ++k) basis[i * d + k] = qe.DequantizeValue(c.eigen_levels[k]);
    for (size_t t = 0; t < rows; ++t) coef[i * rows + t] = qc.DequantizeValue(c.coef_levels[t]);
  }
  // A tile of columns and a few rows at a time (every value still sums
  // i = 0, 1, ... in order).
  std::vector<double> acc(kRows * kTile);
  double zero_if_finite = 0;  // x·0 is 0 for a finite x, NaN otherwise
  for (size_t c0 = 0; c0 < d; c0 += kTile) {
    const size_t w = std::min(kTile, d - c0);
    for (size_t t0 = 0; t0 < rows; t0 += kRows) {
      const size_t nt = std::min(kRows, rows - t0);
      std::fill(acc.begin(), acc.end(), 0.0);
      AccumulateTile(coef.data(), rows, basis.data(), d, r, t0, nt, c0, w, acc.data());
      for (size_t k = 0; k < nt; ++k) {
        double* row = out->row(static_cast<Eigen::Index>(t0 + k)).data();
        const double* sum = acc.data() + k * kTile;
        for (size_t c = 0; c < w; ++c) {
          row[columns[c0 + c]] = sum[c];
          zero_if_finite += sum[c] * 0.0;
        }
      }
    }
  }
  return zero_if_finite == 0.0;
}

namespace {

// p of a stride-s difference predictor of order 0..2 (pca_shared.h).
int64_t DifferencePrediction(std::span<const int32_t> x, size_t j, int order, size_t s) {
  if (order >= 2 && j >= 2 * s) return 2 * int64_t{x[j - s]} - x[j - 2 * s];
  if (order >= 1 && j >= s) return x[j - s];
  return 0;
}

// p of the neighbour predictor at entry j (x holds levels at every entry
// before j's vertex: the neighbours are earlier vertices): the mean, as the
// coefficient coder's spatial prediction at full weight forms it.
int64_t NeighbourPrediction(std::span<const int32_t> x, size_t j, const PcaEarlierNeighbours& nb) {
  const size_t m = j / 3, a = j % 3;
  const int count = nb.offsets[m + 1] - nb.offsets[m];
  if (count == 0) return 0;
  int64_t sum = 0;
  for (int32_t i = nb.offsets[m]; i < nb.offsets[m + 1]; ++i) sum += x[3 * static_cast<size_t>(nb.positions[i]) + a];
  return SpatialPrediction(sum, count, 4);
}

bool FitsInt32(int64_t v) {
  return v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max();
}

}  // namespace

StatusOr<std::vector<PcaEarlierNeighbours>> PcaClusterNeighbours(const std::vector<std::vector<int>>& columns,
                                                                 const CsrAdjacency& adjacency,
                                                                 const std::string& name) {
  size_t num_vertices = 0;
  for (const std::vector<int>& c : columns) num_vertices += c.size() / 3;
  if (static_cast<size_t>(adjacency.size()) != num_vertices)
    return InvalidArgumentError(name + ": the mesh adjacency has " + std::to_string(adjacency.size()) +
                                " vertices, the clusters " + std::to_string(num_vertices));
  // Each vertex's cluster and position in it. Positions ascend with the
  // vertex index within a cluster, so a cluster's earlier neighbours are
  // the mesh's earlier neighbours (u < v) in the same cluster.
  std::vector<int32_t> cluster(num_vertices), position(num_vertices);
  for (size_t k = 0; k < columns.size(); ++k)
    for (size_t i = 0; i < columns[k].size(); i += 3) {
      const size_t v = static_cast<size_t>(columns[k][i] / 3);
      cluster[v] = static_cast<int32_t>(k);
      position[v] = static_cast<int32_t>(i / 3);
    }
  const CsrAdjacency earlier = EarlierNeighbours(adjacency);
  std::vector<PcaEarlierNeighbours> out(columns.size());
  for (size_t k = 0; k < columns.size(); ++k) {
    PcaEarlierNeighbours& nb = out[k];
    nb.offsets.assign(1, 0);
    for (size_t i = 0; i < columns[k].size(); i += 3) {
      for (const int32_t u : earlier.of(columns[k][i] / 3))
        if (cluster[static_cast<size_t>(u)] == static_cast<int32_t>(k))
          nb.positions.push_back(position[static_cast<size_t>(u)]);
      nb.offsets.push_back(static_cast<int32_t>(nb.positions.size()));
    }
  }
  return out;
}

void PcaCoefResidual(std::span<const int32_t> levels, int order, std::vector<int32_t>* out) {
  out->resize(levels.size());
  for (size_t j = 0; j < levels.size(); ++j)
    (*out)[j] = static_cast<int32_t>(levels[j] - DifferencePrediction(levels, j, order, 1));
}

void PcaEigenResidual(std::span<const int32_t> levels, int order, const PcaEarlierNeighbours* neighbours,
                      std::vector<int32_t>* out) {
  out->resize(levels.size());
  for (size_t j = 0; j < levels.size(); ++j) {
    const int64_t p =
        order == 2 ? NeighbourPrediction(levels, j, *neighbours) : DifferencePrediction(levels, j, order, 3);
    (*out)[j] = static_cast<int32_t>(levels[j] - p);
  }
}

bool PcaUndoCoefPrediction(std::span<int32_t> residual, int order) {
  // Entries before j already hold levels (int32), so p and the sum stay far
  // inside int64.
  for (size_t j = 0; j < residual.size() && order > 0; ++j) {
    const int64_t level = residual[j] + DifferencePrediction(residual, j, order, 1);
    if (!FitsInt32(level)) return false;
    residual[j] = static_cast<int32_t>(level);
  }
  return true;
}

bool PcaUndoEigenPrediction(std::span<int32_t> residual, int order, const PcaEarlierNeighbours* neighbours) {
  if (order == 2 && neighbours == nullptr) return false;
  for (size_t j = 0; j < residual.size() && order > 0; ++j) {
    const int64_t p =
        order == 2 ? NeighbourPrediction(residual, j, *neighbours) : DifferencePrediction(residual, j, order, 3);
    const int64_t level = residual[j] + p;
    if (!FitsInt32(level)) return false;
    residual[j] = static_cast<int32_t>(level);
  }
  return true;
}

int PcaRiceBitsFor(std::span<const int32_t> levels) {
  double sum = 0;
  size_t nonzero = 0;
  for (const int32_t q : levels)
    if (q != 0) {
      sum += std::abs(static_cast<double>(q)) - 1.0;
      ++nonzero;
    }
  return nonzero == 0 ? 0 : RiceSplitForMean(sum / static_cast<double>(nonzero), kPcaMaxRiceBits);
}

UegConfig PcaSideConfig() {
  UegConfig c;
  c.k = 0;
  c.cutoff = 8;
  c.prefix_contexts = 4;
  return c;
}

ValueContexts& PcaLevelContext(PcaContexts& ctx, int kind, int component, int rice_bits,
                               std::span<const int32_t> levels, size_t j) {
  // Neighbouring levels are correlated (x y z of one vertex, consecutive
  // frames); measured in units of 2^rice so the class means "large for this
  // array" whatever its scale.
  uint64_t m = 0;
  if (j >= 1) m += static_cast<uint64_t>(std::abs(int64_t{levels[j - 1]}));
  if (j >= 2) m += static_cast<uint64_t>(std::abs(int64_t{levels[j - 2]}));
  const int nbr = std::min(PcaContexts::kNeighbourhoods - 1, static_cast<int>(std::bit_width(m >> rice_bits)));
  const int cls =
      std::min(PcaContexts::kComponentClasses - 1, static_cast<int>(std::bit_width(static_cast<unsigned>(component))));
  return ctx
      .levels[static_cast<size_t>((kind * PcaContexts::kComponentClasses + cls) * PcaContexts::kNeighbourhoods + nbr)];
}

}  // namespace famc
