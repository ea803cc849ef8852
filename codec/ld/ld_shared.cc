#include "codec/ld/ld_shared.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

namespace famc {

Status LdParams::Validate() const {
  if (qLD < kMinLdBits || qLD > kMaxLdBits)
    return InvalidArgumentError("ld: qLD " + std::to_string(qLD) + " outside [" + std::to_string(kMinLdBits) + ", " +
                                std::to_string(kMaxLdBits) + "]");
  if (layers < 1 || layers > kMaxLdLayers)
    return InvalidArgumentError("ld: layers " + std::to_string(layers) + " outside [1, " +
                                std::to_string(kMaxLdLayers) + "]");
  if (b_levels < 0 || b_levels > kMaxLdBLevels)
    return InvalidArgumentError("ld: b_levels " + std::to_string(b_levels) + " outside [0, " +
                                std::to_string(kMaxLdBLevels) + "]");
  if (p_distance < 1 || p_distance > (1 << b_levels))
    return InvalidArgumentError(
        "ld: p_distance " + std::to_string(p_distance) + " outside [1, 2^b_levels = " + std::to_string(1 << b_levels) +
        "] (the B frames between two P frames must fit " + std::to_string(b_levels) + " bisection levels)");
  if (predictor != LdPredictor::kDelta && predictor != LdPredictor::kLinear &&
      predictor != LdPredictor::kRotationInvariant)
    return InvalidArgumentError("ld: predictor " + std::to_string(static_cast<int>(predictor)) +
                                " outside {0 delta, 1 linear, 2 rotation-invariant}");
  return Status::Ok();
}

namespace ld_internal {
namespace {

// Plain 3-vectors: the closed loop runs V·N times per coding pass, and the
// Debug/ASan test build must stay fast (fixed-size Eigen is slow unoptimised).
struct Vec3 {
  double v[3] = {0, 0, 0};
  double operator[](int j) const { return v[j]; }
};
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]}}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}}; }
inline Vec3 operator*(double s, const Vec3& a) { return {{s * a.v[0], s * a.v[1], s * a.v[2]}}; }
inline double Dot(const Vec3& a, const Vec3& b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2], a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
}
// Orthonormal frame: axis[0] tangent, axis[1] bitangent, axis[2] normal.
struct Frame3 {
  Vec3 axis[3];
};

inline Vec3 At(const SignalBlock& b, int row, int v) {
  const double* p = b.data() + static_cast<Eigen::Index>(row) * b.cols() + 3 * static_cast<Eigen::Index>(v);
  return {{p[0], p[1], p[2]}};
}

Vec3 RingMean(const SignalBlock& recon, int row, std::span<const int32_t> ring) {
  Vec3 s;
  if (ring.empty()) return s;
  for (int32_t u : ring) s = s + At(recon, row, u);
  return (1.0 / static_cast<double>(ring.size())) * s;
}

// Frame of the ring around its mean s; false when the ring cannot define one
// (fewer than 3 vertices, or flat to within 1e-9 of its spread: then the
// rotation would be noise).
bool LocalFrame(const SignalBlock& recon, int row, std::span<const int32_t> ring, const Vec3& s, Frame3* frame) {
  if (ring.size() < 3) return false;
  const size_t k = ring.size();
  Vec3 n, t;
  double spread = 0;
  Vec3 a = At(recon, row, ring[0]) - s;
  const Vec3 first = a;
  for (size_t i = 0; i < k; ++i) {
    const Vec3 b = i + 1 < k ? At(recon, row, ring[i + 1]) - s : first;
    n = n + Cross(a, b);
    // Tangent: the first Fourier component of the ring (a smoothed direction
    // of ring vertex 0), far less sensitive to one noisy vertex than p_0 - s.
    t = t + std::cos(6.283185307179586 * static_cast<double>(i) / static_cast<double>(k)) * a;
    spread += Dot(a, a);
    a = b;
  }
  const double nn = std::sqrt(Dot(n, n));
  if (!(spread > 0) || !(nn > 1e-9 * spread)) return false;
  n = (1.0 / nn) * n;
  t = t - Dot(t, n) * n;
  const double tn = std::sqrt(Dot(t, t));
  if (!(tn * tn > 1e-9 * spread)) return false;
  t = (1.0 / tn) * t;
  frame->axis[0] = t;
  frame->axis[1] = Cross(n, t);
  frame->axis[2] = n;
  return true;
}

