#include "codec/pipeline/container.h"

#include <cstring>

#include <catch2/catch.hpp>

#include "codec/core/crc32.h"
#include "codec/mesh/animation.h"
#include "codec/pipeline/pipeline.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;

namespace {

StreamHeader SmallHeader() {
  StreamHeader h;
  h.num_vertices = 5;
  h.num_frames = 3;
  h.num_triangles = 2;
  h.fps = 24.0;
  h.coder_id = CoderId::kNone;
  h.coder_name = "none";
  h.coder_params = {{"qCoord", "8"}, {"alpha", "0.25"}};
  return h;
}

std::vector<Chunk> SmallChunks() {
  return {{ChunkType::kConnectivity, {1, 2, 3}},
          {ChunkType::kResidual, {}},
          {ChunkType::kCoderData, std::vector<uint8_t>(40, 0xAB)}};
}

}  // namespace

TEST_CASE("container: header and chunks round trip", "[pipeline]") {
  const StreamHeader h = SmallHeader();
  const auto chunks = SmallChunks();
  auto bytes = SerializeStream(h, chunks);
  REQUIRE(bytes.ok());
  CHECK(std::memcmp(bytes->data(), "FAMC", 4) == 0);
  CHECK((*bytes)[4] == kFormatVersion);  // little-endian u16
  auto parsed = ParseStream(*bytes, "s.famc");
  REQUIRE(parsed.ok());
  const StreamHeader& g = parsed->header;
  CHECK(g.format_version == kFormatVersion);
  CHECK(g.num_vertices == 5);
  CHECK(g.num_frames == 3);
  CHECK(g.num_triangles == 2);
  CHECK(g.fps == 24.0);
  CHECK(g.coder_id == CoderId::kNone);
  CHECK(g.coder_name == "none");
  CHECK(g.coder_params == h.coder_params);
  REQUIRE(parsed->chunks.size() == 3);
  for (size_t i = 0; i < chunks.size(); ++i) {
    CHECK(parsed->chunks[i].index == i);
    CHECK(parsed->chunks[i].type == chunks[i].type);
    CHECK(std::vector<uint8_t>(parsed->chunks[i].payload.begin(), parsed->chunks[i].payload.end()) ==
          chunks[i].payload);
  }
  // Framing: header, then 9 bytes around each payload, nothing else.
  CHECK(bytes->size() == parsed->header_bytes + 3 * kChunkFramingBytes + 3 + 0 + 40);
  const StreamBytes sb = CountStreamBytes(*parsed);
  CHECK(sb.total() == bytes->size());
  CHECK(sb[RateCategory::kFrame0] == 3);  // connectivity counts as frame 0
  CHECK(sb[RateCategory::kResidual] == 0);
  CHECK(sb[RateCategory::kHeader] == parsed->header_bytes + 3 * kChunkFramingBytes + 40);
}

TEST_CASE("container: rate category of every chunk type is documented", "[pipeline]") {
  CHECK(ChunkRateCategory(ChunkType::kConnectivity) == RateCategory::kFrame0);
  CHECK(ChunkRateCategory(ChunkType::kFrame0) == RateCategory::kFrame0);
  CHECK(ChunkRateCategory(ChunkType::kGlobalMotion) == RateCategory::kGlobalMotion);
  CHECK(ChunkRateCategory(ChunkType::kPartition) == RateCategory::kPartition);
  CHECK(ChunkRateCategory(ChunkType::kAffine) == RateCategory::kAffine);
  CHECK(ChunkRateCategory(ChunkType::kWeights) == RateCategory::kWeights);
  CHECK(ChunkRateCategory(ChunkType::kResidual) == RateCategory::kResidual);
  CHECK(ChunkRateCategory(ChunkType::kRawPositions) == RateCategory::kResidual);
  CHECK(ChunkRateCategory(ChunkType::kCoderData) == RateCategory::kHeader);
  // Frozen ids: a stored value never changes (stream_ids.h).
  CHECK(static_cast<int>(CoderId::kNone) == 0);
  CHECK(static_cast<int>(CoderId::kLiftOpt) == 5);
  CHECK(static_cast<int>(ChunkType::kConnectivity) == 1);
  CHECK(static_cast<int>(ChunkType::kCoderData) == 9);
}

