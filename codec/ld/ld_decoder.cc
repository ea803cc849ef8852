#include "codec/ld/ld_decoder.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/binarization.h"

namespace famc {

using ld_internal::FrameType;
using ld_internal::LdHeader;
using ld_internal::PlannedFrame;

namespace {

Status ReadHeader(ByteReader& r, const std::string& name, LdHeader* h) {
  uint8_t version = 0, qld = 0, layers = 0, num_layers = 0, b_levels = 0, predictor = 0;
  uint64_t p_distance = 0;
  // Every field is range-checked before use: the layer count and the frame
  // plan drive every allocation and loop below.
  RETURN_IF_ERROR(r.GetU8(&version));
  if (version != kLdVersion)
    return UnsupportedVersionError(name + ": byte 0: ld version " + std::to_string(version) + " (this build reads " +
                                   std::to_string(kLdVersion) + ")");
  RETURN_IF_ERROR(r.GetU8(&qld));
  RETURN_IF_ERROR(r.GetU8(&layers));
  RETURN_IF_ERROR(r.GetU8(&num_layers));
  RETURN_IF_ERROR(r.GetVarint(&p_distance));
  RETURN_IF_ERROR(r.GetU8(&b_levels));
  RETURN_IF_ERROR(r.GetU8(&predictor));
  LdParams p;
  p.qLD = qld;
  p.layers = layers;
  // Saturate before the int cast; Validate() then rejects it.
  p.p_distance = static_cast<int>(std::min<uint64_t>(p_distance, 1u << 30));
  p.b_levels = b_levels;
  p.predictor = static_cast<LdPredictor>(predictor);
  if (Status s = p.Validate(); !s.ok())
    return CorruptStreamError(name + ": header (bytes 0.." + std::to_string(r.position()) + "): " + s.message());
  if (num_layers < 1 || num_layers > layers)
    return CorruptStreamError(name + ": byte 3: built layer count " + std::to_string(num_layers) + " outside [1, " +
                              std::to_string(layers) + "]");
  h->params = p;
  h->num_layers = num_layers;
  for (int j = 0; j < 3; ++j) {
    const size_t at = r.position();
    RETURN_IF_ERROR(r.GetF64LE(&h->min[j]));
    RETURN_IF_ERROR(r.GetF64LE(&h->bin[j]));
    // A level may reach 2^31 in magnitude: q·bin must stay finite.
    if (!std::isfinite(h->min[j]) || !(h->bin[j] >= 0) || !std::isfinite(std::ldexp(h->bin[j], 32)))
      return CorruptStreamError(name + ": byte " + std::to_string(at) + ": component " + std::to_string(j) +
                                " has a bad minimum or bin");
  }
  h->rice.assign(static_cast<size_t>(ld_internal::kFrameTypes * h->num_layers * 3), 0);
  for (size_t k = 0; k < h->rice.size(); k += 2) {
    uint8_t b = 0;
    RETURN_IF_ERROR(r.GetU8(&b));
    h->rice[k] = b & 15;
    if (k + 1 < h->rice.size()) {
      h->rice[k + 1] = static_cast<uint8_t>(b >> 4);
    } else if (b >> 4) {
      return CorruptStreamError(name + ": byte " + std::to_string(r.position() - 1) + ": rice padding not zero");
    }
  }
  return Status::Ok();
}

Status DecodeStream(std::span<const uint8_t> bytes, const std::string& where, const LdLayers& layers, const LdHeader& h,
                    const std::vector<PlannedFrame>& frames, int temporal_class, int l, IntSignalBlock* levels) {
  const LdLayer& layer = layers.layers[static_cast<size_t>(l)];
  std::vector<ValueContexts> ctx(ld_internal::kStreamContexts);
  ArithmeticDecoder dec(bytes, where);
  ld_internal::ForEachStreamValue(frames, layer, temporal_class, [&](const PlannedFrame& f, int i, int j) {
    const int nb = ld_internal::Neighbourhood(layer, i, j, *levels, f.row);
    const UegConfig cfg = RiceLevelConfig(h.rice[h.RiceIndex(f.type, l, j)]);
    (*levels)(f.row, 3 * layer.vertices[static_cast<size_t>(i)] + j) =
        DecodeSigned(dec, ctx[ld_internal::ContextIndex(f.type, j, nb)], cfg);
  });
  return dec.Finish();
}

}  // namespace

StatusOr<SignalBlock> DecodeLdResidual(std::span<const uint8_t> bytes, int rows, int cols,
                                       const TriangleMatrix& triangles, const std::string& name,
                                       const LdDecodeOptions& options) {
  if (rows < 1 || cols < 3 || cols % 3 != 0)
    return InvalidArgumentError(name + ": ld residual: block must be N x 3V with N, V >= 1 (got " +
                                std::to_string(rows) + " x " + std::to_string(cols) + ")");
  if (options.max_layers != -1 && options.max_layers < 1)
    return InvalidArgumentError(name + ": ld decode: max_layers " + std::to_string(options.max_layers) +
                                " must be -1 (all) or >= 1");
  ByteReader r(bytes, name);
  LdHeader h;
  RETURN_IF_ERROR(ReadHeader(r, name, &h));
  const int num_streams = ld_internal::kTemporalClasses * h.num_layers;
  std::vector<uint64_t> length(static_cast<size_t>(num_streams));
  uint64_t total = 0;
  for (int s = 0; s < num_streams; ++s) {
    RETURN_IF_ERROR(r.GetVarint(&length[static_cast<size_t>(s)]));
    if (length[static_cast<size_t>(s)] > bytes.size())
      return CorruptStreamError(name + ": byte " + std::to_string(r.position()) + ": stream " + std::to_string(s) +
                                " length " + std::to_string(length[static_cast<size_t>(s)]) + " exceeds the payload");
    total += length[static_cast<size_t>(s)];  // <= 32 lengths each <= size: no overflow
  }
  if (total != r.remaining())
    return CorruptStreamError(name + ": byte " + std::to_string(r.position()) + ": streams declare " +
                              std::to_string(total) + " bytes but " + std::to_string(r.remaining()) +
                              (total < r.remaining() ? " follow (trailing bytes)" : " are left (truncated)"));
  // Every level of the block is coded once, in one of the streams, with at
  // least its significance bin: checked before anything of the block's size
  // (layers, frame plan, levels) is built.
  int64_t max_levels = 0;
  for (const uint64_t n : length) max_levels += MaxBinsInStream(static_cast<size_t>(n));
  if (int64_t{rows} * cols > max_levels)
    return CorruptStreamError(name + ": " + std::to_string(int64_t{rows} * cols) + " levels (" + std::to_string(rows) +
                              " x " + std::to_string(cols) + ") cannot fit in the " + std::to_string(total) +
                              " bytes of the arithmetic streams");
  // No side information: the layers come from the connectivity, and the
  // stored count catches a decoder given another mesh.
  StatusOr<LdLayers> built = BuildLdLayers(triangles, cols / 3, h.params.layers);
  if (!built.ok()) return CorruptStreamError(name + ": " + built.status().message());
  const LdLayers layers = std::move(built).value();
  if (layers.num_layers != h.num_layers)
    return CorruptStreamError(name + ": byte 3: the stream has " + std::to_string(h.num_layers) +
                              " layers but the connectivity gives " + std::to_string(layers.num_layers));

  const int decoded_layers = options.max_layers < 0 ? h.num_layers : std::min(options.max_layers, h.num_layers);
  const std::vector<PlannedFrame> all = ld_internal::PlanFrames(rows, h.params.p_distance);
  std::vector<PlannedFrame> frames;
  for (const PlannedFrame& f : all)
    if (!options.ip_only || f.type != FrameType::kB) frames.push_back(f);

  // Levels first, reconstruction after: the coding order of the levels does
  // not depend on decoded values, so parsing and prediction separate.
  IntSignalBlock levels = IntSignalBlock::Zero(rows, cols);
  size_t offset = r.position();
  for (int s = 0; s < num_streams; ++s) {
    const int c = s / h.num_layers, l = s % h.num_layers;
    const std::span<const uint8_t> stream = bytes.subspan(offset, static_cast<size_t>(length[static_cast<size_t>(s)]));
    const std::string where = name + ": stream " + std::to_string(s) + " (" + (c == 0 ? "I/P" : "B") +
                              " frames, layer " + std::to_string(l) + ", bytes " + std::to_string(offset) + "..)";
    offset += stream.size();
    if (l >= decoded_layers || (c == 1 && options.ip_only)) continue;  // not needed: not parsed
    RETURN_IF_ERROR(DecodeStream(stream, where, layers, h, frames, c, l, &levels));
  }

  // The encoder's own loop (ld_shared.cc): bit-identical reconstruction.
  SignalBlock out = SignalBlock::Zero(rows, cols);
  ld_internal::RunClosedLoop(layers, h, frames, decoded_layers, nullptr, &levels, &out);
  if (decoded_layers < h.num_layers)
    for (const PlannedFrame& f : frames) ld_internal::PlaceSkippedLayers(layers, decoded_layers, f.row, &out);
  if (options.ip_only)
    for (const PlannedFrame& f : all) {
      if (f.type != FrameType::kB) continue;
      const double w = static_cast<double>(f.row - f.anchor_before) / (f.anchor_after - f.anchor_before);
      out.row(f.row) = (1.0 - w) * out.row(f.anchor_before) + w * out.row(f.anchor_after);
    }
  // Hostile levels can only push values far, never to NaN (bins are checked),
  // but a last check keeps the contract whatever the stream.
  if (!out.allFinite()) return CorruptStreamError(name + ": decoded values are not finite");
  return out;
}

}  // namespace famc
