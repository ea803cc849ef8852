#include "codec/residual/pca_shared.h"

#include <algorithm>
#include <bit>
#include <cstdlib>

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

void ReconstructPcaCluster(const PcaClusterCode& code, std::span<const int> columns, SignalBlock* out) {
  const Eigen::Index rows = out->rows();
  const size_t d = columns.size();
  // Dequantized factors, then a plain ordered sum: the same operations in the
  // same order on both sides, whatever the compiler does with Eigen products.
  std::vector<double> eig(d), acc(d);
  std::vector<std::vector<double>> basis, coef;
  for (const PcaComponentCode& c : code.components) {
    const DeadZoneQuantizer qe = PcaQuantizer(c.eigen_step), qc = PcaQuantizer(c.coef_step);
    basis.emplace_back(d);
    coef.emplace_back(static_cast<size_t>(rows));
    for (size_t i = 0; i < d; ++i) basis.back()[i] = qe.DequantizeValue(c.eigen_levels[i]);
    for (Eigen::Index t = 0; t < rows; ++t)
      coef.back()[static_cast<size_t>(t)] = qc.DequantizeValue(c.coef_levels[static_cast<size_t>(t)]);
  }
  for (Eigen::Index t = 0; t < rows; ++t) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (size_t i = 0; i < basis.size(); ++i) {
      const double a = coef[i][static_cast<size_t>(t)];
      if (a == 0.0) continue;
      const std::vector<double>& b = basis[i];
      for (size_t c = 0; c < d; ++c) acc[c] += a * b[c];
    }
    for (size_t c = 0; c < d; ++c) (*out)(t, columns[c]) = acc[c];
  }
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