// d expressed in frame `from`, re-expressed in frame `to`: M_to M_fromᵀ d.
Vec3 Rotate(const Frame3& to, const Frame3& from, const Vec3& d) {
  Vec3 out;
  for (int k = 0; k < 3; ++k) out = out + Dot(from.axis[k], d) * to.axis[k];
  return out;
}

void Bisect(int a, int b, std::vector<PlannedFrame>* out) {
  if (b - a < 2) return;
  const int m = a + (b - a) / 2;
  PlannedFrame f;
  f.row = m;
  f.type = FrameType::kB;
  f.ref0 = a;
  f.ref1 = b;
  out->push_back(f);
  Bisect(a, m, out);
  Bisect(m, b, out);
}

}  // namespace

std::vector<PlannedFrame> PlanFrames(int rows, int p_distance) {
  std::vector<int> anchors;
  for (int r = 0; r < rows; r += p_distance) anchors.push_back(r);
  // The last row is an anchor too, so no trailing frame lacks a second reference.
  if (anchors.back() != rows - 1) anchors.push_back(rows - 1);
  std::vector<PlannedFrame> out;
  for (size_t i = 0; i < anchors.size(); ++i) {
    PlannedFrame f;
    f.row = anchors[i];
    f.type = i == 0 ? FrameType::kI : FrameType::kP;
    f.ref0 = i == 0 ? -1 : anchors[i - 1];
    out.push_back(f);
  }
  for (size_t i = 0; i + 1 < anchors.size(); ++i) Bisect(anchors[i], anchors[i + 1], &out);
  // Enclosing anchors, for interpolating skipped B frames.
  std::vector<int> before(static_cast<size_t>(rows)), after(static_cast<size_t>(rows));
  for (size_t i = 0; i < anchors.size(); ++i) {
    const int a = anchors[i], b = i + 1 < anchors.size() ? anchors[i + 1] : anchors[i];
    for (int r = a; r <= b; ++r) before[static_cast<size_t>(r)] = a, after[static_cast<size_t>(r)] = b;
  }
  for (PlannedFrame& f : out) {
    f.anchor_before = f.type == FrameType::kB ? before[static_cast<size_t>(f.row)] : f.row;
    f.anchor_after = f.type == FrameType::kB ? after[static_cast<size_t>(f.row)] : f.row;
  }
  return out;
}

