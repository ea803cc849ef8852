#include <random>

#include <catch2/catch.hpp>

#include "codec/baselines/o3dgc_decoder.h"
#include "codec/baselines/o3dgc_encoder.h"
#include "tests/codec/baselines/baseline_test_util.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::testing::BaselineCoder;
using famc::testing::ChunksOf;
using famc::testing::EncodeDecode;
using famc::testing::GridErrorInSteps;

namespace {

// Forward then inverse must give `x` back exactly.
void CheckLiftRoundTrip(const std::vector<int64_t>& x, int levels) {
  std::vector<int64_t> y = x, scratch;
  REQUIRE(Lift53Forward(y, levels, &scratch));
  REQUIRE(Lift53Inverse(y, levels, &scratch));
  REQUIRE(y == x);
}

}  // namespace

TEST_CASE("o3dgc: 5/3 lifting is exactly invertible for every length 1..200", "[baselines]") {
  std::mt19937_64 rng(6);
  const int64_t extreme = (int64_t{1} << 24) - 1;  // |k_t − k_0| at q = 24
  std::uniform_int_distribution<int64_t> any(-extreme, extreme), small(-3, 3);
  for (int n = 1; n <= 200; ++n) {
    INFO("length " << n);
    for (int levels : {0, 1, 2, 5}) {
      std::vector<int64_t> x(n);
      for (auto& v : x) v = any(rng);
      CheckLiftRoundTrip(x, levels);
      for (int i = 0; i < n; ++i) x[i] = (i % 2 ? extreme : -extreme);  // worst alternation
      CheckLiftRoundTrip(x, levels);
      int64_t walk = 0;  // a smooth trajectory, as on real data
      for (auto& v : x) v = walk += small(rng);
      CheckLiftRoundTrip(x, levels);
    }
  }
}

TEST_CASE("o3dgc: 5/3 lifting bands, constants and linear ramps", "[baselines]") {
  std::vector<int64_t> scratch;
  for (int n : {1, 2, 3, 7, 8, 39, 64, 399}) {
    INFO("length " << n);
    // A constant is all low band: every detail is 0, the one low coefficient is the constant.
    std::vector<int64_t> x(n, -77);
    REQUIRE(Lift53Forward(x, 0, &scratch));
    CHECK(x[0] == -77);
    for (int i = 1; i < n; ++i) CHECK(x[i] == 0);
    // The band map: one low coefficient, level j holds n_{j−1} − n_j positions,
    // in the order low, coarsest ... finest.
    const std::vector<uint8_t> bands = Lift53Bands(n, 0);
    const int levels = Lift53Levels(n, 0);
    CHECK(std::count(bands.begin(), bands.end(), 0) == 1);
    int len = n;
    for (int j = 1; j <= levels; ++j) {
      const int next = (len + 1) / 2;
      CHECK(std::count(bands.begin(), bands.end(), j) == len - next);
      len = next;
    }
    CHECK(std::is_sorted(bands.rbegin(), bands.rend() - 1));  // after the low band
    // A ramp has zero details away from the right border of the finest level.
    for (int i = 0; i < n; ++i) x[i] = 5 * i + 3;
    REQUIRE(Lift53Forward(x, 1, &scratch));
    const int half = (n + 1) / 2;
    for (int i = half; i + 1 < n; ++i) CHECK(x[i] == 0);
  }
  CHECK(Lift53Levels(200, 0) == 8);
  CHECK(Lift53Levels(200, 3) == 3);
  CHECK(Lift53Levels(1, 0) == 0);
  // A value beyond the coefficient bound is refused, not wrapped.
  std::vector<int64_t> big = {kO3dgcMaxCoefficient + 1, 0, 0};
  CHECK_FALSE(Lift53Forward(big, 0, &scratch));
  big = {0, kO3dgcMaxCoefficient, -kO3dgcMaxCoefficient, kO3dgcMaxCoefficient};
  CHECK_FALSE(Lift53Inverse(big, 0, &scratch));
}

TEST_CASE("o3dgc: synthetic round trip within half a grid step, same grid as quant-zstd", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(9, 40);
  const auto o3dgc = famc::testing::CheckGridCoderRoundTrips(a, "o3dgc");
  // The transform is lossless, so the decoded positions are quant-zstd's grid values.
  const auto qz = famc::testing::CheckGridCoderRoundTrips(a, "quant-zstd");
  for (size_t i = 0; i < o3dgc.size(); ++i) CHECK(o3dgc[i].decoded.positions() == qz[i].decoded.positions());
  // Fewer levels and a short escape give other bytes, the same positions.
  const auto full = EncodeDecode(a, *BaselineCoder("o3dgc"));
  const auto one = EncodeDecode(a, *BaselineCoder("o3dgc", {{"levels", "1"}, {"escape", "1"}}));
  CHECK(one.decoded.positions() == full.decoded.positions());
  CHECK(one.encoded.bytes != full.encoded.bytes);
}

