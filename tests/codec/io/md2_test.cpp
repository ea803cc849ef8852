#include "codec/io/md2.h"

#include <cstring>
#include <limits>

#include <catch2/catch.hpp>

#include "codec/core/file_io.h"
#include "famc_test_paths.h"
#include "tests/codec/io/io_test_util.h"

using namespace famc;
using Catch::Matchers::Contains;
using famc::testing::RequireData;

namespace {

int32_t I32At(const std::vector<uint8_t>& b, size_t at) {
  int32_t v;
  std::memcpy(&v, b.data() + at, 4);  // the test machine is little-endian, like MD2
  return v;
}
float F32At(const std::vector<uint8_t>& b, size_t at) {
  float v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void PutI32At(std::vector<uint8_t>* b, size_t at, int32_t v) { std::memcpy(b->data() + at, &v, 4); }

// Byte offset of header field k (0 = skinwidth ... 14 = ofs_end).
constexpr size_t Field(int k) { return 8 + 4 * static_cast<size_t>(k); }
constexpr int kFrameSize = 2, kNumXyz = 4, kNumTris = 6, kNumFrames = 8, kOfsTris = 11, kOfsFrames = 12, kOfsEnd = 14;

std::string ParseError(const std::vector<uint8_t>& bytes) {
  const auto r = ParseMd2(bytes, "bad.md2");
  REQUIRE_FALSE(r.ok());
  return r.status().message();
}

}  // namespace

TEST_CASE("md2: faerie.md2 has 366 vertices, 654 triangles, 198 frames", "[io][data]") {
  const std::string path = FAMC_DATA_DIR "/faerie/faerie.md2";
  RequireData(path);
  const auto r = ReadMd2(path);
  REQUIRE(r.ok());
  CHECK(r->num_vertices() == 366);
  CHECK(r->num_triangles() == 654);
  CHECK(r->num_frames() == 198);
  CHECK(r->Validate(path).ok());
  // Oracle: vertex v of frame f decoded by hand from the file's bytes.
  const auto bytes = ReadFileBytes(path);
  REQUIRE(bytes.ok());
  const size_t ofs_frames = static_cast<size_t>(I32At(*bytes, Field(kOfsFrames)));
  const size_t frame_size = static_cast<size_t>(I32At(*bytes, Field(kFrameSize)));
  for (int f : {0, 57, 197}) {
    const size_t base = ofs_frames + static_cast<size_t>(f) * frame_size;
    for (int v : {0, 200, 365}) {
      for (int c = 0; c < 3; ++c) {
        const double expected =
            (*bytes)[base + 40 + 4 * static_cast<size_t>(v) + c] * static_cast<double>(F32At(*bytes, base + 4 * c)) +
            F32At(*bytes, base + 12 + 4 * c);
        CHECK(r->vertex(f, v)(c) == expected);
      }
    }
  }
  // Triangle 0 is the first uint16 triple at ofs_tris.
  const size_t ofs_tris = static_cast<size_t>(I32At(*bytes, Field(kOfsTris)));
  CHECK(r->triangles()(0, 0) == ((*bytes)[ofs_tris] | ((*bytes)[ofs_tris + 1] << 8)));
  // A frame inside a clip moves little; the whole model spans tens of units.
  CHECK(r->Diagonal0() > 10);
}

TEST_CASE("md2: bad headers and offsets name the file and the field", "[io][data]") {
  const std::string path = FAMC_DATA_DIR "/faerie/faerie.md2";
  RequireData(path);
  const auto good = ReadFileBytes(path);
  REQUIRE(good.ok());
  std::vector<uint8_t> b = *good;

  b[0] = 'X';
  CHECK_THAT(ParseError(b), Contains("bad.md2") && Contains("not an MD2 file"));
  b = *good;
  PutI32At(&b, 4, 7);
  CHECK_THAT(ParseError(b), Contains("bad.md2: MD2 version 7"));
  b = *good;
  PutI32At(&b, Field(kNumFrames), std::numeric_limits<int32_t>::max());  // hostile: 2^31-1 frames
  CHECK_THAT(ParseError(b), Contains("bad.md2: MD2 frames") && Contains("outside the file"));
  b = *good;
  PutI32At(&b, Field(kNumXyz), -3);
  CHECK_THAT(ParseError(b), Contains("num_xyz = -3"));
  b = *good;
  PutI32At(&b, Field(kNumTris), 100000);
  CHECK_THAT(ParseError(b), Contains("MD2 triangles") && Contains("outside the file"));
  b = *good;
  PutI32At(&b, Field(kNumXyz), 1000);  // frames are now too small for their vertices
  CHECK_THAT(ParseError(b), Contains("framesize") && Contains("4040"));
  b = *good;
  PutI32At(&b, Field(kNumXyz), 10);  // triangles now index past the 10 vertices
  CHECK_THAT(ParseError(b), Contains("bad.md2: MD2 triangle") && Contains("out of range [0, 10)"));
  b = *good;
  b.resize(b.size() - 100);
  CHECK_THAT(ParseError(b), Contains("ofs_end") && Contains("truncated"));
  b.resize(40);
  CHECK_THAT(ParseError(b), Contains("truncated MD2 header"));
  (void)kOfsEnd;
}
