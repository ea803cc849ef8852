#include "codec/residual/pca_encoder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Cholesky>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/linalg/pca_decomposition.h"
#include "codec/signal/coefficient_coding.h"

namespace famc {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
// A component costs at least this much (significance bins of N + 3V_k
// levels at saturated contexts, step and Rice side information): components
// whose whole energy is below λ times it can never pay, nor can any smaller
// one, so the scan of a cluster stops there.
constexpr double kMinComponentBits = 8.0;
// Estimated side information of a kept component (two step differences,
// two Rice splits) and per level array (context learning) [bits].
constexpr double kSideBitsPerComponent = 12.0;
constexpr double kArrayOverheadBits = 6.0;
// Grid steps evaluated on either side of the high-rate optimum.
constexpr int kStepWindow = 2;
// Bisection stops when λ is known to 0.07 % (2^0.001): the mix of the two
// bracketing choices does the rest.
constexpr double kLogLambdaPrecision = 1e-3;
// The finest step keeps |level| below 2^kMaxLevelLog2.
constexpr int kMaxLevelLog2 = 26;

// Squared errors above this are stored scaled by a power of two (StepTable):
// a float holds up to 2^128, and the squared error of residuals near 1e20 and
// above would otherwise be infinite, so that no step would ever win.
constexpr int kMaxStoredDistortionLog2 = 100;

// As a StepTable stores it (floats: the tables are the encoder's largest
// memory, and every stream's bytes depend on this rounding).
struct RdPoint {
  float distortion = -1;  // squared error of the array [units² / 2^shift]; < 0: not computed
  float bits = 0;         // estimated rate [bits]
};
// As the RD search reads it.
struct RdValue {
  double distortion = 0;  // squared error of the array [units²]
  double bits = 0;        // estimated rate [bits]
};

// Estimated bits of a level array under the binarization of pca_shared.h:
// significance flags at their zero-order entropy, the UEG prefix symbols at
// the entropy of their histogram, Rice bits, Exp-Golomb escapes and signs raw.
double EstimateBits(std::span<const int32_t> q) {
  const int rice = PcaRiceBitsFor(q);
  constexpr int kCut = 16;
  int hist[kCut + 1] = {};
  double raw = 0;
  size_t nz = 0;
  for (const int32_t v : q) {
    if (v == 0) continue;
    ++nz;
    const uint32_t high = (static_cast<uint32_t>(std::abs(int64_t{v})) - 1u) >> rice;
    if (high < static_cast<uint32_t>(kCut)) {
      ++hist[high];
    } else {
      ++hist[kCut];
      raw += 2.0 * std::bit_width(high - kCut + 1u) - 1.0;
    }
  }
  const double n = static_cast<double>(q.size());
  double bits = kArrayOverheadBits;
  if (nz == 0) return bits + 0.01 * n;
  const double p = static_cast<double>(nz) / n;
  if (p < 1) bits += -n * (p * std::log2(p) + (1 - p) * std::log2(1 - p));
  const double dnz = static_cast<double>(nz);
  bits += dnz * (1.0 + rice) + raw;
  for (const int h : hist)
    if (h > 0) bits -= h * std::log2(h / dnz);
  return bits;
}

// The predictors a level array may use (pca_shared.h): orders 0..max_order
// of an eigenvector (with its cluster's neighbours) or of a coefficient
// series.
struct PredictorSet {
  int max_order = 0;
  bool eigen = false;
  const PcaEarlierNeighbours* neighbours = nullptr;  // eigenvectors, order 2
};

void PredictionResidual(std::span<const int32_t> q, int order, const PredictorSet& set, std::vector<int32_t>* out) {
  if (set.eigen)
    PcaEigenResidual(q, order, set.neighbours, out);
  else
    PcaCoefResidual(q, order, out);
}

// Estimated bits of a level array coded as the residual of the cheapest
// predictor of `set`, and that order (the lowest of equal estimates).
// max_order 0: EstimateBits(q), order 0.
double EstimatePredictedBits(std::span<const int32_t> q, const PredictorSet& set, int* order,
                             std::vector<int32_t>& scratch) {
  double best = EstimateBits(q);
  *order = 0;
  for (int o = 1; o <= set.max_order; ++o) {
    PredictionResidual(q, o, set, &scratch);
    const double bits = EstimateBits(scratch);
    if (bits < best) {
      best = bits;
      *order = o;
    }
  }
  return best;
}

// Memoised (step index -> D, R) of one array of values (an eigenvector or a
// coefficient series), over the indices that make sense for it; R under the
// cheapest of `predictors`.
class StepTable {
 public:
  StepTable(const double* x, size_t n, PredictorSet predictors) : x_(x), n_(n), predictors_(predictors) {
    double max_abs = 0;
    for (size_t i = 0; i < n; ++i) max_abs = std::max(max_abs, std::abs(x[i]));
    if (max_abs > 0) {
      lo_ = static_cast<int>(std::ceil(kPcaStepsPerOctave * (std::log2(max_abs) - kMaxLevelLog2)));
      // From hi_ on every value is in the zero bin: coarser steps are the same.
      hi_ = static_cast<int>(std::ceil(kPcaStepsPerOctave * std::log2(max_abs / kPcaDeadZone))) + 1;
      lo_ = std::clamp(lo_, kPcaMinStepIndex, kPcaMaxStepIndex);
      hi_ = std::clamp(hi_, lo_, kPcaMaxStepIndex);
      // No step's error exceeds 2|x| per value: a value is either zeroed or
      // reconstructed within one step of itself, and a step that leaves it
      // non-zero is at most |x| / kPcaDeadZone (< 2|x|).
      const int bound_log2 = std::ilogb(4.0 * static_cast<double>(n) * max_abs * max_abs) + 1;
      shift_ = std::max(0, bound_log2 - kMaxStoredDistortionLog2);
    }
  }
  int Clamp(int g) const { return std::clamp(g, lo_, hi_); }
  const double* values() const { return x_; }
  size_t size() const { return n_; }

