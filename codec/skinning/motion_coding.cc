#include "codec/skinning/motion_coding.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"
#include "codec/signal/coefficient_coding.h"
#include "codec/signal/dct_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {
namespace {

Status Corrupt(const std::string& name, const std::string& what) { return CorruptStreamError(name + ": " + what); }

// Frame-0 control point i (0..3) of a cluster, coordinate `axis`.
double ControlPoint0(const ControlFrame& f, int i, int axis) {
  return f.center[axis] + (i >= 1 && i - 1 == axis ? f.extent[axis] : 0.0);
}

// Largest magnitude of a control-point coefficient level.
constexpr double kMaxAffineLevel = 1 << 30;

int IdBits(int k) { return static_cast<int>(std::bit_width(static_cast<unsigned>(k - 1))); }

// Affine chunk: control points 1..3 of a cluster may be coded as the
// difference of their levels from point 0's (motion_coding.h); flag bit
// 3k + i - 1 of cluster k, point i.
constexpr int kDiffPoints = 3;

size_t DiffFlagBytes(int k_count) { return (static_cast<size_t>(k_count) * kDiffPoints + 7) / 8; }

bool DiffFlag(std::span<const uint8_t> flags, int k, int i) {
  const size_t bit = static_cast<size_t>(k) * kDiffPoints + static_cast<size_t>(i - 1);
  return (flags[bit / 8] >> (bit % 8)) & 1;
}

// Replaces every flagged point's levels by their difference from point 0's
// (sign +1) or undoes it (sign -1); false if a result leaves int32.
bool ApplyPointDifferences(std::span<const uint8_t> flags, int sign, IntSignalBlock* q) {
  const int k_count = static_cast<int>(q->cols() / 12);
  for (int k = 0; k < k_count; ++k)
    for (int i = 1; i <= kDiffPoints; ++i) {
      if (!DiffFlag(flags, k, i)) continue;
      for (Eigen::Index t = 0; t < q->rows(); ++t)
        for (int a = 0; a < 3; ++a) {
          const int64_t x = int64_t{(*q)(t, 12 * k + 3 * i + a)} - sign * int64_t{(*q)(t, 12 * k + a)};
          if (x < INT32_MIN || x > INT32_MAX) return false;
          (*q)(t, 12 * k + 3 * i + a) = static_cast<int32_t>(x);
        }
    }
  return true;
}

// The encoder's choice: difference coding where it lowers Σ bit_width(|level|)
// (the cost proxy the spatial prediction of coefficient_coding.cc uses too).
std::vector<uint8_t> ChoosePointDifferences(const IntSignalBlock& q) {
  const int k_count = static_cast<int>(q.cols() / 12);
  std::vector<uint8_t> flags(DiffFlagBytes(k_count), 0);
  auto width = [](int64_t x) { return static_cast<int64_t>(std::bit_width(static_cast<uint64_t>(x < 0 ? -x : x))); };
  for (int k = 0; k < k_count; ++k)
    for (int i = 1; i <= kDiffPoints; ++i) {
      int64_t raw = 0, diff = 0;
      for (Eigen::Index t = 0; t < q.rows(); ++t)
        for (int a = 0; a < 3; ++a) {
          raw += width(q(t, 12 * k + 3 * i + a));
          diff += width(int64_t{q(t, 12 * k + 3 * i + a)} - q(t, 12 * k + a));
        }
      if (diff >= raw) continue;
      const size_t bit = static_cast<size_t>(k) * kDiffPoints + static_cast<size_t>(i - 1);
      flags[bit / 8] = static_cast<uint8_t>(flags[bit / 8] | (1u << (bit % 8)));
    }
  return flags;
}

// The extended affine layout (motion=rdo): byte 0 is bits | kReferencedLayout
// and K varints follow the flags, ref(k) + 1 (0: none), motion_coding.h.
constexpr uint8_t kReferencedLayout = 0x80;

// w(i, j): control point i of cluster k as an affine combination of the
// control points j of cluster r in frame 0 (beta of affine_motion.h in r's
// frame), so A^r q_i(k) = sum_j w(i, j) Q_j(r) and the same holds for the
// displacements and their DCT coefficients (linear, and the w of each row sum
// to 1).
Eigen::Matrix4d ReferenceWeights(const ControlFrame& k_frame, const ControlFrame& r_frame) {
  Eigen::Matrix4d w;
  for (int i = 0; i < 4; ++i) {
    double b0 = 1;
    for (int a = 0; a < 3; ++a) {
      const double u = (ControlPoint0(k_frame, i, a) - r_frame.center[a]) / r_frame.extent[a];
      w(i, a + 1) = u;
      b0 -= u;
    }
    w(i, 0) = b0;
  }
  return w;
}

// Coefficient (t, point i, axis a) of cluster k predicted from cluster r's
// reconstructed coefficients `rec` (F x 12K): both sides call this, in the
// same order of operations.
inline double ReferencePrediction(const SignalBlock& rec, int r, const Eigen::Matrix4d& w, Eigen::Index t, int i,
                                  int a) {
  double x = 0;
  for (int j = 0; j < 4; ++j) x += w(i, j) * rec(t, 12 * r + 3 * j + a);
  return x;
}

// The order clusters are reconstructed in: by depth in the reference forest
// (a root has depth 0), then by id. Empty when the references have a cycle
// or name a cluster outside [0, K) or the cluster itself.
std::vector<int> ReferenceOrder(const std::vector<int>& ref) {
  const int k_count = static_cast<int>(ref.size());
  std::vector<int> depth(static_cast<size_t>(k_count), -1);
  for (int k = 0; k < k_count; ++k) {
    // Walk up to a cluster of known depth; more than K steps is a cycle.
    std::vector<int> path;
    int c = k;
    while (depth[static_cast<size_t>(c)] < 0) {
      const int r = ref[static_cast<size_t>(c)];
      if (r == -1) {
        depth[static_cast<size_t>(c)] = 0;
        break;
      }
      if (r < 0 || r >= k_count || r == c || static_cast<int>(path.size()) > k_count) return {};
      path.push_back(c);
      c = r;
    }
    int d = depth[static_cast<size_t>(c)];
    for (auto it = path.rbegin(); it != path.rend(); ++it) depth[static_cast<size_t>(*it)] = ++d;
  }
  std::vector<int> order(static_cast<size_t>(k_count));
  for (int k = 0; k < k_count; ++k) order[static_cast<size_t>(k)] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return depth[static_cast<size_t>(a)] < depth[static_cast<size_t>(b)]; });
  return order;
}

