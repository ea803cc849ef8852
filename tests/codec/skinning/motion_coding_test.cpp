// The affine-motion chunk (codec/skinning/motion_coding.h): control points 1..3 coded as
// level differences from point 0 where that is cheaper, lossless on the
// levels, and a corrupt flag byte or a cut payload is an error.
#include "codec/skinning/motion_coding.h"

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <catch2/catch.hpp>

namespace famc {
namespace {

// K clusters of F frames; `translate_only`: A_t = [I | d_t] (all four control
// points move alike), else every cluster also turns about z.
AffineMotion TestMotion(int k_count, int f_count, bool translate_only) {
  AffineMotion m = AffineMotion::Identity(k_count, f_count);
  for (int k = 0; k < k_count; ++k)
    for (int t = 0; t < f_count; ++t) {
      auto a = m.transform(k, t);
      a(0, 3) = std::sin(0.2 * t + k);
      a(1, 3) = 0.5 * std::cos(0.3 * t);
      a(2, 3) = 0.01 * t * (k + 1);
      if (!translate_only) {
        const double angle = 0.05 * t * (k + 1);
        a(0, 0) = std::cos(angle);
        a(0, 1) = -std::sin(angle);
        a(1, 0) = std::sin(angle);
        a(1, 1) = std::cos(angle);
      }
    }
  return m;
}

std::vector<ControlFrame> TestFrames(int k_count) {
  std::vector<ControlFrame> frames(static_cast<size_t>(k_count));
  for (int k = 0; k < k_count; ++k) {
    frames[static_cast<size_t>(k)].center = Eigen::Vector3d(k, 0.5 * k, -k);
    frames[static_cast<size_t>(k)].extent = Eigen::Vector3d(0.3, 0.2 + 0.1 * k, 0.4);
  }
  return frames;
}

// Byte offset of the point-difference flags: u8 bits, varint K (< 128), K steps.
size_t FlagOffset(int k_count) { return 1 + 1 + 8 * static_cast<size_t>(k_count); }

// Encodes, decodes and checks the decoder rebuilds the encoder's motion bit
// for bit; returns the payload.
std::vector<uint8_t> RoundTrip(const AffineMotion& motion, const std::vector<ControlFrame>& frames, int bits) {
  auto enc = EncodeAffineMotion(motion, frames, bits);
  REQUIRE(enc.ok());
  auto dec = DecodeAffineMotion(enc->bytes, frames, motion.num_frames, "affine");
  REQUIRE(dec.ok());
  CHECK(dec->coefficients == enc->decoded.coefficients);
  return enc->bytes;
}

TEST_CASE("affine motion: translating clusters code points 1..3 as differences and decode exactly", "[pipeline]") {
  const int k_count = 3;
  const std::vector<uint8_t> bytes = RoundTrip(TestMotion(k_count, 24, true), TestFrames(k_count), 12);
  // 9 flags, all set: identical displacements leave all-zero differences.
  CHECK(bytes[FlagOffset(k_count)] == 0xFF);
  CHECK(bytes[FlagOffset(k_count) + 1] == 0x01);
}

TEST_CASE("affine motion: rotating clusters round trip bit for bit whatever the flags", "[pipeline]") {
  for (int bits : {6, 12, 20}) {
    INFO("bits " << bits);
    RoundTrip(TestMotion(5, 31, false), TestFrames(5), bits);
  }
}

TEST_CASE("affine motion: a set padding bit of the difference flags is a corrupt stream", "[pipeline]") {
  const int k_count = 3, f_count = 16;
  const std::vector<ControlFrame> frames = TestFrames(k_count);
  auto enc = EncodeAffineMotion(TestMotion(k_count, f_count, true), frames, 12);
  REQUIRE(enc.ok());
  std::vector<uint8_t> bad = enc->bytes;
  bad[FlagOffset(k_count) + 1] |= 0x80;  // bit 15 of 9 flags
  auto dec = DecodeAffineMotion(bad, frames, f_count, "affine");
  REQUIRE_FALSE(dec.ok());
  CHECK(dec.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(dec.status().message(), Catch::Contains("affine") && Catch::Contains("padding bits"));
}

TEST_CASE("affine motion: every truncation is an error and no flipped byte crashes", "[pipeline]") {
  const int k_count = 2, f_count = 12;
  const std::vector<ControlFrame> frames = TestFrames(k_count);
  auto enc = EncodeAffineMotion(TestMotion(k_count, f_count, false), frames, 10);
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& b = enc->bytes;
  for (size_t n = 0; n < b.size(); ++n) {
    INFO("length " << n);
    CHECK_FALSE(DecodeAffineMotion(std::span<const uint8_t>(b.data(), n), frames, f_count, "cut").ok());
  }
  for (size_t i = 0; i < b.size(); ++i) {
    std::vector<uint8_t> bad = b;
    bad[i] ^= 0x5A;
    auto dec = DecodeAffineMotion(bad, frames, f_count, "flip");
    if (dec.ok()) CHECK(dec->Validate("flip").ok());
  }
}

}  // namespace
}  // namespace famc
