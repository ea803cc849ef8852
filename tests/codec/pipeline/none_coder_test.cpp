#include <catch2/catch.hpp>

#include "codec/pipeline/none_decoder.h"
#include "codec/pipeline/none_encoder.h"
#include "codec/pipeline/pipeline.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;

namespace {
std::unique_ptr<Coder> NoneCoder() {
  auto c = CoderRegistry::Builtin().Create("none");
  REQUIRE(c.ok());
  return std::move(c).value();
}
}  // namespace

TEST_CASE("none coder: decode reproduces the encoder's reconstruction bit for bit", "[pipeline]") {
  const Animation a = famc::testing::MakeTestAnimation(4, 7);
  auto enc = Encode(a, *NoneCoder());
  REQUIRE(enc.ok());
  auto dec = Decode(enc->bytes, "a.famc");
  REQUIRE(dec.ok());
  // Closed loop: exactly the same doubles, the same triangles.
  CHECK(dec->positions() == enc->reconstruction.positions());
  CHECK(dec->triangles() == a.triangles());
  CHECK(dec->metadata().fps == 30.0);
  CHECK(dec->metadata().source == "a.famc");
  // And those doubles are the input rounded to float32.
  for (Eigen::Index i = 0; i < a.positions().size(); ++i) {
    const double x = a.positions().data()[i];
    REQUIRE(dec->positions().data()[i] == static_cast<double>(static_cast<float>(x)));
  }
  // 1/3 is not a float: the rounding is really there.
  CHECK(dec->vertex(0, 0).z() != a.vertex(0, 0).z());
}

TEST_CASE("none coder: stream size and rate categories", "[pipeline]") {
  const int F = 4, V = 7, T = 5;
  const Animation a = famc::testing::MakeTestAnimation(F, V);
  auto coder = NoneCoder();
  auto enc = Encode(a, *coder);
  REQUIRE(enc.ok());
  const StreamBytes& sb = enc->stream_bytes;
  CHECK(sb.total() == enc->bytes.size());
  CHECK(sb[RateCategory::kFrame0] == 12u * T + 12u * V);
  CHECK(sb[RateCategory::kResidual] == 12u * V * (F - 1));
  CHECK(sb[RateCategory::kAffine] == 0);
  CHECK(enc->descriptor == "none");

  auto info = InspectStream(enc->bytes, "a.famc");
  REQUIRE(info.ok());
  CHECK(info->descriptor == "none");
  CHECK(info->header.num_vertices == V);
  CHECK(info->header.num_frames == F);
  CHECK(info->header.num_triangles == T);
  CHECK(info->header.fps == 30.0);
  REQUIRE(info->chunks.size() == 3);
  CHECK(info->chunks[0].type == ChunkType::kConnectivity);
  CHECK(info->chunks[1].type == ChunkType::kFrame0);
  CHECK(info->chunks[2].type == ChunkType::kRawPositions);
  CHECK(info->chunks[2].payload_bytes == 12u * V * (F - 1));
  CHECK(info->stream_bytes.by_category == sb.by_category);
}

TEST_CASE("none coder: one frame and no triangles", "[pipeline]") {
  Animation a = famc::testing::MakeTestAnimation(1, 4);
  a.set_triangles(TriangleMatrix(0, 3));
  auto enc = Encode(a, *NoneCoder());
  REQUIRE(enc.ok());
  auto dec = Decode(enc->bytes, "one.famc");
  REQUIRE(dec.ok());
  CHECK(dec->num_frames() == 1);
  CHECK(dec->num_triangles() == 0);
  CHECK(dec->positions() == enc->reconstruction.positions());
}

TEST_CASE("none coder: invalid input and float32 overflow are errors", "[pipeline]") {
  Animation a = famc::testing::MakeTestAnimation(2, 4);
  a.mutable_metadata().source = "in.pc2";
  a.vertex(1, 2).x() = 1e300;
  auto enc = Encode(a, *NoneCoder());
  REQUIRE_FALSE(enc.ok());
  CHECK_THAT(enc.status().message(), Catch::Contains("in.pc2") && Catch::Contains("frame 1, vertex 2"));
  a.vertex(1, 2).x() = std::nan("");
  enc = Encode(a, *NoneCoder());
  REQUIRE_FALSE(enc.ok());
  CHECK_THAT(enc.status().message(), Catch::Contains("in.pc2: frame 1, vertex 2"));
}

TEST_CASE("none coder: decoder rejects a missing, duplicate or foreign chunk", "[pipeline]") {
  StreamHeader h;
  h.num_vertices = 2;
  h.num_frames = 2;
  h.num_triangles = 0;
  h.coder_name = "none";
  const Chunk conn{ChunkType::kConnectivity, {}};
  const Chunk f0{ChunkType::kFrame0, std::vector<uint8_t>(24, 0)};
  const Chunk rest{ChunkType::kRawPositions, std::vector<uint8_t>(24, 0)};
  auto decode = [&](const std::vector<Chunk>& chunks) {
    auto bytes = SerializeStream(h, chunks);
    REQUIRE(bytes.ok());
    return Decode(*bytes, "c.famc").status();
  };
  CHECK(decode({conn, f0, rest}).ok());
  CHECK_THAT(decode({conn, f0}).message(), Catch::Contains("missing raw_positions chunk"));
  CHECK_THAT(decode({conn, f0, f0, rest}).message(),
             Catch::Contains("chunk 2 (frame0)") && Catch::Contains("duplicate"));
  CHECK_THAT(decode({conn, f0, rest, {ChunkType::kAffine, {}}}).message(),
             Catch::Contains("chunk 3 (affine)") && Catch::Contains("not used by coder 'none'"));
  h.num_triangles = 1;
  const Chunk bad_tri{ChunkType::kConnectivity, {0, 0, 0, 0, 1, 0, 0, 0, 9, 0, 0, 0}};
  CHECK_THAT(decode({bad_tri, f0, rest}).message(), Catch::Contains("vertex index 9 out of range"));
}
