#include "codec/io/pc2.h"

#include <chrono>
#include <cstring>
#include <limits>

#include <catch2/catch.hpp>

#include "tests/codec/io/io_test_util.h"

using namespace famc;
using Catch::Matchers::Contains;
using famc::testing::SmallAnimation;
using famc::testing::TempDir;

namespace {

// A PC2 header followed by `floats` (little-endian float32).
std::vector<uint8_t> Pc2Bytes(int32_t points, int32_t samples, const std::vector<float>& floats,
                              const char* magic = "POINTCACHE2", int32_t version = 1) {
  ByteWriter w;
  for (int i = 0; i < 12; ++i) w.PutU8(static_cast<uint8_t>(i < 11 ? magic[i] : 0));
  w.PutI32LE(version);
  w.PutI32LE(points);
  w.PutF32LE(3.0f);
  w.PutF32LE(1.0f);
  w.PutI32LE(samples);
  for (float f : floats) w.PutF32LE(f);
  return w.Take();
}

std::string ParseError(const std::vector<uint8_t>& bytes) {
  const auto r = ParsePc2(bytes, "bad.pc2");
  REQUIRE_FALSE(r.ok());
  return r.status().message();
}

}  // namespace

TEST_CASE("pc2: write/read round trip is exact for float32 positions", "[io]") {
  TempDir dir;
  Animation a = SmallAnimation();
  a.mutable_metadata().start_frame = 7;
  const std::string path = dir / "a.pc2";
  REQUIRE(WritePc2(a, path).ok());
  CHECK(std::filesystem::file_size(path) == 32u + 12u * 5u * 4u);
  const auto r = ReadPc2(path);
  REQUIRE(r.ok());
  CHECK(r->num_frames() == 4);
  CHECK(r->num_vertices() == 5);
  CHECK(r->positions() == a.positions());
  CHECK_FALSE(r->has_triangles());
  CHECK(r->metadata().start_frame == 7);
  CHECK(r->metadata().source == path);
}

TEST_CASE("pc2: header fields and layout follow the PC2 spec", "[io]") {
  const auto r = ParsePc2(Pc2Bytes(2, 1, {1, 2, 3, 4, 5, 6}), "x.pc2");
  REQUIRE(r.ok());
  CHECK(r->vertex(0, 1) == Eigen::Vector3d(4, 5, 6));
  CHECK(r->metadata().start_frame == 3);
  CHECK(r->metadata().fps == 25);  // sampleRate is frames per sample, not fps
}