// The encoder's reference forest: for each cluster the neighbour whose
// prediction lowers sum bit_width(|level|) the most (levels at the cluster's
// step, predicted from the neighbour's unquantized coefficients), kept
// greedily by gain while it joins two trees (union-find): no cycle.
std::vector<int> ChooseReferences(const SignalBlock& c, const std::vector<ControlFrame>& frames,
                                  const std::vector<double>& steps, const CsrAdjacency& adjacency) {
  const int k_count = static_cast<int>(frames.size());
  auto width = [](double level) {
    return static_cast<int64_t>(std::bit_width(static_cast<uint64_t>(std::llround(std::min(std::abs(level), 1e18)))));
  };
  struct Edge {
    int64_t gain;
    int k, r;
  };
  std::vector<Edge> edges;
  for (int k = 0; k < k_count; ++k) {
    const double inv = 1.0 / steps[static_cast<size_t>(k)];
    int64_t alone = 0;
    for (Eigen::Index t = 0; t < c.rows(); ++t)
      for (int m = 12 * k; m < 12 * k + 12; ++m) alone += width(c(t, m) * inv);
    for (const int32_t r : adjacency.of(k)) {
      const Eigen::Matrix4d w = ReferenceWeights(frames[static_cast<size_t>(k)], frames[static_cast<size_t>(r)]);
      int64_t predicted = 0;
      for (Eigen::Index t = 0; t < c.rows() && predicted < alone; ++t)
        for (int i = 0; i < 4; ++i)
          for (int a = 0; a < 3; ++a)
            predicted += width((c(t, 12 * k + 3 * i + a) - ReferencePrediction(c, r, w, t, i, a)) * inv);
      if (predicted < alone) edges.push_back({alone - predicted, k, r});
    }
  }
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.gain > b.gain; });
  std::vector<int> root(static_cast<size_t>(k_count));
  for (int k = 0; k < k_count; ++k) root[static_cast<size_t>(k)] = k;
  auto find = [&](int x) {
    while (root[static_cast<size_t>(x)] != x)
      x = root[static_cast<size_t>(x)] = root[static_cast<size_t>(root[static_cast<size_t>(x)])];
    return x;
  };
  std::vector<int> ref(static_cast<size_t>(k_count), -1);
  for (const Edge& e : edges) {
    if (ref[static_cast<size_t>(e.k)] != -1) continue;
    const int a = find(e.k), b = find(e.r);
    if (a == b) continue;
    ref[static_cast<size_t>(e.k)] = e.r;
    root[static_cast<size_t>(a)] = b;
  }
  return ref;
}

}  // namespace