  RdValue At(int g, std::vector<int32_t>& scratch) {
    g = Clamp(g);
    if (entries_.empty()) entries_.resize(static_cast<size_t>(hi_ - lo_ + 1));
    RdPoint& e = entries_[static_cast<size_t>(g - lo_)];
    if (e.distortion < 0) {
      scratch.resize(n_);
      const double d = Quantize(g, scratch);
      e.distortion = static_cast<float>(std::ldexp(d, -shift_));
      int order = 0;
      static thread_local std::vector<int32_t> residual;  // per thread: tables are many
      e.bits = static_cast<float>(predictors_.max_order == 0
                                      ? EstimateBits(scratch)
                                      : EstimatePredictedBits(scratch, predictors_, &order, residual));
    }
    return {std::ldexp(static_cast<double>(e.distortion), shift_), e.bits};
  }
  // Levels of the array at step index g; returns the squared error.
  double Quantize(int g, std::span<int32_t> levels) const {
    const DeadZoneQuantizer q = PcaQuantizer(g);
    double d = 0;
    for (size_t i = 0; i < n_; ++i) {
      levels[i] = q.QuantizeValue(x_[i]);
      const double err = x_[i] - q.DequantizeValue(levels[i]);
      d += err * err;
    }
    return d;
  }

 private:
  const double* x_;
  size_t n_;
  int lo_ = 0, hi_ = 0;
  int shift_ = 0;  // stored distortion = squared error / 2^shift_ (0 unless the values are huge)
  PredictorSet predictors_;
  std::vector<RdPoint> entries_;
};

struct Cluster {
  std::vector<int> columns;
  PcaEarlierNeighbours neighbours;  // with prediction=levels and a mesh adjacency
  // The predictors its arrays may use (max_order 0: version 1); the
  // eigenvectors' point at `neighbours`.
  PredictorSet eigen_predictors, coef_predictors;
  Eigen::MatrixXd x;  // N x D_k, the cluster's residuals
  PcaDecomposition pca;
  Eigen::MatrixXd coefficients;  // N x rank, column i = s_i T_i
  std::vector<StepTable> eigen_tables, coef_tables;
};

struct Choice {
  int eigen_step = 0, coef_step = 0;
};
struct ClusterChoice {
  std::vector<Choice> components;
  double bits = 0;        // estimated [bits]
  double distortion = 0;  // estimated [units²]
};

// Best grid index within the window around `center` for J = w·D + λ·R.
int BestStep(StepTable& table, int center, double weight, double lambda, std::vector<int32_t>& scratch, double* cost,
             RdValue* point) {
  int best = table.Clamp(center);
  *cost = std::numeric_limits<double>::infinity();
  *point = table.At(best, scratch);  // whatever the costs compare to (a NaN)
  for (int g = table.Clamp(center - kStepWindow); g <= table.Clamp(center + kStepWindow); ++g) {
    const RdValue p = table.At(g, scratch);
    const double j = weight * p.distortion + lambda * p.bits;
    if (j < *cost) {
      *cost = j;
      best = g;
      *point = p;
    }
  }
  return best;
}

ClusterChoice ChooseComponents(Cluster& c, double lambda) {
  std::vector<int32_t> scratch;
  ClusterChoice out;
  const double coef_step = std::sqrt(6.0 * lambda / kLn2);
  const int coef_center = static_cast<int>(std::lround(kPcaStepsPerOctave * std::log2(coef_step)));
  double gain = 0, best_gain = 0, bits = 0, dist = 0;
  double best_bits = 0, best_dist = 0;
  size_t best_count = 0;
  std::vector<Choice> tried;
  for (int i = 0; i < c.pca.rank; ++i) {
    const double s = c.pca.singular_values(i), energy = s * s;
    if (energy < lambda * kMinComponentBits) break;
    const int eigen_center = static_cast<int>(std::lround(kPcaStepsPerOctave * std::log2(coef_step / s)));
    double je = 0, jc = 0;
    RdValue pe, pc;
    Choice ch;
    ch.eigen_step = BestStep(c.eigen_tables[static_cast<size_t>(i)], eigen_center, energy, lambda, scratch, &je, &pe);
    ch.coef_step = BestStep(c.coef_tables[static_cast<size_t>(i)], coef_center, 1.0, lambda, scratch, &jc, &pc);
    tried.push_back(ch);
    const double d = energy * pe.distortion + pc.distortion;
    const double r = pe.bits + pc.bits + kSideBitsPerComponent;
    gain += energy - d - lambda * r;
    bits += r;
    dist += d - energy;
    if (gain > best_gain) {
      best_gain = gain;
      best_count = tried.size();
      best_bits = bits;
      best_dist = dist;
    }
  }
  tried.resize(best_count);
  out.components = std::move(tried);
  out.bits = best_bits + 4.0;  // + r_k
  out.distortion = c.x.squaredNorm() + best_dist;
  return out;
}

double TotalBits(const std::vector<ClusterChoice>& choices) {
  double bits = 8.0 * kPcaHeaderBytes;
  for (const ClusterChoice& ch : choices) bits += ch.bits;
  return bits;
}

// Estimated bits of every cluster's choice at λ (ordered sum).
double ChooseAll(std::vector<Cluster>& clusters, double lambda, std::vector<ClusterChoice>* choices) {
  choices->resize(clusters.size());
  const int k_count = static_cast<int>(clusters.size());
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < k_count; ++k)
    (*choices)[static_cast<size_t>(k)] = ChooseComponents(clusters[static_cast<size_t>(k)], lambda);
  return TotalBits(*choices);
}