TEST_CASE("pc2: truncated file names the file and both sizes", "[io]") {
  std::vector<uint8_t> bytes = Pc2Bytes(2, 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  bytes.resize(20);
  CHECK_THAT(ParseError(bytes), Contains("bad.pc2") && Contains("truncated") && Contains("20 bytes"));
  bytes = Pc2Bytes(2, 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  bytes.resize(bytes.size() - 4);  // last float cut off
  CHECK_THAT(ParseError(bytes), Contains("bad.pc2") && Contains("76 bytes") && Contains("implies 80"));
}

TEST_CASE("pc2: size disagreeing with the header names both numbers", "[io]") {
  // Header says 3 samples, data holds 2.
  const std::string m = ParseError(Pc2Bytes(2, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  CHECK_THAT(m, Contains("bad.pc2") && Contains("80 bytes") && Contains("implies 104") && Contains("numSamples 3"));
}

TEST_CASE("pc2: wrong magic, bad version and zero counts are rejected", "[io]") {
  CHECK_THAT(ParseError(Pc2Bytes(1, 1, {1, 2, 3}, "POINTCACHE3")), Contains("bad.pc2") && Contains("not a PC2 file"));
  const auto v = ParsePc2(Pc2Bytes(1, 1, {1, 2, 3}, "POINTCACHE2", 2), "bad.pc2");
  REQUIRE_FALSE(v.ok());
  CHECK(v.status().code() == StatusCode::kUnsupportedVersion);
  CHECK_THAT(ParseError(Pc2Bytes(0, 1, {})), Contains("numPoints 0"));
  CHECK_THAT(ParseError(Pc2Bytes(1, -1, {})), Contains("numSamples -1"));
}

TEST_CASE("pc2: NaN and Inf coordinates name the file, frame and vertex", "[io]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  CHECK_THAT(ParseError(Pc2Bytes(2, 2, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, nan, 0})),
             Contains("bad.pc2: frame 1, vertex 1") && Contains("not finite"));
  CHECK_THAT(ParseError(Pc2Bytes(2, 2, {0, 0, -inf, 0, 0, 0, 0, 0, 0, 0, 0, 0})),
             Contains("bad.pc2: frame 0, vertex 0") && Contains("not finite"));
}

TEST_CASE("pc2: hostile header counts fail fast without allocating", "[io]") {
  const auto start = std::chrono::steady_clock::now();
  const int32_t huge = std::numeric_limits<int32_t>::max();
  CHECK_THAT(ParseError(Pc2Bytes(huge, huge, {1, 2, 3})),
             Contains("bad.pc2") && Contains("2147483647") && Contains("44 bytes"));
  CHECK_THAT(ParseError(Pc2Bytes(huge, 1, {1, 2, 3})), Contains("implies 25769803796"));
  // A 2^31 x 2^31 allocation would take far longer than this (or abort).
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
}

TEST_CASE("pc2: a file read in pieces gives what its bytes parse to, and its errors", "[io]") {
  // 300,000 points: 3.6 MB a frame, two frames per 8 MiB piece, so the
  // five frames take three pieces and the last is short.
  const int32_t points = 300000, samples = 5;
  std::vector<float> floats(static_cast<size_t>(points) * 3 * samples);
  for (size_t i = 0; i < floats.size(); ++i) floats[i] = static_cast<float>(i % 1000) * 0.125f - 7;
  TempDir dir;
  const std::string path = dir / "big.pc2";
  const std::vector<uint8_t> bytes = Pc2Bytes(points, samples, floats);
  testing::WriteBytes(path, bytes);
  const auto parsed = ParsePc2(bytes, path);
  REQUIRE(parsed.ok());
  const auto read = ReadPc2(path);
  REQUIRE(read.ok());
  CHECK(read->positions() == parsed->positions());
  CHECK(read->metadata().start_frame == 3.0);
  CHECK(read->metadata().source == path);

  // A NaN in the last piece names its frame and vertex.
  std::vector<float> bad = floats;
  bad[static_cast<size_t>(4) * points * 3 + 3 * 1234 + 2] = std::numeric_limits<float>::quiet_NaN();
  testing::WriteBytes(path, Pc2Bytes(points, samples, bad));
  const auto nan = ReadPc2(path);
  REQUIRE_FALSE(nan.ok());
  CHECK_THAT(nan.status().message(), Contains(path + ": frame 4, vertex 1234") && Contains("not finite"));

  // A cut file is refused from its size before any piece is read, as parsed.
  std::vector<uint8_t> cut = bytes;
  cut.resize(cut.size() - 4);
  testing::WriteBytes(path, cut);
  const auto short_read = ReadPc2(path);
  REQUIRE_FALSE(short_read.ok());
  CHECK_THAT(short_read.status().message(), Contains(path) && Contains("implies " + std::to_string(bytes.size())));
  testing::WriteBytes(path, {'P', 'O'});
  const auto tiny = ReadPc2(path);
  REQUIRE_FALSE(tiny.ok());
  CHECK_THAT(tiny.status().message(), Contains("truncated PC2 header: file has 2 bytes"));
}

TEST_CASE("pc2: writing refuses values float32 cannot hold and leaves no file", "[io]") {
  TempDir dir;
  Animation a = SmallAnimation();
  a.vertex(2, 3).x() = 1e300;
  const Status s = WritePc2(a, dir / "big.pc2");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.message(), Contains("big.pc2: frame 2, vertex 3"));
  CHECK(dir.Entries().empty());
  // The start frame (an MDD's t0 * fps) too.
  Animation b = SmallAnimation();
  b.mutable_metadata().start_frame = 1e39;
  CHECK_THAT(WritePc2(b, dir / "start.pc2").message(), Contains("start.pc2: start frame") && Contains("float32"));
  CHECK(dir.Entries().empty());
}
