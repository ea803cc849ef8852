#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/ld/ld_decoder.h"
#include "codec/ld/ld_encoder.h"
#include "famc_test_paths.h"
#include "tests/codec/ld/ld_test_util.h"

namespace famc {
namespace {

using ld_test::Animate;
using ld_test::Grid;
using ld_test::Icosphere;

constexpr LdPredictor kPredictors[] = {LdPredictor::kDelta, LdPredictor::kLinear, LdPredictor::kRotationInvariant};

double Rmse(const SignalBlock& a, const SignalBlock& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size() / 3));
}

LdParams Params(int qld, LdPredictor pred, int p = 4, int b = 2) {
  LdParams params;
  params.qLD = qld;
  params.predictor = pred;
  params.p_distance = p;
  params.b_levels = b;
  return params;
}

TEST_CASE("ld coder: decode equals the encoder reconstruction, error within half a bin", "[ld]") {
  const auto sphere = Icosphere(2);
  const auto grid = Grid(9);
  for (const auto* mesh : {&sphere, &grid}) {
    for (int n : {1, 5, 13}) {
      const SignalBlock s = Animate(*mesh, n);
      for (LdPredictor pred : kPredictors)
        for (auto [p, b] : {std::pair{4, 2}, std::pair{1, 0}, std::pair{3, 2}, std::pair{8, 3}}) {
          INFO("n " << n << " predictor " << static_cast<int>(pred) << " p " << p << " b " << b);
          auto enc = EncodeLdResidual(s, mesh->triangles, Params(8, pred, p, b));
          REQUIRE(enc.ok());
          auto dec = DecodeLdResidual(enc->bytes, n, static_cast<int>(s.cols()), mesh->triangles, "ld");
          REQUIRE(dec.ok());
          CHECK(*dec == enc->reconstruction);  // bit-identical
          for (int j = 0; j < 3; ++j) {
            double lo = 1e300, hi = -1e300;
            for (int t = 0; t < n; ++t)
              for (Eigen::Index c = j; c < s.cols(); c += 3) lo = std::min(lo, s(t, c)), hi = std::max(hi, s(t, c));
            const double half_bin = std::ldexp(hi - lo, -8) / 2;
            for (int t = 0; t < n; ++t)
              for (Eigen::Index c = j; c < s.cols(); c += 3)
                REQUIRE(std::abs(enc->reconstruction(t, c) - s(t, c)) <= half_bin * (1 + 1e-9) + 1e-12);
          }
        }
    }
  }
}

TEST_CASE("ld coder: the in-place encoding gives the same bytes and frees the block", "[ld]") {
  // Its closed loop overwrites each value with its reconstruction: the same
  // bytes prove that no prediction reads a value not yet coded.
  const auto sphere = Icosphere(2);
  const auto grid = Grid(9);
  for (const auto* mesh : {&sphere, &grid})
    for (int n : {1, 13})
      for (LdPredictor pred : kPredictors)
        for (auto [p, b] : {std::pair{4, 2}, std::pair{1, 0}, std::pair{8, 3}}) {
          INFO("n " << n << " predictor " << static_cast<int>(pred) << " p " << p << " b " << b);
          const SignalBlock s = Animate(*mesh, n);
          auto enc = EncodeLdResidual(s, mesh->triangles, Params(7, pred, p, b));
          REQUIRE(enc.ok());
          SignalBlock consumed = s;
          auto in_place = EncodeLdResidualInPlace(&consumed, mesh->triangles, Params(7, pred, p, b));
          REQUIRE(in_place.ok());
          CHECK(in_place->bytes == enc->bytes);
          CHECK(in_place->step == enc->step);
          CHECK(in_place->reconstruction.size() == 0);
          CHECK(consumed.size() == 0);
        }
}

TEST_CASE("ld coder: temporal prediction pays: linear beats spatial-only I coding", "[ld]") {
  const auto sphere = Icosphere(3);
  const SignalBlock s = Animate(sphere, 17);
  auto all_p = EncodeLdResidual(s, sphere.triangles, Params(10, LdPredictor::kLinear, 1, 0));
  REQUIRE(all_p.ok());
  // One frame alone is an I frame: the 17-frame stream must cost far less than 17 of them.
  auto one = EncodeLdResidual(s.topRows(1), sphere.triangles, Params(10, LdPredictor::kLinear, 1, 0));
  REQUIRE(one.ok());
  CHECK(all_p->bytes.size() < 17 * one->bytes.size() / 2);
}