void RunClosedLoop(const LdLayers& layers, const LdHeader& header, const std::vector<PlannedFrame>& frames,
                   int decoded_layers, const SignalBlock* input, IntSignalBlock* levels, SignalBlock* recon,
                   const std::function<void(size_t, bool)>& frame_hook) {
  constexpr double kMaxLevel = 1073741824.0;  // 2^30: far beyond any sane residual, never overflows int32
  for (size_t index = 0; index < frames.size(); ++index) {
    const PlannedFrame& f = frames[index];
    if (frame_hook) frame_hook(index, false);
    const int t = f.row;
    int refs[2] = {f.ref0, f.ref1};
    const int num_refs = f.type == FrameType::kI ? 0 : (f.type == FrameType::kP ? 1 : 2);
    for (int l = 0; l < decoded_layers; ++l) {
      const LdLayer& layer = layers.layers[static_cast<size_t>(l)];
      for (int i = 0; i < layer.size(); ++i) {
        const int v = layer.vertices[static_cast<size_t>(i)];
        const std::span<const int32_t> ring(layer.ring.data() + layer.ring_begin(i),
                                            static_cast<size_t>(layer.ring_end(i) - layer.ring_begin(i)));
        const Vec3 s = RingMean(*recon, t, ring);
        Vec3 p = s;
        if (num_refs > 0) {
          Vec3 acc;
          Frame3 frame_t;
          // Base rings (neighbours coded earlier along the BFS) are partial
          // and unordered: their frames are unreliable, so only the 1-rings of
          // removed layers rotate.
          const bool rotate = header.params.predictor == LdPredictor::kRotationInvariant && l > 0 &&
                              LocalFrame(*recon, t, ring, s, &frame_t);
          for (int k = 0; k < num_refs; ++k) {
            const Vec3 xr = At(*recon, refs[k], v);
            if (header.params.predictor == LdPredictor::kDelta) {
              acc = acc + xr;
              continue;
            }
            const Vec3 sr = RingMean(*recon, refs[k], ring);
            Frame3 frame_r;
            if (rotate && LocalFrame(*recon, refs[k], ring, sr, &frame_r)) {
              acc = acc + Rotate(frame_t, frame_r, xr - sr);
            } else {
              acc = acc + (xr - sr);
            }
          }
          if (num_refs == 2) acc = 0.5 * acc;  // B: mean of the two references' predictions
          p = header.params.predictor == LdPredictor::kDelta ? acc : s + acc;
        }
        double* out = recon->data() + static_cast<Eigen::Index>(t) * recon->cols() + 3 * static_cast<Eigen::Index>(v);
        int32_t* q = levels->data() + static_cast<Eigen::Index>(t) * levels->cols() + 3 * static_cast<Eigen::Index>(v);
        for (int j = 0; j < 3; ++j) {
          // A constant component needs no level: min_j is its value.
          if (header.bin[j] == 0) {
            q[j] = 0;
            out[j] = header.min[j];
            continue;
          }
          if (input != nullptr) {
            const double r = ((*input)(t, 3 * v + j) - p[j]) / header.bin[j];
            q[j] = static_cast<int32_t>(std::clamp(std::round(r), -kMaxLevel, kMaxLevel));
          }
          out[j] = p[j] + q[j] * header.bin[j];
        }
      }
    }
    if (frame_hook) frame_hook(index, true);
  }
}

void PlaceSkippedLayers(const LdLayers& layers, int first_layer, int row, SignalBlock* recon) {
  for (int l = first_layer; l < layers.num_layers; ++l) {
    const LdLayer& layer = layers.layers[static_cast<size_t>(l)];
    for (int i = 0; i < layer.size(); ++i) {
      const std::span<const int32_t> ring(layer.ring.data() + layer.ring_begin(i),
                                          static_cast<size_t>(layer.ring_end(i) - layer.ring_begin(i)));
      const Vec3 s = RingMean(*recon, row, ring);
      const int v = layer.vertices[static_cast<size_t>(i)];
      for (int j = 0; j < 3; ++j) (*recon)(row, 3 * v + j) = s[j];
    }
  }
}

int Neighbourhood(const LdLayer& layer, int i, int j, const IntSignalBlock& levels, int row) {
  const int32_t* q = levels.data() + static_cast<Eigen::Index>(row) * levels.cols();
  uint64_t sum = 0;
  const int b = layer.ring_begin(i), e = layer.ring_end(i);
  for (int k = b; k < e; ++k) sum += static_cast<uint64_t>(std::llabs(q[3 * layer.ring[static_cast<size_t>(k)] + j]));
  const uint64_t n = static_cast<uint64_t>(e - b);
  uint64_t m = n > 0 ? (sum + n / 2) / n : 0;
  const int v = layer.vertices[static_cast<size_t>(i)];
  if (j > 0) m += static_cast<uint64_t>(std::llabs(q[3 * v + j - 1]));
  return std::min(kLdNeighbourhoods - 1, static_cast<int>(std::bit_width(m)));
}

}  // namespace ld_internal
}  // namespace famc
