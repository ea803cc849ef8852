#include <cmath>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/baselines/kg_pca_decoder.h"
#include "codec/baselines/kg_pca_encoder.h"
#include "tests/codec/baselines/baseline_test_util.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::testing::BaselineCoder;
using famc::testing::ChunksOf;
using famc::testing::EncodeDecode;

namespace {

// mean + Σ_{i<rank} shape_i · smooth_i(t): an animation of exactly that rank
// (frames 1..F−1 centred), on a V-vertex strip.
Animation LowRankAnimation(int frames, int vertices, int rank) {
  Animation a = famc::testing::MakeTestAnimation(frames, vertices);
  for (int f = 0; f < frames; ++f)
    for (int v = 0; v < vertices; ++v) {
      Eigen::Vector3d p(0.1 * v, std::cos(0.2 * v), 0.3 * (v % 3));
      for (int i = 0; i < rank; ++i) {
        const Eigen::Vector3d shape(std::sin(0.37 * (i + 1) * v), std::cos(0.21 * (i + 2) * v + i),
                                    std::sin(0.11 * v * (i + 1) + 0.5));
        p += (0.5 / (i + 1)) * std::sin(0.09 * (i + 1) * f + i) * shape;
      }
      a.vertex(f, v) = p;
    }
  return a;
}

// RMSE over frames 1..F−1 only (the PCA part).
double RmseAfterFrame0(const Animation& a, const Animation& d) {
  const int n = a.num_frames() - 1;
  return (a.positions().bottomRows(n) - d.positions().bottomRows(n)).norm() /
         std::sqrt(static_cast<double>(n) * a.positions().cols());
}

}  // namespace

TEST_CASE("kg-pca: synthetic round trip, frame 0 on its grid in the frame0 category", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(9, 40);
  for (int q : {1, 6, 12, 24}) {
    auto coder = BaselineCoder("kg-pca", {{"q", std::to_string(q)}});
    const auto rt = EncodeDecode(a, *coder);
    INFO("q = " << q);
    const double step_q = std::ldexp(a.Diagonal0(), -q);
    CHECK((a.frame(0) - rt.decoded.frame(0)).cwiseAbs().maxCoeff() <= step_q / 2 * (1 + 1e-9));
    CHECK(rt.decoded.metadata().fps == 30.0);
    const StreamBytes& sb = rt.encoded.stream_bytes;
    CHECK(sb[RateCategory::kFrame0] > kKgPcaFrame0HeaderBytes);
    CHECK(sb[RateCategory::kResidual] > kKgPcaResidualHeaderBytes + 4);
    CHECK(sb[RateCategory::kAffine] == 0u);
  }
  // Finer q: far smaller error.
  const auto fine = EncodeDecode(a, *BaselineCoder("kg-pca", {{"q", "20"}}));
  const auto coarse = EncodeDecode(a, *BaselineCoder("kg-pca", {{"q", "6"}}));
  CHECK(famc::testing::Rmse(a, fine.decoded) < 1e-3 * famc::testing::Rmse(a, coarse.decoded));
  // One frame (no residual chunk), no triangles; a static sequence (rank 0).
  Animation one = famc::testing::MakeTestAnimation(1, 5);
  one.set_triangles(TriangleMatrix(0, 3));
  CHECK(EncodeDecode(one, *BaselineCoder("kg-pca")).decoded.num_triangles() == 0);
  Animation still = famc::testing::MakeTestAnimation(6, 7);
  for (int f = 1; f < 6; ++f) still.frame(f) = still.frame(0);
  KgPcaStats stats;
  REQUIRE(EncodeKgPca(still, KgPcaOptions{}, &stats).ok());
  CHECK(stats.components == 0);
  const auto rt = EncodeDecode(still, *BaselineCoder("kg-pca"));
  CHECK(famc::testing::Rmse(still, rt.decoded) < std::ldexp(still.Diagonal0(), -10));
}