StatusOr<EncodedGlobalMotion> EncodeGlobalMotion(const BarycenterTrajectory& g, int bits) {
  if (g.rows() < 1 || !g.allFinite()) return InvalidArgumentError("global motion: empty or not finite");
  if (bits < 4 || bits > 24) return InvalidArgumentError("global motion: bits outside [4, 24]");
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(static_cast<int>(g.rows())));
  SignalBlock c = g;
  RETURN_IF_ERROR(plan.Forward(c));
  ByteWriter w;
  w.PutU8(static_cast<uint8_t>(bits));
  IntSignalBlock q(c.rows(), 3);
  SignalBlock rec(c.rows(), 3);
  for (int j = 0; j < 3; ++j) {
    ASSIGN_OR_RETURN(const FamcDctQuantizer quant, FamcDctQuantizer::Fit(ComponentValues(c, j), bits));
    w.PutF64LE(quant.max_abs());
    for (Eigen::Index t = 0; t < c.rows(); ++t) {
      q(t, j) = quant.QuantizeValue(c(t, j));
      rec(t, j) = quant.DequantizeValue(q(t, j));
    }
  }
  RETURN_IF_ERROR(plan.Inverse(rec));
  w.PutBytes(EncodeCoefficients(q, DctBands(static_cast<int>(c.rows()))));
  EncodedGlobalMotion out;
  out.bytes = w.Take();
  out.decoded = rec;
  return out;
}

StatusOr<BarycenterTrajectory> DecodeGlobalMotion(std::span<const uint8_t> bytes, int num_frames,
                                                  const std::string& name) {
  ByteReader r(bytes, name);
  uint8_t bits = 0;
  RETURN_IF_ERROR(r.GetU8(&bits));
  if (bits < 4 || bits > 24) return Corrupt(name, "byte 0: bits " + std::to_string(bits) + " outside [4, 24]");
  std::vector<FamcDctQuantizer> quant;
  for (int j = 0; j < 3; ++j) {
    double m = 0;
    RETURN_IF_ERROR(r.GetF64LE(&m));
    auto q = FamcDctQuantizer::FromParameters(m, bits);
    if (!q.ok()) return Corrupt(name, "axis " + std::to_string(j) + ": " + q.status().message());
    quant.push_back(*q);
  }
  RETURN_IF_ERROR(CheckCoefficientCount(bytes, num_frames, 3, name));
  IntSignalBlock q;
  RETURN_IF_ERROR(DecodeCoefficients(bytes.subspan(r.position()), DctBands(num_frames), 3, name, &q));
  SignalBlock rec(num_frames, 3);
  for (int j = 0; j < 3; ++j)
    for (int t = 0; t < num_frames; ++t) {
      if (std::abs(int64_t{q(t, j)}) > quant[static_cast<size_t>(j)].max_level())
        return Corrupt(name, "frequency " + std::to_string(t) + ": level out of range");
      rec(t, j) = quant[static_cast<size_t>(j)].DequantizeValue(q(t, j));
    }
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(num_frames));
  RETURN_IF_ERROR(plan.Inverse(rec));
  return BarycenterTrajectory(rec);
}

