#include "codec/baselines/kg_pca_encoder.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"
#include "codec/linalg/pca_decomposition.h"

namespace famc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// round(x / step); sets *overflow (never clears it) when the level would
// leave [−kKgPcaMaxLevel, kKgPcaMaxLevel].
int64_t Quantize(double x, double step, bool* overflow) {
  const double l = std::round(x / step);
  if (!(std::abs(l) <= static_cast<double>(kKgPcaMaxLevel))) {
    *overflow = true;
    return 0;
  }
  return static_cast<int64_t>(l);
}

// Plain loops in the hot paths: fixed summation order, and fast in Debug
// builds too (the tests run there).
double Dot(const double* a, const double* b, Eigen::Index n) {
  double s = 0;
  for (Eigen::Index k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

// rows · rowsᵀ (lower triangle filled). Each entry is one dot product in a
// fixed order, so the result does not depend on the thread count (Eigen's
// own parallel GEMM picks its blocking from it).
Eigen::MatrixXd LowerGram(const RowMatrix& rows) {
  const Eigen::Index m = rows.rows();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, m);
  const Eigen::Index len = rows.cols();
#pragma omp parallel for schedule(dynamic, 4)
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) g(i, j) = Dot(rows.row(i).data(), rows.row(j).data(), len);
  return g;
}

// The principal directions of the centred N x D matrix y: eigenvalues
// (descending, >= 0: the squared singular values s_i²) and the first
// `wanted` unit basis vectors (rows), through the smaller Gram matrix
// (codec/linalg/pca_decomposition.h SolveGram).
struct Principal {
  Eigen::VectorXd eigenvalues;
  RowMatrix basis;  // wanted x D
  int rank = 0;     // s_i > kPcaRankTolerance · s_0
};

StatusOr<Principal> EigenDecompose(const RowMatrix& y, Eigen::MatrixXd* vectors, bool* temporal_side) {
  *temporal_side = y.rows() <= y.cols();
  const Eigen::MatrixXd g = *temporal_side ? LowerGram(y) : LowerGram(RowMatrix(y.transpose()));
  ASSIGN_OR_RETURN(GramEigen eig, SolveGram(g));
  Principal p;
  p.eigenvalues = std::move(eig.eigenvalues);
  p.rank = eig.rank;
  *vectors = std::move(eig.vectors);
  return p;
}

void ComputeBasis(const RowMatrix& y, const Eigen::MatrixXd& vectors, bool temporal_side, int wanted, Principal* p) {
  const Eigen::Index n = y.rows(), d = y.cols();
  p->basis = RowMatrix::Zero(wanted, d);
  if (temporal_side) {
    // b_i = yᵀ u_i / s_i, accumulated over frames in order, per column block.
    constexpr Eigen::Index kBlock = 256;
#pragma omp parallel for schedule(static)
    for (Eigen::Index j0 = 0; j0 < d; j0 += kBlock) {
      const Eigen::Index w = std::min(kBlock, d - j0);
      for (int i = 0; i < wanted; ++i) {
        double* dst = p->basis.row(i).data() + j0;
        for (Eigen::Index t = 0; t < n; ++t) {
          const double u = vectors(t, i);
          const double* src = y.row(t).data() + j0;
          for (Eigen::Index j = 0; j < w; ++j) dst[j] += u * src[j];
        }
      }
    }
    for (int i = 0; i < wanted; ++i) p->basis.row(i) /= std::sqrt(p->eigenvalues(i));
  } else {
    for (int i = 0; i < wanted; ++i) p->basis.row(i) = vectors.col(i).transpose();
  }
  for (int i = 0; i < wanted; ++i)
    if (NeedsSignFlip(p->basis.row(i))) p->basis.row(i) *= -1.0;
}