TEST_CASE("kg-pca: a rank-3 animation with 3 components reaches quantization noise, auto r finds 3", "[baselines]") {
  const Animation a = LowRankAnimation(60, 80, 3);
  const int q = 12;
  const double step_q = std::ldexp(a.Diagonal0(), -q);
  KgPcaOptions o;
  o.q = q;
  o.r = 3;
  KgPcaStats stats;
  auto three = EncodeKgPca(a, o, &stats);
  REQUIRE(three.ok());
  CHECK(stats.components == 3);
  CHECK(stats.rank == 3);
  // The q-bit budget: squared error (1 − σ)·Δ_q²/12 per coordinate for the
  // quantization alone (the truncation is 0 here): quantization noise.
  const double err3 = RmseAfterFrame0(a, three->reconstruction);
  const double expected = std::sqrt(1 - kKgPcaTruncationShare) * step_q / std::sqrt(12.0);
  CHECK(err3 < 1.3 * expected);
  CHECK(err3 > 0.3 * expected);
  o.r = 1;
  auto one = EncodeKgPca(a, o, &stats);
  REQUIRE(one.ok());
  CHECK(RmseAfterFrame0(a, one->reconstruction) > 20 * err3);
  // Automatic r: 3 at this q (the discarded components are numerically 0);
  // coarser budgets never ask for more.
  for (int qq : {4, 8, 12, 16}) {
    o.q = qq;
    o.r = 0;
    REQUIRE(EncodeKgPca(a, o, &stats).ok());
    INFO("q = " << qq);
    CHECK(stats.components <= 3);
    if (qq >= 12) CHECK(stats.components == 3);
    CHECK(stats.truncation_sq <= kKgPcaTruncationShare * stats.budget_sq);
  }
  // Prediction pays on smooth coefficient series: order 2 needs fewer bytes
  // than none, at the same steps.
  o.q = 12;
  o.order = 0;
  auto flat = EncodeKgPca(a, o);
  o.order = 2;
  auto lpc = EncodeKgPca(a, o);
  REQUIRE(flat.ok());
  REQUIRE(lpc.ok());
  CHECK(lpc->residual.size() < flat->residual.size());
  // Both closed loops keep the error at the quantizer's.
  CHECK(std::abs(RmseAfterFrame0(a, flat->reconstruction) / RmseAfterFrame0(a, lpc->reconstruction) - 1) < 0.2);
}

TEST_CASE("kg-pca: faerie round trip and the q ladder (error never up, bytes never down)", "[baselines]") {
  const Animation a = famc::testing::LoadFaerie();
  double last_err = 1e300;
  size_t last_bytes = 0;
  for (int q : {4, 6, 8, 10, 12}) {
    const auto rt = EncodeDecode(a, *BaselineCoder("kg-pca", {{"q", std::to_string(q)}}));
    INFO("q = " << q);
    const double err = famc::testing::Rmse(a, rt.decoded);
    CHECK(err <= last_err);
    CHECK(rt.encoded.bytes.size() >= last_bytes);
    // Within the q-bit budget (Δ_q / sqrt(12)), with some slack.
    CHECK(RmseAfterFrame0(a, rt.decoded) < 1.5 * std::ldexp(a.Diagonal0(), -q) / std::sqrt(12.0));
    last_err = err;
    last_bytes = rt.encoded.bytes.size();
  }
}

TEST_CASE("kg-pca: the stream is the same with 1 and 2 OpenMP threads", "[baselines]") {
  const Animation a = famc::testing::LoadFaerie();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = EncodeKgPca(a, KgPcaOptions{});
  omp_set_num_threads(2);
  const auto two = EncodeKgPca(a, KgPcaOptions{});
  const auto dec = two.ok() ? DecodeKgPca(ChunksOf(*two, a), KgPcaOptions{}) : StatusOr<Animation>(InternalError(""));
  omp_set_num_threads(saved);
  REQUIRE(one.ok());
  REQUIRE(two.ok());
  CHECK(one->frame0 == two->frame0);
  CHECK(one->residual == two->residual);
  CHECK(one->reconstruction.positions() == two->reconstruction.positions());
  REQUIRE(dec.ok());
  CHECK(dec->positions() == one->reconstruction.positions());
}