// Quantized eigenvectors, re-fitted and quantized coefficients of a choice,
// with each array's predictor (the cheapest estimate) when the cluster's
// predictor sets allow any (prediction=levels).
PcaClusterCode QuantizeCluster(const Cluster& c, const ClusterChoice& choice) {
  const PredictorSet& eigen_predictors = c.eigen_predictors;
  const PredictorSet& coef_predictors = c.coef_predictors;
  PcaClusterCode code;
  const size_t r = choice.components.size();
  const Eigen::Index n = c.x.rows(), d = c.x.cols();
  code.components.resize(r);
  Eigen::MatrixXd basis(d, static_cast<Eigen::Index>(r));
  std::vector<Eigen::Index> nonzero;
  for (size_t i = 0; i < r; ++i) {
    PcaComponentCode& cc = code.components[i];
    cc.eigen_step = choice.components[i].eigen_step;
    cc.coef_step = choice.components[i].coef_step;
    cc.eigen_levels.resize(static_cast<size_t>(d));
    c.eigen_tables[i].Quantize(cc.eigen_step, cc.eigen_levels);
    const DeadZoneQuantizer q = PcaQuantizer(cc.eigen_step);
    bool any = false;
    for (Eigen::Index j = 0; j < d; ++j) {
      basis(j, static_cast<Eigen::Index>(i)) = q.DequantizeValue(cc.eigen_levels[static_cast<size_t>(j)]);
      any |= cc.eigen_levels[static_cast<size_t>(j)] != 0;
    }
    if (any) nonzero.push_back(static_cast<Eigen::Index>(i));
  }
  // Least-squares coefficients on the quantized basis (see the header).
  Eigen::MatrixXd coef = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(r));
  if (!nonzero.empty()) {
    const Eigen::Index m = static_cast<Eigen::Index>(nonzero.size());
    Eigen::MatrixXd b(d, m);
    for (Eigen::Index i = 0; i < m; ++i) b.col(i) = basis.col(nonzero[static_cast<size_t>(i)]);
    const Eigen::MatrixXd gram = b.transpose() * b;
    const Eigen::MatrixXd rhs = b.transpose() * c.x.transpose();  // m x N
    const Eigen::MatrixXd fit = gram.ldlt().solve(rhs);
    for (Eigen::Index i = 0; i < m; ++i) coef.col(nonzero[static_cast<size_t>(i)]) = fit.row(i).transpose();
  }
  for (size_t i = 0; i < r; ++i) {
    PcaComponentCode& cc = code.components[i];
    cc.coef_levels.resize(static_cast<size_t>(n));
    const DeadZoneQuantizer q = PcaQuantizer(cc.coef_step);
    for (Eigen::Index t = 0; t < n; ++t) {
      const double v = coef(t, static_cast<Eigen::Index>(i));
      // A re-fitted coefficient can exceed the range the step was chosen
      // for; the quantizer saturates far beyond any real value.
      cc.coef_levels[static_cast<size_t>(t)] = std::isfinite(v) ? q.QuantizeValue(v) : 0;
    }
    if (coef_predictors.max_order > 0) {
      std::vector<int32_t> scratch, residual;
      EstimatePredictedBits(cc.eigen_levels, eigen_predictors, &cc.eigen_predictor, scratch);
      EstimatePredictedBits(cc.coef_levels, coef_predictors, &cc.coef_predictor, scratch);
      PredictionResidual(cc.eigen_levels, cc.eigen_predictor, eigen_predictors, &residual);
      cc.eigen_rice = PcaRiceBitsFor(residual);
      PredictionResidual(cc.coef_levels, cc.coef_predictor, coef_predictors, &residual);
      cc.coef_rice = PcaRiceBitsFor(residual);
    } else {
      cc.eigen_rice = PcaRiceBitsFor(cc.eigen_levels);
      cc.coef_rice = PcaRiceBitsFor(cc.coef_levels);
    }
  }
  return code;
}