TEST_CASE("container: each bad field gives an error naming where", "[pipeline]") {
  auto good = SerializeStream(SmallHeader(), SmallChunks());
  REQUIRE(good.ok());
  const std::vector<uint8_t> bytes = *good;

  SECTION("bad magic") {
    auto b = bytes;
    b[0] = 'X';
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK(s.status().code() == StatusCode::kCorruptStream);
    CHECK(s.status().message() == "x.famc: at byte 0: bad magic (not a famc stream)");
  }
  SECTION("other format version") {
    auto b = bytes;
    b[4] = kFormatVersion + 1;
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK(s.status().code() == StatusCode::kUnsupportedVersion);
    CHECK_THAT(s.status().message(), Catch::Contains("x.famc: at byte 4: format version 2"));
  }
  SECTION("header CRC") {
    auto b = bytes;
    b[12] ^= 1;  // inside V
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.status().message(), Catch::Contains("header CRC mismatch"));
  }
  SECTION("chunk CRC names the chunk index and offset") {
    auto b = bytes;
    b.back() ^= 0x10;  // last chunk's CRC
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.status().message(),
               Catch::Contains("chunk 2") && Catch::Contains("CRC mismatch") && Catch::Contains("at byte"));
  }
  SECTION("trailing bytes") {
    auto b = bytes;
    b.push_back(0);
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.status().message(), Catch::Contains("1 trailing bytes"));
  }
  SECTION("unknown chunk type with a valid CRC") {
    auto b = bytes;
    auto parsed = ParseStream(bytes, "x.famc");
    REQUIRE(parsed.ok());
    const size_t off = parsed->chunks[1].offset;  // empty residual chunk: 9 bytes
    b[off] = 77;
    const uint32_t crc = Crc32(std::span<const uint8_t>(b.data() + off, 5));
    for (int i = 0; i < 4; ++i) b[off + 5 + i] = static_cast<uint8_t>(crc >> (8 * i));
    auto s = ParseStream(b, "x.famc");
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.status().message(), Catch::Contains("chunk 1: unknown chunk type 77"));
  }
}

TEST_CASE("container: serializer refuses out-of-range header fields", "[pipeline]") {
  StreamHeader h = SmallHeader();
  h.num_vertices = 0;
  CHECK(SerializeStream(h, {}).status().code() == StatusCode::kInvalidArgument);
  h = SmallHeader();
  h.fps = std::nan("");
  CHECK(SerializeStream(h, {}).status().code() == StatusCode::kInvalidArgument);
  h = SmallHeader();
  h.coder_name = "";
  CHECK_FALSE(SerializeStream(h, {}).ok());
}