TEST_CASE("kg-pca: corrupt streams give errors", "[baselines]") {
  const Animation a = LowRankAnimation(12, 20, 4);
  const auto rt = EncodeDecode(a, *BaselineCoder("kg-pca"));
  famc::testing::CheckCorruptStreamsFail(rt.encoded.bytes);

  // Behind the CRCs: the decoder's own checks on damaged payloads.
  KgPcaOptions o;
  o.r = 4;
  auto enc = EncodeKgPca(a, o);
  REQUIRE(enc.ok());
  REQUIRE(DecodeKgPca(ChunksOf(*enc, a), o).ok());
  SECTION("every truncation of frame 0 or the residual fails") {
    famc::testing::CheckPayloadTruncationsFail(*enc, a, [&](const BaselineChunks& c) { return DecodeKgPca(c, o); });
  }
  SECTION("bad steps, counts, order, mode; a hostile frame count") {
    const auto fails_naming = [&](std::vector<uint8_t> res, const char* what) {
      BaselineChunks c = ChunksOf(*enc, a);
      c.residual = res;
      const auto d = DecodeKgPca(c, o);
      INFO(what);
      REQUIRE_FALSE(d.ok());
      CHECK(d.status().message().find("residual") != std::string::npos);
      CHECK(d.status().message().find(what) != std::string::npos);
    };
    std::vector<uint8_t> res = enc->residual;
    res[7] = 0xff, res[6] = 0xf0;  // Δ_c = NaN
    fails_naming(res, "coefficient step");
    res = enc->residual;
    res[8] = 0xff, res[9] = 0xff;  // r far above min(F−1, 3V)
    fails_naming(res, "component count");
    res = enc->residual;
    res[12] = 9;
    fails_naming(res, "LPC order");
    res = enc->residual;
    res[13] = 2;
    fails_naming(res, "mean mode");
    std::vector<uint8_t> f0 = enc->frame0;
    f0[31] = 0x80;  // Δ_q < 0
    BaselineChunks c = ChunksOf(*enc, a);
    c.frame0 = f0;
    auto d = DecodeKgPca(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("frame0") != std::string::npos);
    c = ChunksOf(*enc, a);
    c.num_frames = 1 << 20;  // hostile: refused from the stream sizes before allocating
    d = DecodeKgPca(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("cannot fit") != std::string::npos);
  }
  SECTION("flipped bytes anywhere never crash") {
    famc::testing::CheckPayloadFlipsNeverCrash(*enc, a, [&](const BaselineChunks& c) { return DecodeKgPca(c, o); });
  }
}

TEST_CASE("kg-pca: invalid and unknown parameters are refused naming the key", "[baselines]") {
  auto coder = BaselineCoder("kg-pca");
  CHECK(coder->Descriptor() == "kg-pca:q=10,r=0,order=2");
  famc::testing::CheckRefused(*coder, "q", "0");
  famc::testing::CheckRefused(*coder, "q", "25");
  famc::testing::CheckRefused(*coder, "r", "-1");
  famc::testing::CheckRefused(*coder, "order", "9");
  famc::testing::CheckRefused(*coder, "qCoord", "8");
  for (auto [field, options] : {std::pair{"q", KgPcaOptions{0, 0, 2}}, std::pair{"r", KgPcaOptions{10, -2, 2}},
                                std::pair{"order", KgPcaOptions{10, 0, -1}}}) {
    const Status s = options.Validate();
    INFO(field);
    REQUIRE_FALSE(s.ok());
    CHECK(s.message().find(std::string("kg-pca: ") + field) != std::string::npos);
    CHECK_FALSE(EncodeKgPca(famc::testing::MakeTestAnimation(2, 4), options).ok());
  }
}