// LPC coefficients of order m for series c (least squares over every
// sample, earlier samples 0), as integers / 2^12.
std::vector<int32_t> FitLpc(std::span<const double> c, int order) {
  std::vector<int32_t> out(order, 0);
  if (order == 0) return out;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(order, order);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(order);
  const int n = static_cast<int>(c.size());
  for (int t = 1; t < n; ++t)
    for (int a = 0; a < order && a < t; ++a) {
      rhs(a) += c[t] * c[t - 1 - a];
      for (int b = 0; b < order && b < t; ++b) r(a, b) += c[t - 1 - a] * c[t - 1 - b];
    }
  r.diagonal().array() += 1e-12 * (r.trace() + 1e-300);
  const Eigen::VectorXd a = r.ldlt().solve(rhs);
  for (int k = 0; k < order; ++k) {
    const double v = std::round(std::ldexp(a(k), kKgPcaLpcFracBits));
    out[k] = std::isfinite(v) ? static_cast<int32_t>(std::clamp<double>(v, -kKgPcaMaxLpc, kKgPcaMaxLpc)) : 0;
  }
  return out;
}

// Every |value| <= kKgPcaMaxLevel (what the decoder accepts).
bool Fits(std::span<const int64_t> series) {
  return std::all_of(series.begin(), series.end(), [](int64_t v) { return std::abs(v) <= kKgPcaMaxLevel; });
}

// A rough bit count of a level series, to choose between two codings of it.
double CostProxy(std::span<const int64_t> levels) {
  double bits = 0;
  for (int64_t v : levels) bits += std::log2(1.0 + static_cast<double>(std::abs(v)));
  return bits;
}

Status TooFine(int q, const char* what) {
  return InvalidArgumentError("kg-pca: q = " + std::to_string(q) + " too fine for this sequence: a " + what +
                              " level exceeds 2^30");
}

// An arithmetic stream with its u32 length (a cut payload then fails the
// length check even where the arithmetic decoder could not tell).
void PutStream(ByteWriter& w, std::span<const uint8_t> stream) {
  w.PutU32LE(static_cast<uint32_t>(stream.size()));
  w.PutBytes(stream);
}

}  // namespace