TEST_CASE("container: an fps above kMaxFps is refused by the serializer and by the parser", "[pipeline]") {
  StreamHeader h = SmallHeader();
  h.fps = kMaxFps;
  auto ok = SerializeStream(h, {});
  REQUIRE(ok.ok());
  h.fps = 2 * kMaxFps;
  CHECK(SerializeStream(h, {}).status().code() == StatusCode::kInvalidArgument);
  // The same header with fps = 2e6 written in place (f64 at byte 22: magic,
  // version, body length, V, F, T) and the header CRC recomputed.
  std::vector<uint8_t> bytes = *ok;
  const double fps = 2 * kMaxFps;
  std::memcpy(bytes.data() + 22, &fps, 8);
  uint32_t body = 0;
  std::memcpy(&body, bytes.data() + 6, 4);
  const uint32_t crc = Crc32(std::span<const uint8_t>(bytes.data(), 10 + body));
  std::memcpy(bytes.data() + 10 + body, &crc, 4);
  auto parsed = ParseStream(bytes, "fast.famc");
  REQUIRE_FALSE(parsed.ok());
  CHECK(parsed.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(parsed.status().message(), Catch::Contains("fast.famc") && Catch::Contains("fps"));
}

TEST_CASE("container: huge V and F with valid CRCs fail on the length check", "[pipeline]") {
  // A hostile header can claim any size with valid CRCs: the none decoder must
  // compare V*F*12 with the real payload before allocating anything.
  StreamHeader h;
  h.num_vertices = 2147483647;
  h.num_frames = 2147483647;
  h.num_triangles = 0;
  h.coder_name = "none";
  std::vector<Chunk> chunks = {{ChunkType::kConnectivity, {}},
                               {ChunkType::kFrame0, std::vector<uint8_t>(12, 0)},
                               {ChunkType::kRawPositions, std::vector<uint8_t>(24, 0)}};
  auto bytes = SerializeStream(h, chunks);
  REQUIRE(bytes.ok());
  // Decode's limit refuses the header first (decode_limits_test.cpp); the
  // none decoder on its own still checks the lengths.
  auto d = Decode(*bytes, "huge.famc");
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(d.status().message(), Catch::StartsWith("huge.famc: header declares V x F"));
  auto parsed = ParseStream(*bytes, "huge.famc");
  REQUIRE(parsed.ok());
  auto none = CoderRegistry::Builtin().Create("none");
  REQUIRE(none.ok());
  auto direct = (*none)->Decode(*parsed);
  REQUIRE_FALSE(direct.ok());
  CHECK(direct.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(direct.status().message(), Catch::Contains("huge.famc: chunk 1 (frame0) at byte") &&
                                            Catch::Contains("payload has 12 bytes, expected 25769803764"));
}

TEST_CASE("container: every flipped byte and every truncation is an error", "[pipeline]") {
  const Animation a = famc::testing::MakeTestAnimation(3, 5);
  auto coder = CoderRegistry::Builtin().Create("none");
  REQUIRE(coder.ok());
  auto enc = Encode(a, **coder);
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& good = enc->bytes;
  REQUIRE(Decode(good, "s.famc").ok());
  REQUIRE(good.size() > 150);

  int failures = 0;
  for (size_t i = 0; i < good.size(); ++i) {
    for (uint8_t mask : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xFF}}) {
      std::vector<uint8_t> b = good;
      b[i] ^= mask;
      const auto d = Decode(b, "s.famc");
      const auto info = InspectStream(b, "s.famc");
      if (d.ok() || info.ok()) {
        ++failures;
        UNSCOPED_INFO("flip of byte " << i << " with mask " << int(mask) << " was accepted");
      } else {
        CHECK_THAT(d.status().message(), Catch::StartsWith("s.famc"));
      }
    }
  }
  for (size_t n = 0; n < good.size(); ++n) {
    const std::span<const uint8_t> cut(good.data(), n);
    const auto d = Decode(cut, "s.famc");
    if (d.ok()) {
      ++failures;
      UNSCOPED_INFO("truncation to " << n << " bytes was accepted");
    }
  }
  CHECK(failures == 0);
}

TEST_CASE("container: RefreshStreamCrcs makes changed bytes parse, and leaves a valid stream alone", "[pipeline]") {
  auto bytes = SerializeStream(SmallHeader(), SmallChunks());
  REQUIRE(bytes.ok());
  const std::vector<uint8_t> valid = *bytes;
  RefreshStreamCrcs(*bytes);
  CHECK(*bytes == valid);  // the CRCs were right already

  // A changed payload byte of the last chunk, and one of the header body
  // (fps is the header's 4th field: a change there keeps it in range).
  std::vector<uint8_t> changed = valid;
  changed[changed.size() - 5] ^= 0x5A;  // the last payload byte (its CRC follows)
  REQUIRE_FALSE(ParseStream(changed, "c.famc").ok());
  RefreshStreamCrcs(changed);
  auto parsed = ParseStream(changed, "c.famc");
  REQUIRE(parsed.ok());
  CHECK(parsed->chunks[2].payload.back() == (0xAB ^ 0x5A));
  std::vector<uint8_t> header = valid;
  header[10] ^= 0x01;  // V: 5 -> 4
  REQUIRE_FALSE(ParseStream(header, "h.famc").ok());
  RefreshStreamCrcs(header);
  auto reparsed = ParseStream(header, "h.famc");
  REQUIRE(reparsed.ok());
  CHECK(reparsed->header.num_vertices == 4);

  // Any cut of the stream is walked without reading past it (ASan checks).
  for (size_t n = 0; n <= valid.size(); ++n) {
    std::vector<uint8_t> cut(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n));
    RefreshStreamCrcs(cut);
    CHECK(std::equal(cut.begin(), cut.end(), valid.begin()));
  }
}