void EncodeLevels(ArithmeticEncoder& enc, PcaContexts& ctx, int kind, int component, int rice,
                  std::span<const int32_t> levels) {
  const UegConfig cfg = RiceLevelConfig(rice);
  for (size_t j = 0; j < levels.size(); ++j)
    EncodeSigned(enc, PcaLevelContext(ctx, kind, component, rice, levels, j), cfg, levels[j]);
}

// The payload of `codes` in layout `version` (kPcaFormatVersion, or
// kPcaPredictedFormatVersion: each array as its predictor's residual).
// `neighbours`: each cluster's (version 2 with an eigenvector of order 2).
std::vector<uint8_t> WritePayload(const std::vector<PcaClusterCode>& codes, uint8_t version,
                                  const std::vector<const PcaEarlierNeighbours*>& neighbours = {}) {
  ArithmeticEncoder enc;
  PcaContexts ctx;
  const UegConfig side = PcaSideConfig();
  const bool predicted = version == kPcaPredictedFormatVersion;
  std::vector<int32_t> residual;
  int prev_eigen = kPcaInitialEigenStep, prev_coef = kPcaInitialCoefStep;
  for (size_t k = 0; k < codes.size(); ++k) {
    const PcaClusterCode& code = codes[k];
    EncodeUeg(enc, ctx.count, side, static_cast<uint32_t>(code.components.size()));
    for (size_t i = 0; i < code.components.size(); ++i) {
      const PcaComponentCode& c = code.components[i];
      EncodeSigned(enc, ctx.step, side, c.eigen_step - prev_eigen);
      EncodeSigned(enc, ctx.step, side, c.coef_step - prev_coef);
      EncodeUeg(enc, ctx.rice, side, static_cast<uint32_t>(c.eigen_rice));
      EncodeUeg(enc, ctx.rice, side, static_cast<uint32_t>(c.coef_rice));
      prev_eigen = c.eigen_step;
      prev_coef = c.coef_step;
      if (!predicted) {
        EncodeLevels(enc, ctx, 0, static_cast<int>(i), c.eigen_rice, c.eigen_levels);
        EncodeLevels(enc, ctx, 1, static_cast<int>(i), c.coef_rice, c.coef_levels);
        continue;
      }
      EncodeUeg(enc, ctx.predictor, side, static_cast<uint32_t>(c.eigen_predictor));
      EncodeUeg(enc, ctx.predictor, side, static_cast<uint32_t>(c.coef_predictor));
      PcaEigenResidual(c.eigen_levels, c.eigen_predictor, k < neighbours.size() ? neighbours[k] : nullptr, &residual);
      EncodeLevels(enc, ctx, 0, static_cast<int>(i), c.eigen_rice, residual);
      PcaCoefResidual(c.coef_levels, c.coef_predictor, &residual);
      EncodeLevels(enc, ctx, 1, static_cast<int>(i), c.coef_rice, residual);
    }
  }
  const std::vector<uint8_t> coded = enc.Finish();
  ByteWriter w;
  w.PutU8(version);
  w.PutU32LE(static_cast<uint32_t>(coded.size()));
  w.PutBytes(coded);
  return w.Take();
}

