// Helpers shared by the baseline coders' tests: building a coder from the
// registry, a pipeline round trip, the faerie model, error figures and the
// corrupt-stream sweep every coder must survive.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/baselines/baseline_stream.h"
#include "codec/io/animation_io.h"
#include "codec/pipeline/pipeline.h"
#include "famc_test_paths.h"

namespace famc::testing {

// A registered coder configured with `settings` (REQUIREs success).
inline std::unique_ptr<Coder> BaselineCoder(const std::string& name,
                                            const std::vector<CoderParamValue>& settings = {}) {
  auto c = CoderRegistry::Builtin().Create(name, settings);
  INFO(name << ": " << (c.ok() ? "" : c.status().message()));
  REQUIRE(c.ok());
  return std::move(c).value();
}

// Encode -> stream bytes -> Decode; REQUIREs both to succeed and the decoder
// to reproduce the encoder's reconstruction bit for bit (coder.h).
struct RoundTrip {
  EncodedStream encoded;
  Animation decoded;
};
inline RoundTrip EncodeDecode(const Animation& a, const Coder& coder) {
  auto enc = Encode(a, coder);
  INFO(coder.Descriptor() << ": " << (enc.ok() ? "" : enc.status().message()));
  REQUIRE(enc.ok());
  auto dec = Decode(enc->bytes, "rt.famc");
  INFO((dec.ok() ? "" : dec.status().message()));
  REQUIRE(dec.ok());
  REQUIRE(dec->num_frames() == a.num_frames());
  REQUIRE(dec->num_vertices() == a.num_vertices());
  CHECK(dec->triangles() == a.triangles());
  CHECK(dec->positions() == enc->reconstruction.positions());
  return {std::move(enc).value(), std::move(dec).value()};
}

// The small real model every unit test may use (DESIGN.md §12).
inline Animation LoadFaerie() {
  const std::string path = FAMC_DATA_DIR "/faerie/faerie.md2";
  INFO("missing test data " << path << ": run scripts/fetch-data.sh");
  REQUIRE(std::filesystem::exists(path));
  auto a = ReadAnimation(path);
  INFO((a.ok() ? "" : a.status().message()));
  REQUIRE(a.ok());
  return std::move(a).value();
}

inline double Rmse(const Animation& a, const Animation& b) {
  return (a.positions() - b.positions()).norm() / std::sqrt(static_cast<double>(a.positions().size()));
}

// Largest |decoded − original| along any axis over all frames and vertices,
// in steps of the q-bit grid over the whole sequence's box (quant-zstd and
// o3dgc: the bound is 1/2).
inline double GridErrorInSteps(const Animation& a, const Animation& d, int q) {
  const BoundingBox box = a.BoundingBoxAllFrames();
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    const double step = (box.max[c] - box.min[c]) / ((1 << q) - 1);
    for (int f = 0; f < a.num_frames(); ++f)
      for (int v = 0; v < a.num_vertices(); ++v)
        worst = std::max(worst, std::abs(a.vertex(f, v)[c] - d.vertex(f, v)[c]) / step);
  }
  return worst;
}

// The q values of CheckGridCoderRoundTrips, coarsest to finest.
inline constexpr int kGridTestBits[] = {1, 6, 12, 24};

// Round trips of `a` (fps 30) with the q-bit grid coder `coder` (quant-zstd,
// o3dgc) at each of kGridTestBits: every coordinate within half a grid step,
// the fps kept, frame 0 (box and indices) and residual bytes in their rate
// categories, no motion bytes. Returns the round trips in kGridTestBits order.
inline std::vector<RoundTrip> CheckGridCoderRoundTrips(const Animation& a, const std::string& coder) {
  std::vector<RoundTrip> out;
  for (int q : kGridTestBits) {
    INFO(coder << ", q = " << q);
    out.push_back(EncodeDecode(a, *BaselineCoder(coder, {{"q", std::to_string(q)}})));
    const RoundTrip& rt = out.back();
    CHECK(GridErrorInSteps(a, rt.decoded, q) <= 0.5 + 1e-9);
    CHECK(rt.decoded.metadata().fps == 30.0);
    const StreamBytes& sb = rt.encoded.stream_bytes;
    CHECK(sb[RateCategory::kFrame0] > 48u);  // the grid box and frame 0's indices
    CHECK(sb[RateCategory::kResidual] > 0u);
    CHECK(sb[RateCategory::kAffine] == 0u);
  }
  return out;
}