StatusOr<BaselineEncoded> EncodeKgPca(const Animation& animation, const KgPcaOptions& options, KgPcaStats* stats) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(CheckBaselineSize(animation, "kg-pca"));
  if (!animation.positions().allFinite()) return InvalidArgumentError("kg-pca: the animation has non-finite positions");
  const int f_count = animation.num_frames(), v_count = animation.num_vertices();
  const int n = f_count - 1, d = 3 * v_count;
  const BoundingBox box0 = animation.FrameBoundingBox(0);
  double diag = box0.Diagonal();
  if (!(diag > 0)) diag = animation.BoundingBoxAllFrames().Diagonal();
  if (!(diag > 0) || !std::isfinite(diag)) diag = 1.0;
  const double step_q = std::ldexp(diag, -options.q);

  BaselineEncoded out;
  out.reconstruction = Animation(f_count, v_count);
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();
  out.connectivity = EncodeConnectivity(animation.triangles());
  ASSIGN_OR_RETURN(const CsrAdjacency adjacency, BuildVertexAdjacency(animation.triangles(), v_count));

  // Frame 0: the Δ_q grid of its own box.
  bool overflow = false;
  std::vector<int64_t> k0(d);
  double* x0 = out.reconstruction.frame(0).data();
  for (int j = 0; j < d; ++j) {
    k0[j] = Quantize(animation.positions()(0, j) - box0.min[j % 3], step_q, &overflow);
    x0[j] = KgPcaSample(box0.min[j % 3], k0[j], step_q);
  }
  if (overflow) return TooFine(options.q, "frame-0");
  {
    ByteWriter w;
    for (int c = 0; c < 3; ++c) w.PutF64LE(box0.min[c]);
    w.PutF64LE(step_q);
    ArithmeticEncoder enc;
    KgPcaContexts ctx;
    const std::vector<int64_t> series = MeshDeltas(k0, adjacency);
    if (!Fits(series)) return TooFine(options.q, "frame-0");
    EncodeKgPcaSeries(enc, ctx, KgPcaContexts::kFrame0, series);
    PutStream(w, enc.Finish());
    out.frame0 = w.Take();
  }
  if (stats) *stats = KgPcaStats{};
  if (n == 0) return out;

  // Frames 1..F−1, centred on their mean, and their principal directions.
  RowMatrix y = animation.positions().bottomRows(n);
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(d);
  for (int t = 0; t < n; ++t) mean += y.row(t);
  mean /= static_cast<double>(n);
  for (int t = 0; t < n; ++t) y.row(t) -= mean;
  Eigen::MatrixXd vectors;
  bool temporal_side = false;
  ASSIGN_OR_RETURN(Principal pca, EigenDecompose(y, &vectors, &temporal_side));
  const int m_count = static_cast<int>(pca.eigenvalues.size());
  std::vector<double> tail(m_count + 1, 0.0);  // tail[i] = Σ_{k>=i} s_k²
  for (int i = m_count - 1; i >= 0; --i) tail[i] = tail[i + 1] + pca.eigenvalues(i);
  const double budget = static_cast<double>(n) * d * step_q * step_q / 12.0;
  int r = 0;
  if (options.r > 0) {
    r = std::min(options.r, pca.rank);
  } else {
    while (r < pca.rank && tail[r] > kKgPcaTruncationShare * budget) ++r;
  }
  ComputeBasis(y, vectors, temporal_side, r, &pca);
  const double step_c =
      step_q * std::sqrt((1 - kKgPcaTruncationShare) * n * d / (std::max(r, 1) * (static_cast<double>(n) + d)));
  const double step_m = KgPcaMeanStep(step_c, n);

  // The mean shape: both modes, the smaller arithmetic stream wins.
  std::vector<double> mean_hat(d);
  std::vector<uint8_t> mean_stream;
  int mean_mode = -1;  // none fits yet
  for (uint8_t mode : {uint8_t{0}, uint8_t{1}}) {
    std::vector<int64_t> k(d);
    std::vector<double> hat(d);
    bool mode_overflow = false;
    for (int j = 0; j < d; ++j) {
      const double origin = mode == 0 ? box0.min[j % 3] : x0[j];
      k[j] = Quantize(mean(j) - origin, step_m, &mode_overflow);
      hat[j] = KgPcaSample(origin, k[j], step_m);
    }
    const std::vector<int64_t> series = mode == 0 ? MeshDeltas(k, adjacency) : k;
    if (mode_overflow || !Fits(series)) continue;
    ArithmeticEncoder enc;
    KgPcaContexts ctx;
    EncodeKgPcaSeries(enc, ctx, KgPcaContexts::kMean, series);
    std::vector<uint8_t> bytes = enc.Finish();
    if (mean_mode < 0 || bytes.size() < mean_stream.size()) {
      mean_stream = std::move(bytes);
      mean_hat = std::move(hat);
      mean_mode = mode;
    }
  }
  if (mean_mode < 0) return TooFine(options.q, "mean-shape");

  // Quantized basis: vector i at Δ_c / s_i on the 2^(g/8) grid. g is kept
  // >= −232 so that a unit vector's levels stay below 2^29.
  std::vector<int> g(r);
  std::vector<std::vector<int64_t>> basis_levels(r, std::vector<int64_t>(d));
  RowMatrix basis_hat(r, d);
  for (int i = 0; i < r; ++i) {
    const double ideal = kKgPcaStepsPerOctave * std::log2(step_c / std::sqrt(pca.eigenvalues(i)));
    g[i] = static_cast<int>(std::clamp(std::round(ideal), -232.0, static_cast<double>(kKgPcaMaxStepIndex)));
    const double step = KgPcaBasisStep(g[i]);
    for (int j = 0; j < d; ++j) {
      basis_levels[i][j] = Quantize(pca.basis(i, j), step, &overflow);
      basis_hat(i, j) = KgPcaSample(0.0, basis_levels[i][j], step);
    }
  }

  // Least-squares coefficients on the quantized basis, of the frames minus
  // the quantized mean: c(t) = (B̂B̂ᵀ)⁻¹ B̂ (x_t − M̂).
  const Eigen::Map<const Eigen::RowVectorXd> mean_hat_row(mean_hat.data(), d);
  RowMatrix coefs(r, n);  // row i = c_i(1..F−1)
  if (r > 0) {
    Eigen::MatrixXd gb = LowerGram(basis_hat);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(gb.selfadjointView<Eigen::Lower>());
#pragma omp parallel for schedule(static)
    for (int t = 0; t < n; ++t) {
      const Eigen::RowVectorXd row = animation.positions().row(t + 1) - mean_hat_row;
      Eigen::VectorXd p(r);
      for (int i = 0; i < r; ++i) p(i) = Dot(row.data(), basis_hat.row(i).data(), d);
      coefs.col(t) = ldlt.solve(p);
    }
  }

  // Closed-loop LPC per component: prediction from the decoded past.
  std::vector<std::vector<int32_t>> lpc(r);
  std::vector<std::vector<int64_t>> coef_levels(r, std::vector<int64_t>(n));
  std::vector<double> coefs_hat(static_cast<size_t>(r) * n);
  bool lpc_overflow = false;