// One real coding pass: the payload and the codes it holds.
std::vector<uint8_t> CodePass(const std::vector<Cluster>& clusters, const std::vector<ClusterChoice>& choices,
                              bool predict_levels, std::vector<PcaClusterCode>* codes) {
  codes->assign(clusters.size(), PcaClusterCode{});
  const int k_count = static_cast<int>(clusters.size());
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < k_count; ++k)
    (*codes)[static_cast<size_t>(k)] =
        QuantizeCluster(clusters[static_cast<size_t>(k)], choices[static_cast<size_t>(k)]);
  if (!predict_levels) return WritePayload(*codes, kPcaFormatVersion);
  std::vector<const PcaEarlierNeighbours*> neighbours;
  for (const Cluster& c : clusters) neighbours.push_back(c.eigen_predictors.neighbours);
  return WritePayload(*codes, kPcaPredictedFormatVersion, neighbours);
}

// The choice whose estimated bits come closest to `target_bits`; *lambda is
// the λ it was made with (the lower-rate end when it is a mix).
// Bisection on log2 λ (the estimate falls as λ grows) down to adjacent λ
// whose choices straddle the target; the rate is a step function of λ, so
// the two are then mixed cluster by cluster (the first j clusters from the
// higher-rate choice), which keeps every cluster on its own RD hull and
// bounds the miss by one cluster's difference.
std::vector<ClusterChoice> SearchLambda(std::vector<Cluster>& clusters, double target_bits, double log_lo,
                                        double log_hi, double* lambda) {
  std::vector<ClusterChoice> high, low, mid;  // at log_lo (more bits), at log_hi (fewer)
  if (ChooseAll(clusters, std::exp2(log_lo), &high) <= target_bits) {
    *lambda = std::exp2(log_lo);
    return high;  // the budget exceeds the finest choice
  }
  ChooseAll(clusters, std::exp2(log_hi), &low);
  for (int it = 0; it < 60 && log_hi - log_lo > kLogLambdaPrecision; ++it) {
    const double m = 0.5 * (log_lo + log_hi);
    const double bits = ChooseAll(clusters, std::exp2(m), &mid);
    if (std::abs(bits - target_bits) <= 1e-4 * target_bits) {
      *lambda = std::exp2(m);
      return mid;
    }
    if (bits > target_bits) {
      log_lo = m;
      high.swap(mid);
    } else {
      log_hi = m;
      low.swap(mid);
    }
  }
  *lambda = std::exp2(log_hi);
  size_t best_j = 0;
  double bits = TotalBits(low), best_miss = std::abs(bits - target_bits);
  for (size_t j = 0; j < clusters.size(); ++j) {
    bits += high[j].bits - low[j].bits;
    if (std::abs(bits - target_bits) < best_miss) {
      best_miss = std::abs(bits - target_bits);
      best_j = j + 1;
    }
  }
  for (size_t j = 0; j < best_j; ++j) low[j] = std::move(high[j]);
  return low;
}

}  // namespace