std::vector<uint8_t> EncodePartition(const Partition& p) {
  ByteWriter w;
  w.PutVarint(static_cast<uint64_t>(p.num_clusters));
  const int nbits = IdBits(p.num_clusters);
  ArithmeticEncoder enc;
  ContextModel same;
  for (int v = 0; v < p.num_vertices(); ++v) {
    const int32_t id = p.cluster_of_vertex[static_cast<size_t>(v)];
    if (v > 0) {
      const bool s = id == p.cluster_of_vertex[static_cast<size_t>(v - 1)];
      enc.EncodeBin(same, s);
      if (s) continue;
    }
    enc.EncodeBypassBits(static_cast<uint32_t>(id), nbits);
  }
  w.PutBytes(enc.Finish());
  return w.Take();
}

StatusOr<Partition> DecodePartition(std::span<const uint8_t> bytes, int num_vertices, const std::string& name) {
  ByteReader r(bytes, name);
  uint64_t k = 0;
  RETURN_IF_ERROR(r.GetVarint(&k));
  if (k < 1 || k > static_cast<uint64_t>(num_vertices))
    return Corrupt(name, "cluster count " + std::to_string(k) + " outside [1, " + std::to_string(num_vertices) + "]");
  // Every vertex after the first takes at least its "same cluster" bin.
  RETURN_IF_ERROR(CheckCodedCount(int64_t{num_vertices} - 1, r.remaining(), name,
                                  "cluster ids (" + std::to_string(num_vertices) + " vertices)"));
  Partition p;
  p.num_clusters = static_cast<int>(k);
  p.cluster_of_vertex.resize(static_cast<size_t>(num_vertices));
  const int nbits = IdBits(p.num_clusters);
  ArithmeticDecoder dec(bytes.subspan(r.position()), name);
  ContextModel same;
  for (int v = 0; v < num_vertices; ++v) {
    if (v > 0 && dec.DecodeBin(same)) {
      p.cluster_of_vertex[static_cast<size_t>(v)] = p.cluster_of_vertex[static_cast<size_t>(v - 1)];
      continue;
    }
    const uint32_t id = dec.DecodeBypassBits(nbits);
    if (id >= k) {
      dec.ReportCorrupt("partition: cluster id out of range");
      break;
    }
    p.cluster_of_vertex[static_cast<size_t>(v)] = static_cast<int32_t>(id);
  }
  RETURN_IF_ERROR(dec.Finish());
  {
    Status s = p.Validate(name);
    if (!s.ok()) return CorruptStreamError(s.message());
  }
  return p;
}