TEST_CASE("ld coder: coarser qLD never lowers the error, and costs fewer bytes", "[ld]") {
  const auto sphere = Icosphere(2);
  const SignalBlock s = Animate(sphere, 9);
  for (LdPredictor pred : kPredictors) {
    INFO("predictor " << static_cast<int>(pred));
    double last_err = 0;
    size_t last_bytes = SIZE_MAX;
    for (int q = 16; q >= 2; q -= 2) {
      auto enc = EncodeLdResidual(s, sphere.triangles, Params(q, pred));
      REQUIRE(enc.ok());
      const double err = Rmse(enc->reconstruction, s);
      CHECK(err >= last_err);
      CHECK(enc->bytes.size() <= last_bytes);
      last_err = err;
      last_bytes = enc->bytes.size();
    }
  }
}

TEST_CASE("ld coder: partial decodes are valid and improve as layers are added", "[ld]") {
  const auto sphere = Icosphere(3);
  const int n = 9;
  const SignalBlock s = Animate(sphere, n);
  const int cols = static_cast<int>(s.cols());
  for (LdPredictor pred : kPredictors) {
    INFO("predictor " << static_cast<int>(pred));
    auto enc = EncodeLdResidual(s, sphere.triangles, Params(12, pred));
    REQUIRE(enc.ok());
    auto layers = BuildLdLayers(sphere.triangles, cols / 3, 6);
    REQUIRE(layers.ok());
    const int L = layers->num_layers;
    REQUIRE(L >= 3);
    double last = 1e300;
    for (int m = 1; m <= L; ++m) {
      INFO("max_layers " << m);
      LdDecodeOptions o;
      o.max_layers = m;
      auto dec = DecodeLdResidual(enc->bytes, n, cols, sphere.triangles, "ld", o);
      REQUIRE(dec.ok());
      REQUIRE(dec->rows() == n);
      REQUIRE(dec->cols() == cols);
      REQUIRE(dec->allFinite());
      const double err = Rmse(*dec, s);
      CHECK(err < last);
      last = err;
      if (m == L) CHECK(*dec == enc->reconstruction);
    }
    // More layers than coded = all of them.
    LdDecodeOptions more;
    more.max_layers = L + 3;
    auto all = DecodeLdResidual(enc->bytes, n, cols, sphere.triangles, "ld", more);
    REQUIRE(all.ok());
    CHECK(*all == enc->reconstruction);
    // I/P frames only: the I/P rows are the full decode's, B rows interpolated.
    LdDecodeOptions ip;
    ip.ip_only = true;
    auto d = DecodeLdResidual(enc->bytes, n, cols, sphere.triangles, "ld", ip);
    REQUIRE(d.ok());
    REQUIRE(d->allFinite());
    for (int t : {0, 4, 8}) CHECK(d->row(t) == enc->reconstruction.row(t));
    CHECK(d->row(2) != enc->reconstruction.row(2));
    CHECK(((d->row(2) - 0.5 * (d->row(0) + d->row(4))).cwiseAbs().maxCoeff()) < 1e-12);
    CHECK(Rmse(*d, s) > Rmse(enc->reconstruction, s));
    CHECK(Rmse(*d, s) < 0.5 * Rmse(s, SignalBlock::Zero(n, cols)));
    // Both at once.
    ip.max_layers = 2;
    auto both = DecodeLdResidual(enc->bytes, n, cols, sphere.triangles, "ld", ip);
    REQUIRE(both.ok());
    CHECK(both->allFinite());
    CHECK(Rmse(*both, s) >= Rmse(*d, s));
  }
}