TEST_CASE("o3dgc: one frame, no triangles, a flat axis, a static sequence", "[baselines]") {
  Animation a = famc::testing::MakeTestAnimation(1, 5);
  a.set_triangles(TriangleMatrix(0, 3));
  const auto one = EncodeDecode(a, *BaselineCoder("o3dgc"));
  CHECK(one.decoded.num_triangles() == 0);
  CHECK(one.encoded.stream_bytes[RateCategory::kResidual] == 0u);
  Animation flat = famc::testing::MakeTestAnimation(3, 6);
  for (int f = 0; f < 3; ++f)
    for (int v = 0; v < 6; ++v) flat.vertex(f, v).z() = 2.5;
  const auto rt = EncodeDecode(flat, *BaselineCoder("o3dgc"));
  for (int f = 0; f < 3; ++f)
    for (int v = 0; v < 6; ++v) CHECK(rt.decoded.vertex(f, v).z() == 2.5);
  // Nothing moves: the densest stream the coder can write (values per byte
  // near MaxBinsInStream's bound) must pass the decoder's size check.
  Animation still = famc::testing::MakeTestAnimation(400, 60);
  for (int f = 1; f < 400; ++f) still.mutable_positions().row(f) = still.positions().row(0);
  const auto st = EncodeDecode(still, *BaselineCoder("o3dgc"));
  const double values = 3.0 * 60 * 399;
  INFO("residual bytes " << st.encoded.stream_bytes[RateCategory::kResidual]);
  CHECK(values / st.encoded.stream_bytes[RateCategory::kResidual] > 100);
}

TEST_CASE("o3dgc: faerie round trip and the q ladder (error never up, bytes never down)", "[baselines]") {
  const Animation a = famc::testing::LoadFaerie();
  double last_err = 1e300;
  size_t last_bytes = 0;
  for (int q : {4, 6, 8, 10, 12, 16}) {
    const auto rt = EncodeDecode(a, *BaselineCoder("o3dgc", {{"q", std::to_string(q)}}));
    INFO("q = " << q);
    CHECK(GridErrorInSteps(a, rt.decoded, q) <= 0.5 + 1e-9);
    const double err = famc::testing::Rmse(a, rt.decoded);
    CHECK(err <= last_err);
    CHECK(rt.encoded.bytes.size() >= last_bytes);
    last_err = err;
    last_bytes = rt.encoded.bytes.size();
  }
  // The temporal transform pays: a single lifting level costs more than the full pyramid.
  const auto full = EncodeDecode(a, *BaselineCoder("o3dgc"));
  const auto one = EncodeDecode(a, *BaselineCoder("o3dgc", {{"levels", "1"}}));
  CHECK(full.encoded.stream_bytes[RateCategory::kResidual] < one.encoded.stream_bytes[RateCategory::kResidual]);
}

TEST_CASE("o3dgc: corrupt streams give errors", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(6, 30);
  const auto rt = EncodeDecode(a, *BaselineCoder("o3dgc"));
  famc::testing::CheckCorruptStreamsFail(rt.encoded.bytes);

  // Behind the CRCs: the decoder's own checks on damaged payloads.
  const O3dgcOptions o;
  auto enc = EncodeO3dgc(a, o);
  REQUIRE(enc.ok());
  REQUIRE(DecodeO3dgc(ChunksOf(*enc, a), o).ok());
  SECTION("every truncation of frame 0 or the residual fails") {
    famc::testing::CheckPayloadTruncationsFail(*enc, a, [&](const BaselineChunks& c) { return DecodeO3dgc(c, o); });
  }
  SECTION("a non-finite grid box, other options, a wrong or hostile frame count") {
    std::vector<uint8_t> f0 = enc->frame0;
    f0[7] = 0x7f, f0[6] = 0xf0;  // min_x = +inf
    BaselineChunks c = ChunksOf(*enc, a);
    c.frame0 = f0;
    auto d = DecodeO3dgc(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("frame0") != std::string::npos);
    c = ChunksOf(*enc, a);
    O3dgcOptions other;
    other.escape = 3;  // the decoder reads the bins with another binarization
    CHECK_FALSE(DecodeO3dgc(c, other).ok());
    c.num_frames = 12;  // twice the trajectories' length
    d = DecodeO3dgc(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("residual") != std::string::npos);
    c.num_frames = 1 << 22;  // hostile: refused before any allocation of its size
    d = DecodeO3dgc(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("cannot fit in an arithmetic stream") != std::string::npos);
  }
  SECTION("flipped bytes anywhere never crash; grid indices stay checked") {
    // From byte 48 of frame 0 on: a flipped box is the "infinite box" case above.
    famc::testing::CheckPayloadFlipsNeverCrash(
        *enc, a, [&](const BaselineChunks& c) { return DecodeO3dgc(c, o); }, 48);
  }
}

TEST_CASE("o3dgc: invalid and unknown parameters are refused naming the key", "[baselines]") {
  auto coder = BaselineCoder("o3dgc");
  CHECK(coder->Descriptor() == "o3dgc:q=10,levels=0,escape=32");
  famc::testing::CheckRefused(*coder, "q", "0");
  famc::testing::CheckRefused(*coder, "q", "25");
  famc::testing::CheckRefused(*coder, "levels", "-1");
  famc::testing::CheckRefused(*coder, "levels", "31");
  famc::testing::CheckRefused(*coder, "escape", "0");
  famc::testing::CheckRefused(*coder, "escape", "33");
  famc::testing::CheckRefused(*coder, "level", "3");
  for (auto [field, o] : {std::pair{"q", O3dgcOptions{.q = 30}}, std::pair{"levels", O3dgcOptions{.levels = 99}},
                          std::pair{"escape", O3dgcOptions{.escape = -2}}}) {
    const Status s = o.Validate();
    INFO(field);
    REQUIRE_FALSE(s.ok());
    CHECK(s.message().find(field) != std::string::npos);
    CHECK_FALSE(EncodeO3dgc(famc::testing::MakeTestAnimation(2, 4), o).ok());
    CHECK_FALSE(DecodeO3dgc(BaselineChunks{}, o).ok());
  }
}
