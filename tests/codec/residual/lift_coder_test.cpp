#include <cmath>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/mesh/adjacency.h"
#include "codec/residual/lift_decoder.h"
#include "codec/residual/lift_encoder.h"
#include "codec/signal/coefficient_coding.h"

namespace famc {
namespace {

// N x 3V smooth-plus-noise residuals (deterministic).
SignalBlock MakeResidual(int n, int v) {
  SignalBlock r(n, 3 * v);
  for (int t = 0; t < n; ++t)
    for (int c = 0; c < 3 * v; ++c)
      r(t, c) = 0.01 * std::sin(0.2 * t + 0.7 * c) + 0.001 * std::cos(13.1 * t * (c + 1)) + 0.002 * (c % 3);
  return r;
}

TEST_CASE("lift coder: decode equals the encoder reconstruction, error within half a step", "[residual]") {
  for (int n : {1, 6, 7, 20, 33}) {
    INFO("n = " << n);
    const SignalBlock r = MakeResidual(n, 5);
    for (int bits : {1, 4, 12}) {
      auto enc = EncodeLiftResidual(r, bits);
      REQUIRE(enc.ok());
      auto dec = DecodeLiftResidual(enc->bytes, n, 15, "lift");
      REQUIRE(dec.ok());
      CHECK(*dec == enc->reconstruction);
      for (int j = 0; j < 3; ++j) {
        double lo = 1e300, hi = -1e300;
        for (int t = 0; t < n; ++t)
          for (int c = j; c < 15; c += 3) lo = std::min(lo, r(t, c)), hi = std::max(hi, r(t, c));
        // FitZeroOnGrid: one spare level when bits >= 2 (residual_quantizer.h).
        const int levels = (1 << bits) - 1;
        const double half_step = 0.5 * (hi - lo) / (levels >= 2 ? levels - 1 : levels);
        for (int t = 0; t < n; ++t)
          for (int c = j; c < 15; c += 3) REQUIRE(std::abs((*dec)(t, c) - r(t, c)) <= half_step * (1 + 1e-9) + 1e-15);
      }
    }
  }
}

TEST_CASE("lift coder: more bits give more bytes and less error", "[residual]") {
  const SignalBlock r = MakeResidual(40, 20);
  size_t last_bytes = 0;
  double last_err = 1e300;
  for (int bits = 2; bits <= 12; bits += 2) {
    auto enc = EncodeLiftResidual(r, bits);
    REQUIRE(enc.ok());
    const double err = (enc->reconstruction - r).norm();
    CHECK(enc->bytes.size() > last_bytes);
    CHECK(err < last_err);
    last_bytes = enc->bytes.size();
    last_err = err;
  }
}

TEST_CASE("lift coder: the in-place encoding gives the same bytes and frees the block", "[residual]") {
  for (int bits : {2, 6, 12}) {
    const SignalBlock r = MakeResidual(20, 10);
    auto enc = EncodeLiftResidual(r, bits);
    REQUIRE(enc.ok());
    SignalBlock consumed = r;
    auto in_place = EncodeLiftResidualInPlace(&consumed, bits);
    REQUIRE(in_place.ok());
    CHECK(in_place->bytes == enc->bytes);
    CHECK(in_place->step == enc->step);
    CHECK(in_place->reconstruction.size() == 0);
    CHECK(consumed.size() == 0);
  }
  // Blocks of many pages (the half past the levels is released), with and
  // without the spatial prediction of a triangle strip.
  const int v = 3000;
  TriangleMatrix strip(v - 2, 3);
  for (int i = 0; i + 2 < v; ++i) strip.row(i) << i, i + 1, i + 2;
  const StatusOr<CsrAdjacency> adjacency = BuildVertexAdjacency(strip, v);
  REQUIRE(adjacency.ok());
  for (const CsrAdjacency* spatial : {static_cast<const CsrAdjacency*>(nullptr), &*adjacency}) {
    const SignalBlock r = MakeResidual(64, v);
    auto enc = EncodeLiftResidual(r, 8, spatial);
    REQUIRE(enc.ok());
    SignalBlock consumed = r;
    auto in_place = EncodeLiftResidualInPlace(&consumed, 8, spatial);
    REQUIRE(in_place.ok());
    CHECK(in_place->bytes == enc->bytes);
    CHECK(consumed.size() == 0);
  }
}

TEST_CASE("lift coder: bad bits and non-finite input are errors", "[residual]") {
  SignalBlock r = MakeResidual(8, 2);
  CHECK_FALSE(EncodeLiftResidual(r, 0).ok());
  CHECK_FALSE(EncodeLiftResidual(r, 25).ok());
  r(3, 2) = NAN;
  CHECK_FALSE(EncodeLiftResidual(r, 8).ok());
}

TEST_CASE("lift coder: truncated or flipped payloads give errors, never crashes", "[residual]") {
  const SignalBlock r = MakeResidual(12, 4);
  auto enc = EncodeLiftResidual(r, 6);
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& b = enc->bytes;
  for (size_t n = 0; n < b.size(); ++n) {
    auto d = DecodeLiftResidual(std::span<const uint8_t>(b.data(), n), 12, 12, "cut");
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
  }
  int errors = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    std::vector<uint8_t> bad = b;
    bad[i] ^= 0xA5;
    auto d = DecodeLiftResidual(bad, 12, 12, "flip");
    if (!d.ok())
      ++errors;
    else
      CHECK(d->allFinite());
  }
  CHECK(errors > 0);
}

TEST_CASE("coefficient coding: round trip of wide-range integers for every band layout", "[residual]") {
  IntSignalBlock q(23, 9);
  for (int t = 0; t < 23; ++t)
    for (int c = 0; c < 9; ++c) q(t, c) = (t * 7919 + c * 104729) % 2001 - 1000 + (t == 5 ? 2000000000 : 0);
  q(0, 0) = INT32_MIN;
  for (const CoefficientBands& bands : {DctBands(23), LiftingBands(23)}) {
    const std::vector<uint8_t> bytes = EncodeCoefficients(q, bands);
    IntSignalBlock out(23, 9);
    REQUIRE(DecodeCoefficients(bytes, bands, out.cols(), "coeff", &out).ok());
    CHECK(out == q);
  }
}

}  // namespace
}  // namespace famc
