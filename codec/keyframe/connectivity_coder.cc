#include "codec/keyframe/connectivity_coder.h"

#include <array>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"

namespace famc {
namespace {

UegConfig DeltaConfig() {
  UegConfig c;
  c.k = 3;
  c.cutoff = 10;
  c.prefix_contexts = 10;
  return c;
}

}  // namespace

std::vector<uint8_t> EncodeConnectivity(const TriangleMatrix& triangles) {
  ByteWriter w;
  w.PutVarint(static_cast<uint64_t>(triangles.rows()));
  std::array<ValueContexts, 3> ctx{};
  const UegConfig cfg = DeltaConfig();
  ArithmeticEncoder enc(static_cast<size_t>(triangles.rows()) * 2);
  int32_t prev = 0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    EncodeSigned(enc, ctx[0], cfg, triangles(t, 0) - prev);
    EncodeSigned(enc, ctx[1], cfg, triangles(t, 1) - triangles(t, 0));
    EncodeSigned(enc, ctx[2], cfg, triangles(t, 2) - triangles(t, 0));
    prev = triangles(t, 0);
  }
  w.PutBytes(enc.Finish());
  return w.Take();
}

StatusOr<TriangleMatrix> DecodeConnectivity(std::span<const uint8_t> bytes, int num_vertices,
                                            int64_t expected_triangles, const std::string& name) {
  ByteReader r(bytes, name);
  uint64_t count;
  RETURN_IF_ERROR(r.GetVarint(&count));
  if (static_cast<int64_t>(count) != expected_triangles || expected_triangles < 0)
    return r.Error("triangle count " + std::to_string(count) + " differs from the header's " +
                   std::to_string(expected_triangles));
  if (num_vertices <= 0 || expected_triangles > kMaxTrianglesPerVertex * num_vertices)
    return r.Error("triangle count " + std::to_string(count) + " exceeds " + std::to_string(kMaxTrianglesPerVertex) +
                   " per vertex");
  std::span<const uint8_t> coded;
  RETURN_IF_ERROR(r.GetSpan(r.remaining(), &coded));
  // Each index takes at least its significance bin.
  RETURN_IF_ERROR(CheckCodedCount(3 * expected_triangles, coded.size(), name,
                                  "vertex indices (" + std::to_string(count) + " triangles)"));
  TriangleMatrix tris(static_cast<Eigen::Index>(count), 3);
  std::array<ValueContexts, 3> ctx{};
  const UegConfig cfg = DeltaConfig();
  ArithmeticDecoder dec(coded, name);
  int64_t prev = 0;
  for (Eigen::Index t = 0; t < tris.rows(); ++t) {
    const int64_t i0 = prev + DecodeSigned(dec, ctx[0], cfg);
    const int64_t i1 = i0 + DecodeSigned(dec, ctx[1], cfg);
    const int64_t i2 = i0 + DecodeSigned(dec, ctx[2], cfg);
    for (int64_t i : {i0, i1, i2}) {
      if (i < 0 || i >= num_vertices)
        return CorruptStreamError(name + ": triangle " + std::to_string(t) + ": vertex index " + std::to_string(i) +
                                  " outside [0, " + std::to_string(num_vertices) + ")");
    }
    tris(t, 0) = static_cast<int32_t>(i0);
    tris(t, 1) = static_cast<int32_t>(i1);
    tris(t, 2) = static_cast<int32_t>(i2);
    prev = i0;
    // A stream that ran dry cannot be a valid one; stop early rather than
    // decoding a long run of virtual zero bytes.
    if ((t & 1023) == 0 && dec.overrun()) break;
  }
  RETURN_IF_ERROR(dec.Finish());
  return tris;
}

}  // namespace famc