StatusOr<EncodedAffine> EncodeAffineMotion(const AffineMotion& motion, const std::vector<ControlFrame>& frames,
                                           int bits, const AffineSteps* steps) {
  if (bits < 4 || bits > 24) return InvalidArgumentError("affine motion: bits outside [4, 24]");
  const int k_count = motion.num_clusters, f_count = motion.num_frames;
  if (steps) {
    if (steps->step.size() != static_cast<size_t>(k_count))
      return InvalidArgumentError("affine motion: " + std::to_string(steps->step.size()) + " steps for " +
                                  std::to_string(k_count) + " clusters");
    for (const double st : steps->step)
      if (!(std::isfinite(st) && st > 0)) return InvalidArgumentError("affine motion: a step is not finite and > 0");
    if (!(steps->rounding > 0 && steps->rounding <= 0.5))
      return InvalidArgumentError("affine motion: rounding outside (0, 0.5]");
  }
  ASSIGN_OR_RETURN(const ControlPointTrajectories points, AffineToControlPoints(motion, frames));
  SignalBlock c(f_count, 12 * k_count);
  for (int k = 0; k < k_count; ++k)
    for (int t = 0; t < f_count; ++t)
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          c(t, 12 * k + 3 * i + a) = points.point(k, t, i)[a] - ControlPoint0(frames[static_cast<size_t>(k)], i, a);
  if (!c.allFinite()) return InvalidArgumentError("affine motion: control points not finite");
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(f_count));
  RETURN_IF_ERROR(plan.Forward(c));
  ByteWriter w;
  w.PutU8(static_cast<uint8_t>(steps ? bits | kReferencedLayout : bits));
  w.PutVarint(static_cast<uint64_t>(k_count));
  IntSignalBlock q(f_count, 12 * k_count);
  SignalBlock rec(f_count, 12 * k_count);
  std::vector<double> used_steps(static_cast<size_t>(steps ? k_count : 0));
  for (int k = 0; k < k_count; ++k) {
    // One step per cluster, set by the largest AC coefficient: the DC (the
    // mean displacement) is often far larger and would otherwise make the
    // step, hence the white noise the quantization adds to every frame of
    // the prediction, several times coarser.
    const auto cols = c.middleCols(12 * k, 12);
    const double ac_max = f_count > 1 ? cols.bottomRows(f_count - 1).cwiseAbs().maxCoeff() : 0.0;
    const double all_max = cols.cwiseAbs().maxCoeff();
    const double levels = std::ldexp(1.0, bits) - 1.0;
    double step = steps ? steps->step[static_cast<size_t>(k)] : (ac_max > 0 ? ac_max : all_max) / levels;
    // Levels stay below kMaxAffineLevel in magnitude.
    if (step > 0 && all_max / step > kMaxAffineLevel) step = all_max / kMaxAffineLevel;
    w.PutF64LE(step);
    if (steps) {
      used_steps[static_cast<size_t>(k)] = step;
      continue;  // quantized below, in reference order
    }
    for (int t = 0; t < f_count; ++t)
      for (int m = 12 * k; m < 12 * k + 12; ++m) {
        q(t, m) = step > 0 ? static_cast<int32_t>(std::round(c(t, m) / step)) : 0;
        rec(t, m) = q(t, m) * step;
      }
  }
  std::vector<int> ref;
  if (steps) {
    // Dead-zone quantization, each cluster after its reference (predicted
    // from the reference's reconstruction: closed loop).
    ref = steps->cluster_adjacency && steps->cluster_adjacency->size() == k_count
              ? ChooseReferences(c, frames, used_steps, *steps->cluster_adjacency)
              : std::vector<int>(static_cast<size_t>(k_count), -1);
    const std::vector<int> order = ReferenceOrder(ref);
    if (order.empty()) return InternalError("affine motion: the chosen references have a cycle");
    const double rounding = steps->rounding;
    for (const int k : order) {
      const int r = ref[static_cast<size_t>(k)];
      const Eigen::Matrix4d wr =
          r >= 0 ? ReferenceWeights(frames[static_cast<size_t>(k)], frames[static_cast<size_t>(r)]) : Eigen::Matrix4d();
      const double step = used_steps[static_cast<size_t>(k)];
      for (int t = 0; t < f_count; ++t)
        for (int i = 0; i < 4; ++i)
          for (int a = 0; a < 3; ++a) {
            const int m = 12 * k + 3 * i + a;
            const double pred = r >= 0 ? ReferencePrediction(rec, r, wr, t, i, a) : 0.0;
            const double e = c(t, m) - pred;
            const double level = std::min(std::floor(std::abs(e) / step + rounding), kMaxAffineLevel);
            q(t, m) = static_cast<int32_t>(e < 0 ? -level : level);
            rec(t, m) = r >= 0 ? pred + q(t, m) * step : q(t, m) * step;  // as the decoder
          }
    }
  }
  RETURN_IF_ERROR(plan.Inverse(rec));
  const std::vector<uint8_t> flags = ChoosePointDifferences(q);
  if (!ApplyPointDifferences(flags, +1, &q)) return InternalError("affine motion: level difference leaves int32");
  w.PutBytes(flags);
  if (steps) {
    for (const int r : ref) w.PutVarint(static_cast<uint64_t>(r + 1));
  }
  w.PutBytes(EncodeCoefficients(q, DctBands(f_count)));
  ControlPointTrajectories decoded_points{k_count, f_count,
                                          std::vector<double>(static_cast<size_t>(12) * k_count * f_count)};
  for (int k = 0; k < k_count; ++k)
    for (int t = 0; t < f_count; ++t)
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          decoded_points.point(k, t, i)[a] =
              rec(t, 12 * k + 3 * i + a) + ControlPoint0(frames[static_cast<size_t>(k)], i, a);
  EncodedAffine out;
  out.bytes = w.Take();
  ASSIGN_OR_RETURN(out.decoded, ControlPointsToAffine(decoded_points, frames));
  return out;
}