#pragma omp parallel for schedule(static) reduction(|| : lpc_overflow)
  for (int i = 0; i < r; ++i) {
    const std::span<const double> c(coefs.row(i).data(), n);
    lpc[i] = FitLpc(c, options.order);
    double* hat = coefs_hat.data() + static_cast<size_t>(i) * n;
    bool local = false;
    for (int t = 0; t < n; ++t) {
      const double pred = KgPcaPredict(hat, t, lpc[i]);
      coef_levels[i][t] = Quantize(c[t] - pred, step_c, &local);
      hat[t] = KgPcaSample(pred, coef_levels[i][t], step_c);
    }
    lpc_overflow = lpc_overflow || local;
  }
  if (overflow || lpc_overflow) return TooFine(options.q, "basis or coefficient");
  KgPcaReconstruct(mean_hat, std::span(basis_hat.data(), basis_hat.size()), coefs_hat, n, d, r,
                   out.reconstruction.mutable_positions().row(1).data());

  ByteWriter w;
  w.PutF64LE(step_c);
  w.PutU32LE(static_cast<uint32_t>(r));
  w.PutU8(static_cast<uint8_t>(options.order));
  w.PutU8(static_cast<uint8_t>(mean_mode));
  PutStream(w, mean_stream);
  ArithmeticEncoder enc;
  KgPcaContexts ctx;
  int previous_g = 0;
  for (int i = 0; i < r; ++i) {
    EncodeSigned(enc, ctx.step, KgPcaUeg(0), g[i] - previous_g);
    previous_g = g[i];
    for (int32_t a : lpc[i]) EncodeSigned(enc, ctx.lpc, KgPcaUeg(8), a);
    const std::vector<int64_t> deltas = MeshDeltas(basis_levels[i], adjacency);
    const bool differenced = Fits(deltas) && CostProxy(deltas) < CostProxy(basis_levels[i]);
    enc.EncodeBin(ctx.basis_delta, differenced);
    if (differenced)
      EncodeKgPcaSeries(enc, ctx, KgPcaKind(KgPcaContexts::kBasisDelta, i), deltas);
    else
      EncodeKgPcaSeries(enc, ctx, KgPcaKind(KgPcaContexts::kBasis, i), basis_levels[i]);
    EncodeKgPcaSeries(enc, ctx, KgPcaKind(KgPcaContexts::kCoef, i), coef_levels[i]);
  }
  PutStream(w, enc.Finish());
  out.residual = w.Take();
  if (stats) {
    stats->components = r;
    stats->rank = pca.rank;
    stats->truncation_sq = tail[r];
    stats->budget_sq = budget;
    stats->coef_step = step_c;
  }
  return out;
}

}  // namespace famc