Status PcaParams::Validate() const {
  if (budget_bytes <= 0)
    return InvalidArgumentError("pca: budget_bytes " + std::to_string(budget_bytes) + " must be > 0");
  if (!(tolerance > 0 && tolerance <= 0.5))
    return InvalidArgumentError("pca: tolerance " + std::to_string(tolerance) + " outside (0, 0.5]");
  if (max_coding_passes < 1 || max_coding_passes > 16)
    return InvalidArgumentError("pca: max_coding_passes " + std::to_string(max_coding_passes) + " outside [1, 16]");
  return Status::Ok();
}

struct PcaResidualEncoder::State {
  Eigen::Index rows = 0, cols = 0;
  double energy = 0;              // ‖X‖² [units²]
  std::vector<Cluster> clusters;  // never resized after Create: tables point into them
  bool predict_levels = false;    // PcaLayout::predict_levels
  bool released = false;          // an Encode with PcaParams::release freed them
};

PcaResidualEncoder::PcaResidualEncoder(std::unique_ptr<State> state) : state_(std::move(state)) {}
PcaResidualEncoder::PcaResidualEncoder(PcaResidualEncoder&&) noexcept = default;
PcaResidualEncoder& PcaResidualEncoder::operator=(PcaResidualEncoder&&) noexcept = default;
PcaResidualEncoder::~PcaResidualEncoder() = default;

StatusOr<PcaResidualEncoder> PcaResidualEncoder::Create(const SignalBlock& residual,
                                                        std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                                        const PcaLayout& layout) {
  return Create(residual, cluster_of_vertex, num_clusters, layout, nullptr);
}

StatusOr<PcaResidualEncoder> PcaResidualEncoder::Create(SignalBlock&& residual,
                                                        std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                                        const PcaLayout& layout) {
  return Create(residual, cluster_of_vertex, num_clusters, layout, &residual);
}

StatusOr<PcaResidualEncoder> PcaResidualEncoder::Create(const SignalBlock& residual,
                                                        std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                                        const PcaLayout& layout, SignalBlock* consumed) {
  if (residual.rows() < 1 || residual.cols() > std::numeric_limits<int>::max())
    return InvalidArgumentError("pca residual: block must be N x 3V with N >= 1");
  if (!residual.allFinite()) return InvalidArgumentError("pca residual: the residual has non-finite values");
  ASSIGN_OR_RETURN(
      std::vector<std::vector<int>> columns,
      PcaClusterColumns(cluster_of_vertex, num_clusters, static_cast<int>(residual.cols()), "pca residual"));
  auto state = std::make_unique<State>();
  const Eigen::Index n = residual.rows();
  state->rows = n;
  state->cols = residual.cols();
  state->energy = residual.squaredNorm();
  state->predict_levels = layout.predict_levels;
  std::vector<PcaEarlierNeighbours> neighbours;
  if (layout.predict_levels && layout.adjacency != nullptr) {
    ASSIGN_OR_RETURN(neighbours, PcaClusterNeighbours(columns, *layout.adjacency, "pca residual"));
  }
  state->clusters.resize(static_cast<size_t>(num_clusters));
  for (int k = 0; k < num_clusters && layout.predict_levels; ++k) {
    Cluster& c = state->clusters[static_cast<size_t>(k)];
    // Without the mesh, eigenvectors use orders 0-1 only.
    if (!neighbours.empty()) c.neighbours = std::move(neighbours[static_cast<size_t>(k)]);
    c.eigen_predictors = {neighbours.empty() ? 1 : kPcaMaxEigenPredictor, true,
                          neighbours.empty() ? nullptr : &c.neighbours};
    c.coef_predictors = {kPcaMaxCoefPredictor, false, nullptr};
  }
  // Every cluster's columns first, so that a consumed residual is freed
  // before the decompositions add theirs (the encoder's peak memory).
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < num_clusters; ++k) {
    Cluster& c = state->clusters[static_cast<size_t>(k)];
    c.columns = std::move(columns[static_cast<size_t>(k)]);
    const Eigen::Index d = static_cast<Eigen::Index>(c.columns.size());
    c.x.resize(n, d);
    for (Eigen::Index j = 0; j < d; ++j) c.x.col(j) = residual.col(c.columns[static_cast<size_t>(j)]);
  }
  if (consumed != nullptr) *consumed = SignalBlock();  // `residual` is gone from here on
  std::vector<Status> errors(static_cast<size_t>(num_clusters));
  // The decompositions are the expensive part: one cluster per task.
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < num_clusters; ++k) {
    Cluster& c = state->clusters[static_cast<size_t>(k)];
    const Eigen::Index d = c.x.cols();
    auto pca = DecomposePca(c.x);
    if (!pca.ok()) {
      errors[static_cast<size_t>(k)] = pca.status();
      continue;
    }
    c.pca = std::move(*pca);
    c.coefficients = c.pca.temporal.leftCols(c.pca.rank) * c.pca.singular_values.head(c.pca.rank).asDiagonal();
    for (int i = 0; i < c.pca.rank; ++i) {
      c.eigen_tables.emplace_back(c.pca.spatial.col(i).data(), static_cast<size_t>(d), c.eigen_predictors);
      c.coef_tables.emplace_back(c.coefficients.col(i).data(), static_cast<size_t>(n), c.coef_predictors);
    }
  }
  for (const Status& s : errors) RETURN_IF_ERROR(s);
  return PcaResidualEncoder(std::move(state));
}