StatusOr<AffineMotion> DecodeAffineMotion(std::span<const uint8_t> bytes, const std::vector<ControlFrame>& frames,
                                          int num_frames, const std::string& name) {
  ByteReader r(bytes, name);
  uint8_t byte0 = 0;
  RETURN_IF_ERROR(r.GetU8(&byte0));
  const bool referenced = (byte0 & kReferencedLayout) != 0;
  const int bits = byte0 & ~kReferencedLayout;
  if (bits < 4 || bits > 24) return Corrupt(name, "byte 0: bits " + std::to_string(bits) + " outside [4, 24]");
  uint64_t k = 0;
  RETURN_IF_ERROR(r.GetVarint(&k));
  if (k != frames.size())
    return Corrupt(
        name, "cluster count " + std::to_string(k) + " differs from the partition's " + std::to_string(frames.size()));
  const int k_count = static_cast<int>(k);
  std::vector<double> steps;
  for (int i = 0; i < k_count; ++i) {
    double step = 0;
    RETURN_IF_ERROR(r.GetF64LE(&step));
    if (!(std::isfinite(step) && step >= 0))
      return Corrupt(name, "cluster " + std::to_string(i) + ": step is not finite and >= 0");
    steps.push_back(step);
  }
  std::span<const uint8_t> flags;
  RETURN_IF_ERROR(r.GetSpan(DiffFlagBytes(k_count), &flags));
  if (k_count * kDiffPoints % 8 != 0 && (flags.back() >> (k_count * kDiffPoints % 8)) != 0)
    return Corrupt(
        name, "byte " + std::to_string(r.position() - 1) + ": padding bits of the point-difference flags are not zero");
  std::vector<int> ref(static_cast<size_t>(k_count), -1);
  if (referenced) {
    for (int c = 0; c < k_count; ++c) {
      uint64_t v = 0;
      RETURN_IF_ERROR(r.GetVarint(&v));
      if (v > static_cast<uint64_t>(k_count) || v == static_cast<uint64_t>(c) + 1)
        return Corrupt(name, "cluster " + std::to_string(c) + ": reference " + std::to_string(v) +
                                 " is not 0 (none) or another cluster's id + 1 in [1, " + std::to_string(k_count) +
                                 "]");
      ref[static_cast<size_t>(c)] = static_cast<int>(v) - 1;
    }
  }
  const std::vector<int> order = ReferenceOrder(ref);
  if (order.empty()) return Corrupt(name, "the cluster references form a cycle");
  RETURN_IF_ERROR(CheckCoefficientCount(bytes, num_frames, 12 * int64_t{k_count}, name));
  IntSignalBlock q;
  RETURN_IF_ERROR(DecodeCoefficients(bytes.subspan(r.position()), DctBands(num_frames), 12 * k_count, name, &q));
  if (!ApplyPointDifferences(flags, -1, &q)) return Corrupt(name, "control-point level outside int32");
  SignalBlock rec(num_frames, 12 * k_count);
  for (const int c : order) {
    const int rc = ref[static_cast<size_t>(c)];
    const Eigen::Matrix4d wr =
        rc >= 0 ? ReferenceWeights(frames[static_cast<size_t>(c)], frames[static_cast<size_t>(rc)]) : Eigen::Matrix4d();
    for (int t = 0; t < num_frames; ++t)
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a) {
          const int m = 12 * c + 3 * i + a;
          if (std::abs(int64_t{q(t, m)}) > kMaxAffineLevel)
            return Corrupt(name, "cluster " + std::to_string(c) + ": level out of range");
          // An unreferenced cluster's value is the level times its step, as
          // in the standard's layout (no +0.0 that would turn a -0.0 into +0.0).
          const double value = q(t, m) * steps[static_cast<size_t>(c)];
          rec(t, m) = rc >= 0 ? ReferencePrediction(rec, rc, wr, t, i, a) + value : value;
        }
  }
  if (!rec.allFinite()) return Corrupt(name, "the cluster references give a coefficient that is not finite");
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(num_frames));
  RETURN_IF_ERROR(plan.Inverse(rec));
  ControlPointTrajectories pts{k_count, num_frames,
                               std::vector<double>(static_cast<size_t>(12) * k_count * num_frames)};
  for (int c = 0; c < k_count; ++c)
    for (int t = 0; t < num_frames; ++t)
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          pts.point(c, t, i)[a] = rec(t, 12 * c + 3 * i + a) + ControlPoint0(frames[static_cast<size_t>(c)], i, a);
  auto motion = ControlPointsToAffine(pts, frames);
  if (!motion.ok()) return Corrupt(name, motion.status().message());
  {
    Status s = motion->Validate(name);
    if (!s.ok()) return CorruptStreamError(s.message());
  }
  return motion;
}

