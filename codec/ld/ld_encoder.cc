#include "codec/ld/ld_encoder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "codec/core/byte_io.h"
#include "codec/core/memory.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"

namespace famc {

using ld_internal::ForEachStreamValue;
using ld_internal::FrameType;
using ld_internal::LdHeader;
using ld_internal::PlannedFrame;

namespace {

// Rice split of every (frame type, layer, coordinate), from the mean level
// magnitude of the class.
void ChooseRice(const LdLayers& layers, const std::vector<PlannedFrame>& frames, const IntSignalBlock& levels,
                LdHeader* h) {
  const size_t n = static_cast<size_t>(ld_internal::kFrameTypes * h->num_layers * 3);
  std::vector<double> sum(n, 0.0), count(n, 0.0);
  for (int l = 0; l < h->num_layers; ++l) {
    const LdLayer& layer = layers.layers[static_cast<size_t>(l)];
    for (const PlannedFrame& f : frames)
      for (int i = 0; i < layer.size(); ++i)
        for (int j = 0; j < 3; ++j) {
          const int32_t q = levels(f.row, 3 * layer.vertices[static_cast<size_t>(i)] + j);
          if (q == 0) continue;
          const size_t k = h->RiceIndex(f.type, l, j);
          sum[k] += std::abs(static_cast<double>(q)) - 1.0;
          count[k] += 1.0;
        }
  }
  h->rice.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const double mean = count[k] > 0 ? sum[k] / count[k] : 0.0;
    h->rice[k] = static_cast<uint8_t>(RiceSplitForMean(mean, ld_internal::kMaxLdRice));
  }
}

std::vector<uint8_t> EncodeStream(const LdLayers& layers, const LdHeader& h, const std::vector<PlannedFrame>& frames,
                                  const IntSignalBlock& levels, int temporal_class, int l) {
  const LdLayer& layer = layers.layers[static_cast<size_t>(l)];
  std::vector<ValueContexts> ctx(ld_internal::kStreamContexts);
  ArithmeticEncoder enc;
  ForEachStreamValue(frames, layer, temporal_class, [&](const PlannedFrame& f, int i, int j) {
    const int nb = ld_internal::Neighbourhood(layer, i, j, levels, f.row);
    const UegConfig cfg = RiceLevelConfig(h.rice[h.RiceIndex(f.type, l, j)]);
    EncodeSigned(enc, ctx[ld_internal::ContextIndex(f.type, j, nb)], cfg,
                 levels(f.row, 3 * layer.vertices[static_cast<size_t>(i)] + j));
  });
  return enc.Finish();
}

// EncodeLdResidual; when `consumed` is given (it is &signal), the closed loop
// runs in it and it is freed once the levels are set.
StatusOr<ResidualEncoding> Encode(const SignalBlock& signal, const TriangleMatrix& triangles, const LdParams& params,
                                  SignalBlock* consumed) {
  RETURN_IF_ERROR(params.Validate());
  if (signal.rows() < 1 || signal.cols() < 3 || signal.cols() % 3 != 0)
    return InvalidArgumentError("ld residual: block must be N x 3V with N, V >= 1 (got " +
                                std::to_string(signal.rows()) + " x " + std::to_string(signal.cols()) + ")");
  for (Eigen::Index r = 0; r < signal.rows(); ++r)
    for (Eigen::Index c = 0; c < signal.cols(); ++c)
      if (!std::isfinite(signal(r, c)))
        return InvalidArgumentError("ld residual: value (row " + std::to_string(r) + ", column " + std::to_string(c) +
                                    ") is not finite");
  const int rows = static_cast<int>(signal.rows());
  const int num_vertices = static_cast<int>(signal.cols() / 3);
  ASSIGN_OR_RETURN(const LdLayers layers, BuildLdLayers(triangles, num_vertices, params.layers));

  LdHeader h;
  h.params = params;
  h.num_layers = layers.num_layers;
  for (int j = 0; j < 3; ++j) {
    const double* d = signal.data();  // row-major: value k is coordinate k % 3
    double lo = d[j], hi = d[j];
    for (Eigen::Index k = j; k < signal.size(); k += 3) lo = std::min(lo, d[k]), hi = std::max(hi, d[k]);
    // ldexp scales without rounding: the bin is exactly (max - min) / 2^qLD.
    const double bin = std::ldexp(hi - lo, -params.qLD);
    if (!std::isfinite(hi - lo))
      return InvalidArgumentError("ld residual: component " + std::to_string(j) + " range is not finite");
    h.min[j] = lo;
    h.bin[j] = bin;
  }
  const std::vector<PlannedFrame> frames = ld_internal::PlanFrames(rows, params.p_distance);
  // Each row of levels is zeroed just before its frame is coded (the loop
  // reads and writes a frame's own row only), so its pages are touched as
  // the loop goes rather than all at once.
  IntSignalBlock levels(signal.rows(), signal.cols());
  ResidualEncoding out;
  if (consumed == nullptr) out.reconstruction = SignalBlock::Zero(signal.rows(), signal.cols());
  // In place, a row of the block (the input, then its reconstruction) goes
  // back to the system after the last frame that reads it: the frame
  // itself or one predicted from it. Then the block and the levels are not
  // both held in full (24 and 12 bytes per position).
  std::vector<size_t> last_use(static_cast<size_t>(rows), 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    const PlannedFrame& f = frames[i];
    for (const int r : {f.row, f.ref0, f.ref1})
      if (r >= 0) last_use[static_cast<size_t>(r)] = i;
  }
  std::vector<std::vector<int>> released_after(frames.size());
  for (int r = 0; r < rows; ++r) released_after[last_use[static_cast<size_t>(r)]].push_back(r);
  std::vector<char> coded(static_cast<size_t>(rows), 0);
  const auto frame_hook = [&](size_t i, bool done) {
    const int t = frames[i].row;
    if (!done) {
      levels.row(t).setZero();
      coded[static_cast<size_t>(t)] = 1;
      return;
    }
    if (consumed == nullptr) return;
    for (const int r : released_after[i])
      ReleasePages(consumed->data() + static_cast<Eigen::Index>(r) * consumed->cols(),
                   static_cast<size_t>(consumed->cols()) * sizeof(double));
  };
  // Closed loop: every prediction uses reconstructed values, exactly as the
  // decoder will have them; the levels are entropy coded afterwards.
  ld_internal::RunClosedLoop(layers, h, frames, layers.num_layers, &signal, &levels,
                             consumed != nullptr ? consumed : &out.reconstruction, frame_hook);
  for (int r = 0; r < rows; ++r)  // a row no frame codes keeps zero levels
    if (!coded[static_cast<size_t>(r)]) levels.row(r).setZero();
  if (consumed != nullptr) *consumed = SignalBlock();  // `signal` is gone from here on
  ChooseRice(layers, frames, levels, &h);
  for (int j = 0; j < 3; ++j) out.step += h.bin[j] * h.bin[j] / 3.0;
  out.step = std::sqrt(out.step);

  // The streams are independent (own contexts, own coder): coding them in
  // parallel cannot change a byte.
  const int num_streams = ld_internal::kTemporalClasses * h.num_layers;
  std::vector<std::vector<uint8_t>> streams(static_cast<size_t>(num_streams));
#pragma omp parallel for schedule(dynamic)
  for (int s = 0; s < num_streams; ++s)
    streams[static_cast<size_t>(s)] = EncodeStream(layers, h, frames, levels, s / h.num_layers, s % h.num_layers);

  // Layout: ld_shared.h "Payload".
  ByteWriter w;
  w.PutU8(kLdVersion);
  w.PutU8(static_cast<uint8_t>(params.qLD));
  w.PutU8(static_cast<uint8_t>(params.layers));
  w.PutU8(static_cast<uint8_t>(h.num_layers));
  w.PutVarint(static_cast<uint64_t>(params.p_distance));
  w.PutU8(static_cast<uint8_t>(params.b_levels));
  w.PutU8(static_cast<uint8_t>(params.predictor));
  for (int j = 0; j < 3; ++j) {
    w.PutF64LE(h.min[j]);
    w.PutF64LE(h.bin[j]);
  }
  for (size_t k = 0; k < h.rice.size(); k += 2)
    w.PutU8(static_cast<uint8_t>(h.rice[k] | (k + 1 < h.rice.size() ? h.rice[k + 1] << 4 : 0)));
  for (const std::vector<uint8_t>& s : streams) w.PutVarint(s.size());
  for (const std::vector<uint8_t>& s : streams) w.PutBytes(s);
  out.bytes = w.Take();
  return out;
}

}  // namespace

StatusOr<ResidualEncoding> EncodeLdResidual(const SignalBlock& signal, const TriangleMatrix& triangles,
                                            const LdParams& params) {
  return Encode(signal, triangles, params, nullptr);
}

StatusOr<ResidualEncoding> EncodeLdResidualInPlace(SignalBlock* signal, const TriangleMatrix& triangles,
                                                   const LdParams& params) {
  return Encode(*signal, triangles, params, signal);
}

}  // namespace famc