int64_t PcaResidualEncoder::SideInfoBytes(int num_clusters) {
  // No component: the same size in either layout.
  return static_cast<int64_t>(
      WritePayload(std::vector<PcaClusterCode>(static_cast<size_t>(num_clusters)), kPcaFormatVersion).size());
}

int64_t PcaResidualEncoder::side_info_bytes() const { return SideInfoBytes(static_cast<int>(state_->clusters.size())); }

StatusOr<ResidualEncoding> PcaResidualEncoder::Encode(const PcaParams& params, PcaEncodeInfo* info) {
  RETURN_IF_ERROR(params.Validate());
  if (state_->released) return InternalError("pca residual: Encode after an Encode that released the encoder");
  std::vector<Cluster>& clusters = state_->clusters;
  const int num_clusters = static_cast<int>(clusters.size());
  // The side-information floor: every r_k = 0.
  std::vector<PcaClusterCode> codes(clusters.size());
  const uint8_t version = state_->predict_levels ? kPcaPredictedFormatVersion : kPcaFormatVersion;
  std::vector<uint8_t> best_bytes = WritePayload(codes, version);
  std::vector<PcaClusterCode> best_codes = codes;
  const int64_t floor_bytes = static_cast<int64_t>(best_bytes.size());
  if (params.budget_bytes < floor_bytes)
    return InvalidArgumentError("pca residual: budget " + std::to_string(params.budget_bytes) + " bytes below the " +
                                std::to_string(floor_bytes) + " bytes its side information needs");
  const double budget = static_cast<double>(params.budget_bytes);
  double best_miss = std::abs(static_cast<double>(floor_bytes) - budget);
  double best_lambda = 0, best_distortion = state_->energy;
  int passes = 0;

  double s_max = 0;
  for (const Cluster& c : clusters) s_max = std::max(s_max, c.pca.rank > 0 ? c.pca.singular_values(0) : 0.0);
  if (s_max > 0 && best_miss > 0.5 * params.tolerance * budget) {
    // λ range: from coefficient steps of s_max·2^-22 (near lossless) to
    // the λ at which no component pays.
    const double fine_step = s_max * std::exp2(-22.0);
    const double log_lo = std::log2(fine_step * fine_step * kLn2 / 6.0);
    const double log_hi = std::log2(2.0 * s_max * s_max / kMinComponentBits);
    double target_bits = 8.0 * budget;
    struct Pass {
      double target = -1, size = 0;  // estimated target [bits], real size [bytes]
    } below, above;
    for (passes = 0; passes < params.max_coding_passes;) {
      double lambda = 0;
      const std::vector<ClusterChoice> choices = SearchLambda(clusters, target_bits, log_lo, log_hi, &lambda);
      const double estimated = TotalBits(choices);
      double distortion = 0;
      for (const ClusterChoice& ch : choices) distortion += ch.distortion;
      const std::vector<uint8_t> bytes = CodePass(clusters, choices, state_->predict_levels, &codes);
      ++passes;
      const double size = static_cast<double>(bytes.size());
      const double miss = std::abs(size - budget);
      if (miss < best_miss) {
        best_miss = miss;
        best_bytes = bytes;
        best_codes = codes;
        best_lambda = lambda;
        best_distortion = distortion;
      }
      if (best_miss <= 0.5 * params.tolerance * budget) break;
      if (lambda <= std::exp2(log_lo) && size < budget) break;  // nothing finer to spend bytes on
      // Next estimated target: interpolated between the closest passes on
      // either side of the budget once there are both (the real size is a
      // noisy but increasing function of the target), else the budget scaled
      // by the measured ratio of estimated to real bits.
      if (size < budget && (below.target < 0 || target_bits > below.target)) below = {target_bits, size};
      if (size > budget && (above.target < 0 || target_bits < above.target)) above = {target_bits, size};
      double next = 8.0 * budget * (estimated / (8.0 * size));
      if (below.target >= 0 && above.target >= 0)
        next = below.target + (budget - below.size) * (above.target - below.target) / (above.size - below.size);
      if (std::abs(next - target_bits) < 1.0) break;  // no other choice between the two
      target_bits = next;
    }
  }

  ResidualEncoding out;
  out.bytes = std::move(best_bytes);
  if (params.release) {
    // What only the search read: the decompositions and their tables.
    state_->released = true;
    for (Cluster& c : clusters) {
      std::vector<StepTable>().swap(c.eigen_tables);
      std::vector<StepTable>().swap(c.coef_tables);
      c.pca = PcaDecomposition();
      c.coefficients = Eigen::MatrixXd();
    }
  }
  if (params.reconstruction || params.squared_error != nullptr) {
    SignalBlock reconstruction(state_->rows, state_->cols);
#pragma omp parallel for schedule(dynamic)
    for (int k = 0; k < num_clusters; ++k)
      ReconstructPcaCluster(best_codes[static_cast<size_t>(k)], clusters[static_cast<size_t>(k)].columns,
                            &reconstruction);
    if (params.squared_error != nullptr) {
      // X̂ - X value by value (the clusters hold X's columns), in the
      // reconstruction's storage unless it is returned, then the same sum
      // of squares as over the expression.
      SignalBlock difference;
      if (params.reconstruction)
        difference = reconstruction;
      else
        difference = std::move(reconstruction);
#pragma omp parallel for schedule(dynamic)
      for (int k = 0; k < num_clusters; ++k) {
        const Cluster& c = clusters[static_cast<size_t>(k)];
        for (size_t j = 0; j < c.columns.size(); ++j)
          for (Eigen::Index t = 0; t < state_->rows; ++t)
            difference(t, c.columns[j]) -= c.x(t, static_cast<Eigen::Index>(j));
      }
      *params.squared_error = difference.squaredNorm();
    }
    if (params.reconstruction) out.reconstruction = std::move(reconstruction);
  }
  if (params.release)
    for (Cluster& c : clusters) c.x = Eigen::MatrixXd();
  if (info != nullptr) {
    info->components.clear();
    for (const PcaClusterCode& c : best_codes) info->components.push_back(static_cast<int>(c.components.size()));
    info->coding_passes = passes;
    info->lambda = best_lambda;
    info->side_info_bytes = floor_bytes;
    info->estimated_distortion = best_distortion;
  }
  return out;
}

StatusOr<ResidualEncoding> EncodePcaResidual(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaParams& params) {
  return EncodePcaResidual(residual, cluster_of_vertex, num_clusters, params, nullptr);
}

StatusOr<ResidualEncoding> EncodePcaResidual(const SignalBlock& residual, std::span<const int32_t> cluster_of_vertex,
                                             int num_clusters, const PcaParams& params, PcaEncodeInfo* info) {
  RETURN_IF_ERROR(params.Validate());
  ASSIGN_OR_RETURN(PcaResidualEncoder encoder, PcaResidualEncoder::Create(residual, cluster_of_vertex, num_clusters));
  return encoder.Encode(params, info);
}

}  // namespace famc