namespace {

UegConfig WeightConfig(int k) {
  UegConfig c;
  c.k = static_cast<uint32_t>(k);
  c.cutoff = 4;
  c.prefix_contexts = 4;
  return c;
}

// The code a weight of `w` would get (the prediction of a code).
int64_t PredictedCode(const QuantizedWeights& q, double w) {
  const double step = q.step();
  if (!(step > 0)) return 0;
  const double levels = std::ldexp(1.0, q.bits) - 1.0;
  return static_cast<int64_t>(std::clamp(std::round((w - q.min_weight) / step), 0.0, levels));
}

}  // namespace

StatusOr<EncodedWeights> EncodeWeights(const SkinningWeights& weights, const Partition& partition,
                                       const CsrAdjacency& cluster_adjacency, int bits) {
  const int v_count = weights.num_vertices();
  std::vector<uint8_t> blended(static_cast<size_t>(v_count));
  for (int v = 0; v < v_count; ++v) blended[static_cast<size_t>(v)] = weights.blended(v) ? 1 : 0;
  ASSIGN_OR_RETURN(SkinningWeights layout, MakeWeightLayout(partition, cluster_adjacency, blended));
  if (layout.clusters != weights.clusters || layout.offsets != weights.offsets)
    return InternalError("weights coding: the solved weights do not follow MakeWeightLayout");
  ASSIGN_OR_RETURN(const QuantizedWeights q, QuantizeWeights(weights, bits));
  // Residuals of the codes from their predictions (1.0 for the own cluster,
  // 0.0 for a neighbour); k from their mean magnitude.
  std::vector<int64_t> diff;
  size_t ci = 0;
  for (int v = 0; v < v_count; ++v) {
    if (!weights.blended(v)) continue;
    for (int e = 0; e < weights.count(v); ++e, ++ci)
      diff.push_back(int64_t{q.codes[ci]} - PredictedCode(q, e == 0 ? 1.0 : 0.0));
  }
  double mean = 0;
  for (int64_t d : diff) mean += std::abs(static_cast<double>(d));
  if (!diff.empty()) mean /= static_cast<double>(diff.size());
  const int k = std::clamp(mean > 2 ? static_cast<int>(std::floor(std::log2(mean))) - 1 : 0, 0, 30);
  ByteWriter w;
  w.PutU8(static_cast<uint8_t>(q.bits));
  w.PutF32LE(static_cast<float>(q.min_weight));
  w.PutF32LE(static_cast<float>(q.max_weight));
  w.PutU8(static_cast<uint8_t>(k));
  ArithmeticEncoder enc;
  ContextModel flag_ctx[2];
  for (int v = 0; v < v_count; ++v)
    enc.EncodeBin(flag_ctx[v > 0 ? blended[static_cast<size_t>(v - 1)] : 0], blended[static_cast<size_t>(v)] != 0);
  ValueContexts code_ctx[2];
  const UegConfig cfg = WeightConfig(k);
  ci = 0;
  for (int v = 0; v < v_count; ++v) {
    if (!weights.blended(v)) continue;
    for (int e = 0; e < weights.count(v); ++e, ++ci)
      EncodeSigned(enc, code_ctx[e == 0 ? 0 : 1], cfg, static_cast<int32_t>(diff[ci]));
  }
  w.PutBytes(enc.Finish());
  EncodedWeights out;
  out.bytes = w.Take();
  ASSIGN_OR_RETURN(out.decoded, DequantizeWeights(layout, q));
  return out;
}

