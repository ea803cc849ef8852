#include "codec/pipeline/none_encoder.h"

#include <bit>
#include <cmath>
#include <limits>

namespace famc {
namespace {

void StoreU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

// Appends frames [first, last) as float32 and writes their rounded values
// back into `recon` (the decoder will see exactly those floats).
Status PutFrames(const Animation& a, int first, int last, std::vector<uint8_t>* out, Animation* recon) {
  const size_t per_frame = static_cast<size_t>(a.num_vertices()) * 3;
  out->resize(per_frame * 4 * static_cast<size_t>(last - first));
  uint8_t* p = out->data();
  for (int f = first; f < last; ++f) {
    const double* src = a.positions().data() + static_cast<size_t>(f) * per_frame;
    double* dst = recon->mutable_positions().data() + static_cast<size_t>(f) * per_frame;
    for (size_t i = 0; i < per_frame; ++i, p += 4) {
      const float x = static_cast<float>(src[i]);
      if (!std::isfinite(x))
        return InvalidArgumentError("none coder: frame " + std::to_string(f) + ", vertex " + std::to_string(i / 3) +
                                    ": coordinate " + std::to_string(src[i]) + " is outside the float32 range");
      StoreU32(p, std::bit_cast<uint32_t>(x));
      dst[i] = static_cast<double>(x);
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<EncoderOutput> EncodeNone(const Animation& animation, const NoneOptions& /*options*/) {
  EncoderOutput out;
  out.reconstruction = Animation(animation.num_frames(), animation.num_vertices());
  out.reconstruction.set_triangles(animation.triangles());
  out.reconstruction.mutable_metadata() = animation.metadata();

  Chunk conn{ChunkType::kConnectivity, {}};
  const auto& tri = animation.triangles();
  conn.payload.resize(static_cast<size_t>(tri.rows()) * kNoneBytesPerTriangle);
  for (Eigen::Index t = 0; t < tri.rows(); ++t)
    for (int c = 0; c < 3; ++c) StoreU32(conn.payload.data() + (t * 3 + c) * 4, static_cast<uint32_t>(tri(t, c)));
  out.chunks.push_back(std::move(conn));

  Chunk frame0{ChunkType::kFrame0, {}};
  RETURN_IF_ERROR(PutFrames(animation, 0, 1, &frame0.payload, &out.reconstruction));
  out.chunks.push_back(std::move(frame0));
  if (animation.num_frames() > 1) {
    Chunk rest{ChunkType::kRawPositions, {}};
    RETURN_IF_ERROR(PutFrames(animation, 1, animation.num_frames(), &rest.payload, &out.reconstruction));
    out.chunks.push_back(std::move(rest));
  }
  return out;
}

}  // namespace famc
