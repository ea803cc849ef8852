// The affine-motion chunk (codec/skinning/motion_coding.h): control points 1..3 coded as
// level differences from point 0 where that is cheaper, lossless on the
// levels, and a corrupt flag byte or a cut payload is an error; the
// referenced layout of motion=rdo (a cluster predicted from a neighbour's
// motion) rebuilds the encoder's motion and refuses references that are
// not a forest.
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

// Every truncation of a payload is an error; no flipped byte crashes, and
// what a flipped payload decodes to is a valid motion.
void ExpectCutsRefusedAndFlipsSafe(const std::vector<uint8_t>& b, const std::vector<ControlFrame>& frames,
                                   int f_count) {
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
  ExpectCutsRefusedAndFlipsSafe(enc->bytes, frames, f_count);
}

// K clusters in a chain (k next to k - 1 and k + 1), all turning with one
// rigid motion: each predicts its neighbour exactly.
CsrAdjacency ChainAdjacency(int k_count) {
  CsrAdjacency a;
  a.offsets.push_back(0);
  for (int k = 0; k < k_count; ++k) {
    if (k > 0) a.neighbours.push_back(k - 1);
    if (k + 1 < k_count) a.neighbours.push_back(k + 1);
    a.offsets.push_back(static_cast<int32_t>(a.neighbours.size()));
  }
  return a;
}

AffineMotion SharedRigidMotion(int k_count, int f_count) {
  AffineMotion m = AffineMotion::Identity(k_count, f_count);
  for (int k = 0; k < k_count; ++k)
    for (int t = 0; t < f_count; ++t) {
      auto a = m.transform(k, t);
      const double angle = 0.07 * t;
      a(0, 0) = std::cos(angle);
      a(0, 1) = -std::sin(angle);
      a(1, 0) = std::sin(angle);
      a(1, 1) = std::cos(angle);
      a(0, 3) = 0.3 * std::sin(0.2 * t);
      a(2, 3) = 0.02 * t;
    }
  return m;
}

AffineSteps UniformSteps(int k_count, double step, const CsrAdjacency* adjacency) {
  AffineSteps s;
  s.step.assign(static_cast<size_t>(k_count), step);
  s.rounding = 0.35;
  s.cluster_adjacency = adjacency;
  return s;
}

// Offset of the references of the referenced layout: after the flags.
size_t ReferenceOffset(int k_count) { return FlagOffset(k_count) + (3 * static_cast<size_t>(k_count) + 7) / 8; }

TEST_CASE("affine motion: a cluster moving with its neighbour is predicted from it, smaller and exact", "[pipeline]") {
  const int k_count = 4, f_count = 32;
  const std::vector<ControlFrame> frames = TestFrames(k_count);
  const CsrAdjacency chain = ChainAdjacency(k_count);
  const AffineMotion motion = SharedRigidMotion(k_count, f_count);
  const AffineSteps alone = UniformSteps(k_count, 1e-4, nullptr);
  const AffineSteps referenced = UniformSteps(k_count, 1e-4, &chain);
  auto a = EncodeAffineMotion(motion, frames, 12, &alone);
  auto r = EncodeAffineMotion(motion, frames, 12, &referenced);
  REQUIRE(a.ok());
  REQUIRE(r.ok());
  CHECK((r->bytes[0] & 0x80) != 0);
  CHECK(r->bytes[0] == (12 | 0x80));
  // Three of the four clusters take a reference (a forest of one tree).
  int with_reference = 0;
  for (int k = 0; k < k_count; ++k) with_reference += r->bytes[ReferenceOffset(k_count) + k] != 0 ? 1 : 0;
  CHECK(with_reference == k_count - 1);
  CHECK(r->bytes.size() < a->bytes.size());
  for (const EncodedAffine* e : {&*a, &*r}) {
    auto dec = DecodeAffineMotion(e->bytes, frames, f_count, "affine");
    REQUIRE(dec.ok());
    CHECK(dec->coefficients == e->decoded.coefficients);
  }
}

TEST_CASE("affine motion: references that are not a forest of other clusters are a corrupt stream", "[pipeline]") {
  const int k_count = 4, f_count = 16;
  const std::vector<ControlFrame> frames = TestFrames(k_count);
  const CsrAdjacency chain = ChainAdjacency(k_count);
  const AffineSteps referenced = UniformSteps(k_count, 1e-3, &chain);
  auto enc = EncodeAffineMotion(SharedRigidMotion(k_count, f_count), frames, 12, &referenced);
  REQUIRE(enc.ok());
  const size_t at = ReferenceOffset(k_count);
  struct Case {
    std::vector<uint8_t> refs;
    const char* says;
  };
  const Case cases[] = {{{1, 0, 0, 0}, "reference 1"},  // cluster 0 names itself
                        {{2, 1, 0, 0}, "cycle"},        // 0 -> 1 -> 0
                        {{0, 0, 0, 5}, "reference 5"},  // beyond K
                        {{0, 3, 4, 2}, "cycle"}};       // 1 -> 2 -> 3 -> 1
  for (const Case& c : cases) {
    std::vector<uint8_t> bad = enc->bytes;
    for (int k = 0; k < k_count; ++k) bad[at + static_cast<size_t>(k)] = c.refs[static_cast<size_t>(k)];
    auto dec = DecodeAffineMotion(bad, frames, f_count, "affine");
    REQUIRE_FALSE(dec.ok());
    CHECK(dec.status().code() == StatusCode::kCorruptStream);
    CHECK_THAT(dec.status().message(), Catch::Contains("affine") && Catch::Contains(c.says));
  }
  // Truncations of the referenced layout are errors too; flips never crash.
  ExpectCutsRefusedAndFlipsSafe(enc->bytes, frames, f_count);
}

}  // namespace
}  // namespace famc
