#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/residual/dct_decoder.h"
#include "codec/residual/dct_encoder.h"

namespace famc {
namespace {

SignalBlock MakeSmoothResidual(int n, int v) {
  SignalBlock r(n, 3 * v);
  for (int t = 0; t < n; ++t)
    for (int c = 0; c < 3 * v; ++c) r(t, c) = 0.02 * std::sin(0.15 * t * (1 + c % 4) + c) + 0.003 * (c % 3);
  return r;
}

TEST_CASE("dct coder: decode equals the encoder reconstruction bit for bit", "[residual]") {
  for (int n : {1, 2, 7, 31, 64}) {
    INFO("n = " << n);
    const SignalBlock r = MakeSmoothResidual(n, 6);
    auto enc = EncodeDctResidual(r, 8);
    REQUIRE(enc.ok());
    auto dec = DecodeDctResidual(enc->bytes, n, 18, "dct");
    REQUIRE(dec.ok());
    CHECK(*dec == enc->reconstruction);
  }
}

TEST_CASE("dct coder: the in-place encoding gives the same bytes without a copy and frees the block", "[residual]") {
  // The last block spans many pages (the half past the levels is released).
  for (const auto& [n, v] : std::vector<std::pair<int, int>>{{1, 6}, {7, 6}, {64, 6}, {64, 3000}}) {
    INFO("n = " << n << ", v = " << v);
    const SignalBlock r = MakeSmoothResidual(n, v);
    auto enc = EncodeDctResidual(r, 8);
    REQUIRE(enc.ok());
    SignalBlock transformed = r;
    auto in_place = EncodeDctResidualInPlace(&transformed, 8);
    REQUIRE(in_place.ok());
    CHECK(in_place->bytes == enc->bytes);
    CHECK(in_place->step == enc->step);
    CHECK(in_place->reconstruction.size() == 0);
    CHECK(transformed.size() == 0);  // freed once quantized
  }
  SignalBlock bad = MakeSmoothResidual(4, 2);
  bad(1, 1) = NAN;
  CHECK_FALSE(EncodeDctResidualInPlace(&bad, 8).ok());
}

// Orthonormal DCT: the time-domain squared error equals the coefficient
// squared error, at most (step/2)^2 per coefficient.
TEST_CASE("dct coder: error bounded by the coefficient quantization step", "[residual]") {
  const SignalBlock r = MakeSmoothResidual(40, 10);
  double last_err = 1e300;
  size_t last_bytes = 0;
  for (int bits = 3; bits <= 12; bits += 3) {
    auto enc = EncodeDctResidual(r, bits);
    REQUIRE(enc.ok());
    // max|c| <= sqrt(N) max|x| for an orthonormal transform.
    const double bound_step = std::sqrt(40.0) * r.cwiseAbs().maxCoeff() / ((1 << bits) - 1);
    const double err = (enc->reconstruction - r).norm();
    CHECK(err <= 0.5 * bound_step * std::sqrt(static_cast<double>(r.size())) + 1e-12);
    CHECK(err < last_err);
    CHECK(enc->bytes.size() > last_bytes);
    last_err = err;
    last_bytes = enc->bytes.size();
  }
}

TEST_CASE("dct coder: truncated or flipped payloads give errors, never crashes", "[residual]") {
  const SignalBlock r = MakeSmoothResidual(16, 4);
  auto enc = EncodeDctResidual(r, 6);
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& b = enc->bytes;
  for (size_t n = 0; n < b.size(); ++n) {
    auto d = DecodeDctResidual(std::span<const uint8_t>(b.data(), n), 16, 12, "cut");
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
  }
  int errors = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    std::vector<uint8_t> bad = b;
    bad[i] ^= 0xA5;
    auto d = DecodeDctResidual(bad, 16, 12, "flip");
    if (!d.ok())
      ++errors;
    else
      CHECK(d->allFinite());
  }
  CHECK(errors > 0);
  CHECK_FALSE(EncodeDctResidual(r, 0).ok());
  CHECK_FALSE(EncodeDctResidual(r, 25).ok());
}

}  // namespace
}  // namespace famc