StatusOr<SkinningWeights> DecodeWeights(std::span<const uint8_t> bytes, const Partition& partition,
                                        const CsrAdjacency& cluster_adjacency, const std::string& name) {
  ByteReader r(bytes, name);
  uint8_t bits = 0, k = 0;
  float lo = 0, hi = 0;
  RETURN_IF_ERROR(r.GetU8(&bits));
  RETURN_IF_ERROR(r.GetF32LE(&lo));
  RETURN_IF_ERROR(r.GetF32LE(&hi));
  RETURN_IF_ERROR(r.GetU8(&k));
  if (bits < 1 || bits > 31) return Corrupt(name, "byte 0: weight bits " + std::to_string(bits) + " outside [1, 31]");
  if (k > 30) return Corrupt(name, "byte 9: UEG order " + std::to_string(k) + " above 30");
  QuantizedWeights q;
  q.bits = bits;
  q.min_weight = lo;
  q.max_weight = hi;
  {
    Status s = q.Validate(name);
    if (!s.ok()) return CorruptStreamError(s.message());
  }
  const int v_count = partition.num_vertices();
  // One "blended" bin per vertex, before the flags are allocated.
  RETURN_IF_ERROR(
      CheckCodedCount(v_count, r.remaining(), name, "blend flags (" + std::to_string(v_count) + " vertices)"));
  ArithmeticDecoder dec(bytes.subspan(r.position()), name);
  ContextModel flag_ctx[2];
  std::vector<uint8_t> blended(static_cast<size_t>(v_count));
  for (int v = 0; v < v_count; ++v)
    blended[static_cast<size_t>(v)] = dec.DecodeBin(flag_ctx[v > 0 ? blended[static_cast<size_t>(v - 1)] : 0]) ? 1 : 0;
  ASSIGN_OR_RETURN(SkinningWeights layout, MakeWeightLayout(partition, cluster_adjacency, blended));
  ValueContexts code_ctx[2];
  const UegConfig cfg = WeightConfig(k);
  const int64_t max_code = (int64_t{1} << bits) - 1;
  for (int v = 0; v < v_count && !dec.overrun(); ++v) {
    if (!blended[static_cast<size_t>(v)]) continue;
    for (int e = 0; e < layout.count(v); ++e) {
      const int64_t code =
          int64_t{DecodeSigned(dec, code_ctx[e == 0 ? 0 : 1], cfg)} + PredictedCode(q, e == 0 ? 1.0 : 0.0);
      if (code < 0 || code > max_code) {
        dec.ReportCorrupt("weights: code out of range");
        break;
      }
      q.codes.push_back(static_cast<uint32_t>(code));
    }
  }
  RETURN_IF_ERROR(dec.Finish());
  auto w = DequantizeWeights(layout, q);
  if (!w.ok()) return Corrupt(name, w.status().message());
  return w;
}

}  // namespace famc
