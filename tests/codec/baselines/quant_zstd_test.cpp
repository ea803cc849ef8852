#include <catch2/catch.hpp>

#include "codec/baselines/quant_zstd_decoder.h"
#include "codec/baselines/quant_zstd_encoder.h"
#include "tests/codec/baselines/baseline_test_util.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::testing::BaselineCoder;
using famc::testing::ChunksOf;
using famc::testing::EncodeDecode;
using famc::testing::GridErrorInSteps;

TEST_CASE("quant-zstd: synthetic round trip within half a grid step, frame 0 in the frame0 category", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(9, 40);
  famc::testing::CheckGridCoderRoundTrips(a, "quant-zstd");
  // The error really is quantization: q = 24 is far finer than q = 6.
  auto fine = EncodeDecode(a, *BaselineCoder("quant-zstd", {{"q", "24"}}));
  auto coarse = EncodeDecode(a, *BaselineCoder("quant-zstd", {{"q", "6"}}));
  CHECK(famc::testing::Rmse(a, fine.decoded) < 1e-3 * famc::testing::Rmse(a, coarse.decoded));
}

TEST_CASE("quant-zstd: one frame, no triangles, a flat axis", "[baselines]") {
  Animation a = famc::testing::MakeTestAnimation(1, 5);
  a.set_triangles(TriangleMatrix(0, 3));
  const auto one = EncodeDecode(a, *BaselineCoder("quant-zstd"));
  CHECK(one.decoded.num_triangles() == 0);
  Animation flat = famc::testing::MakeTestAnimation(3, 6);
  for (int f = 0; f < 3; ++f)
    for (int v = 0; v < 6; ++v) flat.vertex(f, v).z() = 2.5;
  const auto rt = EncodeDecode(flat, *BaselineCoder("quant-zstd"));
  for (int f = 0; f < 3; ++f)
    for (int v = 0; v < 6; ++v) CHECK(rt.decoded.vertex(f, v).z() == 2.5);
}

TEST_CASE("quant-zstd: faerie round trip and the q ladder (error never up, bytes never down)", "[baselines]") {
  const Animation a = famc::testing::LoadFaerie();
  double last_err = 1e300;
  size_t last_bytes = 0;
  for (int q : {4, 6, 8, 10, 12, 16}) {
    const auto rt = EncodeDecode(a, *BaselineCoder("quant-zstd", {{"q", std::to_string(q)}, {"level", "3"}}));
    INFO("q = " << q);
    CHECK(GridErrorInSteps(a, rt.decoded, q) <= 0.5 + 1e-9);
    const double err = famc::testing::Rmse(a, rt.decoded);
    CHECK(err <= last_err);
    CHECK(rt.encoded.bytes.size() >= last_bytes);
    last_err = err;
    last_bytes = rt.encoded.bytes.size();
  }
  // A higher zstd level never produces more bytes on this model.
  const auto fast = EncodeDecode(a, *BaselineCoder("quant-zstd", {{"level", "1"}}));
  const auto slow = EncodeDecode(a, *BaselineCoder("quant-zstd", {{"level", "19"}}));
  CHECK(slow.encoded.bytes.size() < fast.encoded.bytes.size());
  CHECK(slow.decoded.positions() == fast.decoded.positions());
}

TEST_CASE("quant-zstd: corrupt streams give errors", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(6, 30);
  const auto rt = EncodeDecode(a, *BaselineCoder("quant-zstd"));
  famc::testing::CheckCorruptStreamsFail(rt.encoded.bytes);

  // Behind the CRCs: the decoder's own checks on damaged payloads.
  auto enc = EncodeQuantZstd(a, QuantZstdOptions{});
  REQUIRE(enc.ok());
  const QuantZstdOptions o;
  REQUIRE(DecodeQuantZstd(ChunksOf(*enc, a), o).ok());
  SECTION("every truncation of frame 0 or the residual fails") {
    famc::testing::CheckPayloadTruncationsFail(*enc, a, [&](const BaselineChunks& c) { return DecodeQuantZstd(c, o); });
  }
  SECTION("a non-finite grid box, a bad order or width byte, a wrong frame count") {
    std::vector<uint8_t> f0 = enc->frame0;
    f0[7] = 0x7f, f0[6] = 0xf0;  // min_x = +inf
    BaselineChunks c = ChunksOf(*enc, a);
    c.frame0 = f0;
    auto d = DecodeQuantZstd(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("frame0") != std::string::npos);
    std::vector<uint8_t> res = enc->residual;
    res[0] = 2;
    c = ChunksOf(*enc, a);
    c.residual = res;
    CHECK_FALSE(DecodeQuantZstd(c, o).ok());
    res = enc->residual;
    res[1] = 0;
    c.residual = res;
    CHECK_FALSE(DecodeQuantZstd(c, o).ok());
    c = ChunksOf(*enc, a);
    c.num_frames = 7;  // the zstd frame declares 5 rows of differences, not 6
    d = DecodeQuantZstd(c, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("residual") != std::string::npos);
    c.num_frames = 1 << 27;  // hostile: refused before any allocation of its size
    CHECK_FALSE(DecodeQuantZstd(c, o).ok());
  }
  SECTION("flipped bytes anywhere never crash; grid indices stay checked") {
    famc::testing::CheckPayloadFlipsNeverCrash(
        *enc, a, [&](const BaselineChunks& c) { return DecodeQuantZstd(c, o); }, SIZE_MAX);
  }
}

TEST_CASE("quant-zstd: invalid and unknown parameters are refused naming the key", "[baselines]") {
  auto coder = BaselineCoder("quant-zstd");
  CHECK(coder->Descriptor() == "quant-zstd:q=10,level=19");
  famc::testing::CheckRefused(*coder, "q", "0");
  famc::testing::CheckRefused(*coder, "q", "25");
  famc::testing::CheckRefused(*coder, "q", "8.5");
  famc::testing::CheckRefused(*coder, "level", "23");
  famc::testing::CheckRefused(*coder, "qCoord", "8");
  QuantZstdOptions o;
  o.level = 0;
  const Status s = o.Validate();
  REQUIRE_FALSE(s.ok());
  CHECK(s.message().find("level") != std::string::npos);
  CHECK_FALSE(EncodeQuantZstd(famc::testing::MakeTestAnimation(2, 4), o).ok());
}
