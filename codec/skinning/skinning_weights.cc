#include "codec/skinning/skinning_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/QR>

namespace famc {

Status SkinningWeightOptions::Validate() const {
  if (!(ratio_weights >= 0.0 && ratio_weights <= 1.0)) {
    return InvalidArgumentError("skinning weights: ratio_weights " + std::to_string(ratio_weights) +
                                " must be in [0, 1]");
  }
  if (!(weight_ridge >= 0.0 && weight_ridge < 1.0)) {
    return InvalidArgumentError("skinning weights: weight_ridge " + std::to_string(weight_ridge) +
                                " must be in [0, 1)");
  }
  return Status::Ok();
}

Status SkinningWeights::Validate(const std::string& what, int num_clusters) const {
  if (offsets.size() < 2 || offsets[0] != 0 || static_cast<size_t>(offsets.back()) != clusters.size() ||
      clusters.size() != weights.size()) {
    return InvalidArgumentError(what + ": inconsistent skinning weight arrays");
  }
  for (int v = 0; v < num_vertices(); ++v) {
    if (count(v) < 1) {
      return InvalidArgumentError(what + ": vertex " + std::to_string(v) + " has no weight");
    }
    for (int i = offsets[v]; i < offsets[v + 1]; ++i) {
      if (clusters[i] < 0 || clusters[i] >= num_clusters || !std::isfinite(weights[i])) {
        return InvalidArgumentError(what + ": vertex " + std::to_string(v) + ": bad entry (cluster " +
                                    std::to_string(clusters[i]) + ")");
      }
    }
  }
  return Status::Ok();
}

SkinningWeights HardAssignmentWeights(const Partition& partition) {
  SkinningWeights w;
  const int nv = partition.num_vertices();
  w.offsets.resize(static_cast<size_t>(nv) + 1);
  for (int v = 0; v <= nv; ++v) w.offsets[v] = v;
  w.clusters = partition.cluster_of_vertex;
  w.weights.assign(static_cast<size_t>(nv), 1.0);
  return w;
}

StatusOr<SkinningWeights> MakeWeightLayout(const Partition& partition, const CsrAdjacency& cluster_adjacency,
                                           const std::vector<uint8_t>& blended) {
  const int nv = partition.num_vertices();
  if (static_cast<int>(blended.size()) != nv || cluster_adjacency.size() != partition.num_clusters) {
    return InvalidArgumentError("skinning layout: " + std::to_string(blended.size()) +
                                " flags and a cluster adjacency of " + std::to_string(cluster_adjacency.size()) +
                                " for " + std::to_string(nv) + " vertices, " + std::to_string(partition.num_clusters) +
                                " clusters");
  }
  SkinningWeights w;
  w.offsets.reserve(static_cast<size_t>(nv) + 1);
  w.offsets.push_back(0);
  for (int v = 0; v < nv; ++v) {
    const int32_t k = partition.cluster_of_vertex[v];
    w.clusters.push_back(k);
    w.weights.push_back(blended[v] ? 0.0 : 1.0);
    if (blended[v]) {
      for (int32_t j : cluster_adjacency.of(k)) {
        w.clusters.push_back(j);
        w.weights.push_back(0.0);
      }
    }
    w.offsets.push_back(static_cast<int32_t>(w.clusters.size()));
  }
  return w;
}

StatusOr<SkinningWeights> ComputeSkinningWeights(ConstVertexPositionsRef frame0, const Animation& target,
                                                 const Partition& partition, const CsrAdjacency& cluster_adjacency,
                                                 const AffineMotion& motion, const SkinningWeightOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(partition.Validate("skinning weights"));
  RETURN_IF_ERROR(motion.Validate("skinning weights"));
  const int nv = partition.num_vertices();
  const int nf = target.num_frames();
  if (frame0.rows() != nv || target.num_vertices() != nv || motion.num_frames != nf ||
      motion.num_clusters != partition.num_clusters || cluster_adjacency.size() != partition.num_clusters) {
    return InvalidArgumentError("skinning weights: sizes disagree (frame 0 " + std::to_string(frame0.rows()) +
                                " vertices, target " + std::to_string(target.num_vertices()) + " x " +
                                std::to_string(nf) + " frames, partition " + std::to_string(nv) + " vertices, motion " +
                                std::to_string(motion.num_clusters) + " x " + std::to_string(motion.num_frames) + ")");
  }
  // Solve every vertex with its full candidate list first; pruning needs the
  // largest gain over all vertices, so the layout is decided afterwards.
  std::vector<uint8_t> all(static_cast<size_t>(nv), 1);
  ASSIGN_OR_RETURN(SkinningWeights full, MakeWeightLayout(partition, cluster_adjacency, all));
  std::vector<double> gain(static_cast<size_t>(nv), 0.0);

#pragma omp parallel
  {
    // Per-thread scratch, reused across vertices (no allocation per vertex).
    std::vector<double> y;  // 3F x J predictions of the candidates, column-major
#pragma omp for schedule(dynamic, 32)
    for (int v = 0; v < nv; ++v) {
      const int j_count = full.count(v);
      if (j_count < 2) continue;
      const int32_t* cand = full.clusters.data() + full.offsets[v];
      const Eigen::Vector3d p0 = frame0.row(v).transpose();
      y.resize(static_cast<size_t>(3) * nf * j_count);
      Eigen::Map<Eigen::MatrixXd> ym(y.data(), 3 * nf, j_count);
      Eigen::VectorXd x(3 * nf);
      for (int j = 0; j < j_count; ++j) {
        for (int t = 0; t < nf; ++t) {
          const auto a = motion.transform(cand[j], t);
          ym.block<3, 1>(3 * t, j) = a.leftCols<3>() * p0 + a.col(3);
        }
      }
      for (int t = 0; t < nf; ++t) x.segment<3>(3 * t) = target.vertex(t, v);
      const Eigen::MatrixXd normal = ym.transpose() * ym;
      Eigen::VectorXd rhs = ym.transpose() * x;
      Eigen::MatrixXd reg = normal;
      const double mu = options.weight_ridge * normal.trace() / j_count;
      reg.diagonal().array() += mu;
      rhs[0] += mu;  // pull towards w = e_0 (the own cluster)
      // LDLT is enough for the SPD regularised system; the pseudo-inverse is
      // the fallback for weight_ridge = 0 with coinciding candidate transforms.
      Eigen::VectorXd w = reg.ldlt().solve(rhs);
      if (!w.allFinite()) w = reg.completeOrthogonalDecomposition().solve(rhs);
      // Errors from the residuals themselves, not from the expanded normal
      // equations, which would cancel catastrophically (|x|^2 >> error).
      const double hard = (ym.col(0) - x).squaredNorm();
      const double blend = w.allFinite() ? (ym * w - x).squaredNorm() : hard;
      if (blend < hard) {
        gain[v] = hard - blend;
        for (int j = 0; j < j_count; ++j) full.weights[full.offsets[v] + j] = w[j];
      }
    }
  }

  // ratioWeights pruning (ref): relative to the best gain of the whole mesh.
  const double max_gain = *std::max_element(gain.begin(), gain.end());
  std::vector<uint8_t> blended(static_cast<size_t>(nv), 0);
  for (int v = 0; v < nv; ++v) {
    blended[v] = max_gain > 0.0 && gain[v] > options.ratio_weights * max_gain ? 1 : 0;
  }
  ASSIGN_OR_RETURN(SkinningWeights out, MakeWeightLayout(partition, cluster_adjacency, blended));
  for (int v = 0; v < nv; ++v) {
    if (!blended[v]) continue;
    std::copy_n(full.weights.begin() + full.offsets[v], out.count(v), out.weights.begin() + out.offsets[v]);
  }
  return out;
}

double QuantizedWeights::step() const {
  if (!(max_weight > min_weight) || bits < 1 || bits > 31) return 0.0;
  return (max_weight - min_weight) / static_cast<double>((uint32_t{1} << bits) - 1);
}

Status QuantizedWeights::Validate(const std::string& what) const {
  if (bits < 1 || bits > 31) {
    return InvalidArgumentError(what + ": weight bits " + std::to_string(bits) + " not in [1, 31]");
  }
  if (!std::isfinite(min_weight) || !std::isfinite(max_weight) || max_weight < min_weight) {
    return InvalidArgumentError(what + ": bad weight range [" + std::to_string(min_weight) + ", " +
                                std::to_string(max_weight) + "]");
  }
  const uint32_t limit = uint32_t{1} << bits;
  for (size_t i = 0; i < codes.size(); ++i) {
    if (codes[i] >= limit) {
      return InvalidArgumentError(what + ": weight code " + std::to_string(i) + " = " + std::to_string(codes[i]) +
                                  " needs more than " + std::to_string(bits) + " bits");
    }
  }
  return Status::Ok();
}

namespace {
// Rounds to a float32 value at or below (down) / at or above (up) x.
double FloatDown(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
double FloatUp(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
}  // namespace

StatusOr<QuantizedWeights> QuantizeWeights(const SkinningWeights& weights, int bits) {
  if (bits < 1 || bits > 31) {
    return InvalidArgumentError("weight quantizer: bits " + std::to_string(bits) + " not in [1, 31]");
  }
  QuantizedWeights q;
  q.bits = bits;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int v = 0; v < weights.num_vertices(); ++v) {
    if (!weights.blended(v)) continue;
    for (double w : weights.weights_of(v)) {
      if (!std::isfinite(w)) {
        return InvalidArgumentError("weight quantizer: vertex " + std::to_string(v) + ": non-finite weight");
      }
      lo = std::min(lo, w);
      hi = std::max(hi, w);
    }
  }
  if (lo > hi) return q;  // nothing blended
  // float32 bounds: the coder can store them in 4 bytes and both sides still
  // dequantize from the very same doubles.
  q.min_weight = FloatDown(lo);
  q.max_weight = FloatUp(hi);
  const double step = q.step();
  const uint32_t top = (uint32_t{1} << bits) - 1;
  for (int v = 0; v < weights.num_vertices(); ++v) {
    if (!weights.blended(v)) continue;
    for (double w : weights.weights_of(v)) {
      // Clamp guards the top code against rounding of (max - min) / step.
      const double c = step > 0.0 ? std::round((w - q.min_weight) / step) : 0.0;
      q.codes.push_back(static_cast<uint32_t>(std::clamp(c, 0.0, static_cast<double>(top))));
    }
  }
  return q;
}

StatusOr<SkinningWeights> DequantizeWeights(const SkinningWeights& layout, const QuantizedWeights& quantized) {
  RETURN_IF_ERROR(quantized.Validate("weight dequantizer"));
  SkinningWeights out = layout;
  size_t next = 0;
  for (int v = 0; v < out.num_vertices(); ++v) {
    if (!out.blended(v)) {
      out.weights[out.offsets[v]] = 1.0;
      continue;
    }
    for (int i = out.offsets[v]; i < out.offsets[v + 1]; ++i) {
      if (next >= quantized.codes.size()) {
        return InvalidArgumentError("weight dequantizer: " + std::to_string(quantized.codes.size()) +
                                    " codes, the layout needs more (vertex " + std::to_string(v) + ")");
      }
      out.weights[i] = quantized.Dequantize(quantized.codes[next++]);
    }
  }
  if (next != quantized.codes.size()) {
    return InvalidArgumentError("weight dequantizer: " + std::to_string(quantized.codes.size()) + " codes for " +
                                std::to_string(next) + " blended weights");
  }
  return out;
}

}  // namespace famc