// The decoder's view of an encoder's payloads (views into `e`), for the tests
// that damage one payload behind the container's CRCs.
inline BaselineChunks ChunksOf(const BaselineEncoded& e, const Animation& a) {
  BaselineChunks c;
  c.num_vertices = a.num_vertices();
  c.num_frames = a.num_frames();
  c.num_triangles = a.num_triangles();
  c.connectivity = e.connectivity;
  c.frame0 = e.frame0;
  c.residual = e.residual;
  c.where_connectivity = "conn";
  c.where_frame0 = "frame0";
  c.where_residual = "residual";
  return c;
}

// Every truncation of the frame-0 payload and of the residual payload of
// `enc` gives kCorruptStream from `decode(chunks)` (behind the CRCs).
template <class Decode>
void CheckPayloadTruncationsFail(const BaselineEncoded& enc, const Animation& a, Decode decode) {
  for (int which = 0; which < 2; ++which) {
    const std::vector<uint8_t>& full = which == 0 ? enc.frame0 : enc.residual;
    for (size_t n = 0; n < full.size(); ++n) {
      BaselineChunks c = ChunksOf(enc, a);
      (which == 0 ? c.frame0 : c.residual) = std::span(full).first(n);
      INFO((which == 0 ? "frame0" : "residual") << " cut to " << n);
      const auto d = decode(c);
      REQUIRE_FALSE(d.ok());
      CHECK(d.status().code() == StatusCode::kCorruptStream);
    }
  }
}

// Flipping each byte in turn of the residual payload, and of the frame-0
// payload from byte `frame0_from` on (SIZE_MAX: not at all), never crashes
// `decode` (BaselineChunks -> StatusOr<Animation>; behind the CRCs); what it
// does decode has the animation's F frames of finite positions.
template <class DecodeFn>
void CheckPayloadFlipsNeverCrash(const BaselineEncoded& enc, const Animation& a, DecodeFn decode,
                                 size_t frame0_from = 0) {
  for (int which = 0; which < 2; ++which) {
    const std::vector<uint8_t>& full = which == 0 ? enc.frame0 : enc.residual;
    for (size_t at = which == 0 ? frame0_from : 0; at < full.size(); ++at) {
      std::vector<uint8_t> bad = full;
      bad[at] ^= 0xff;
      BaselineChunks c = ChunksOf(enc, a);
      (which == 0 ? c.frame0 : c.residual) = bad;
      INFO((which == 0 ? "frame0" : "residual") << " byte " << at << " flipped");
      const auto d = decode(c);
      if (d.ok()) {
        CHECK(d->num_frames() == a.num_frames());
        CHECK(d->positions().allFinite());
      }
    }
  }
}

// Truncations of the stream and flipped bytes inside each chunk's payload
// (the container's CRCs must catch them) all give errors, never a crash.
inline void CheckCorruptStreamsFail(const std::vector<uint8_t>& bytes) {
  auto info = InspectStream(bytes, "c.famc");
  REQUIRE(info.ok());
  for (size_t n : {size_t{0}, size_t{5}, info->header_bytes, bytes.size() / 2, bytes.size() - 1}) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    INFO("truncated to " << n << " bytes");
    CHECK_FALSE(Decode(cut, "c.famc").ok());
  }
  for (const ChunkInfo& c : info->chunks) {
    for (size_t at : {size_t{0}, c.payload_bytes / 2, c.payload_bytes - 1}) {
      if (c.payload_bytes == 0) continue;
      std::vector<uint8_t> bad = bytes;
      bad[c.offset + 5 + at] ^= 0x5a;
      auto dec = Decode(bad, "c.famc");
      INFO("chunk " << c.index << " payload byte " << at << " flipped");
      REQUIRE_FALSE(dec.ok());
      CHECK(dec.status().code() == StatusCode::kCorruptStream);
    }
  }
}

// Set() refuses an out-of-range value and an unknown key, naming the key.
inline void CheckRefused(Coder& coder, const std::string& key, const std::string& value) {
  const Status s = coder.Set(key, value);
  INFO(coder.name() << " " << key << "=" << value);
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(s.message().find(key) != std::string::npos);
}

}  // namespace famc::testing