TEST_CASE("ld coder: bad parameters and inputs are errors", "[ld]") {
  const auto grid = Grid(4);
  SignalBlock s = Animate(grid, 3);
  for (auto [q, l, p, b, pr] : std::vector<std::tuple<int, int, int, int, int>>{{0, 6, 4, 2, 1},
                                                                                {25, 6, 4, 2, 1},
                                                                                {10, 0, 4, 2, 1},
                                                                                {10, 17, 4, 2, 1},
                                                                                {10, 6, 0, 2, 1},
                                                                                {10, 6, 5, 2, 1},
                                                                                {10, 6, 2, 0, 1},
                                                                                {10, 6, 4, -1, 1},
                                                                                {10, 6, 4, 2, 3}}) {
    LdParams params;
    params.qLD = q;
    params.layers = l;
    params.p_distance = p;
    params.b_levels = b;
    params.predictor = static_cast<LdPredictor>(pr);
    INFO(q << " " << l << " " << p << " " << b << " " << pr);
    CHECK_FALSE(params.Validate().ok());
    CHECK(EncodeLdResidual(s, grid.triangles, params).status().code() == StatusCode::kInvalidArgument);
  }
  CHECK(LdParams{}.Validate().ok());
  CHECK_FALSE(EncodeLdResidual(SignalBlock(2, 7), grid.triangles, LdParams{}).ok());
  s(1, 5) = NAN;
  auto nan = EncodeLdResidual(s, grid.triangles, LdParams{});
  REQUIRE_FALSE(nan.ok());
  CHECK(nan.status().message().find("row 1, column 5") != std::string::npos);
  // A constant component is coded exactly.
  SignalBlock flat = Animate(grid, 3);
  for (int t = 0; t < 3; ++t)
    for (Eigen::Index c = 2; c < flat.cols(); c += 3) flat(t, c) = 0.25;
  auto enc = EncodeLdResidual(flat, grid.triangles, LdParams{});
  REQUIRE(enc.ok());
  for (int t = 0; t < 3; ++t)
    for (Eigen::Index c = 2; c < flat.cols(); c += 3) CHECK(enc->reconstruction(t, c) == 0.25);
}

TEST_CASE("ld coder: truncated, padded or flipped payloads give errors, never crashes", "[ld]") {
  const auto sphere = Icosphere(1);
  const int n = 6;
  const SignalBlock s = Animate(sphere, n);
  const int cols = static_cast<int>(s.cols());
  auto enc = EncodeLdResidual(s, sphere.triangles, Params(6, LdPredictor::kRotationInvariant));
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& b = enc->bytes;
  for (size_t k = 0; k < b.size(); ++k) {
    auto d = DecodeLdResidual(std::span<const uint8_t>(b.data(), k), n, cols, sphere.triangles, "cut");
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
    CHECK(d.status().message().rfind("cut", 0) == 0);
  }
  std::vector<uint8_t> padded = b;
  padded.push_back(0);
  auto p = DecodeLdResidual(padded, n, cols, sphere.triangles, "pad");
  REQUIRE_FALSE(p.ok());
  CHECK(p.status().code() == StatusCode::kCorruptStream);
  CHECK(p.status().message().find("trailing") != std::string::npos);
  int errors = 0;
  for (size_t k = 0; k < b.size(); ++k)
    for (uint8_t mask : {uint8_t{1}, uint8_t{0xff}}) {
      std::vector<uint8_t> f = b;
      f[k] ^= mask;
      auto d = DecodeLdResidual(f, n, cols, sphere.triangles, "flip");
      if (!d.ok()) {
        ++errors;
        CHECK(
            (d.status().code() == StatusCode::kCorruptStream || d.status().code() == StatusCode::kUnsupportedVersion));
      } else {
        CHECK(d->allFinite());
      }
    }
  CHECK(errors > static_cast<int>(b.size()));  // most flips are caught
  // Another connectivity with a different layer count is refused.
  const auto other = Icosphere(0);
  SignalBlock small = Animate(other, n);
  auto enc2 = EncodeLdResidual(small, other.triangles, LdParams{});
  REQUIRE(enc2.ok());
  auto wrong = DecodeLdResidual(enc2->bytes, n, static_cast<int>(small.cols()), TriangleMatrix(0, 3), "mesh");
  REQUIRE_FALSE(wrong.ok());
  CHECK(wrong.status().code() == StatusCode::kCorruptStream);
}

TEST_CASE("ld coder: Chicken raw positions, every predictor, bit-identical and monotone in qLD", "[ld]") {
  SignalBlock s;
  TriangleMatrix tri;
  ld_test::ReadObjFrames(FAMC_DATA_DIR "/chicken", 1, 9, &s, &tri);
  const int cols = static_cast<int>(s.cols());
  for (LdPredictor pred : kPredictors) {
    INFO("predictor " << static_cast<int>(pred));
    double last_err = 0;
    for (int q : {12, 8, 5}) {
      auto enc = EncodeLdResidual(s, tri, Params(q, pred));
      REQUIRE(enc.ok());
      auto dec = DecodeLdResidual(enc->bytes, 9, cols, tri, "chicken");
      REQUIRE(dec.ok());
      CHECK(*dec == enc->reconstruction);
      const double err = Rmse(*dec, s);
      CHECK(err >= last_err);
      last_err = err;
    }
  }
}

}  // namespace
}  // namespace famc
