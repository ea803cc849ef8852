#include "codec/io/mdd.h"

#include <bit>
#include <limits>

#include <catch2/catch.hpp>

#include "tests/codec/io/io_test_util.h"

using namespace famc;
using Catch::Matchers::Contains;
using famc::testing::SmallAnimation;
using famc::testing::TempDir;

namespace {

// An MDD of F frames x V points, times f/10 s; coordinate i of the data is i,
// optionally preceded by a rest block of V points all equal to -1.
std::vector<uint8_t> MddBytes(int32_t frames, int32_t points, bool rest_block, int data_floats = -1) {
  ByteWriter w;
  w.PutI32BE(frames);
  w.PutI32BE(points);
  for (int f = 0; f < frames; ++f) w.PutF32BE(f / 10.0f);
  if (rest_block) {
    for (int i = 0; i < 3 * points; ++i) w.PutF32BE(-1.0f);
  }
  const int n = data_floats >= 0 ? data_floats : 3 * points * frames;
  for (int i = 0; i < n; ++i) w.PutF32BE(static_cast<float>(i));
  return w.Take();
}

}  // namespace

TEST_CASE("mdd: write/read round trip keeps positions and fps", "[io]") {
  TempDir dir;
  Animation a = SmallAnimation(6);
  a.mutable_metadata().fps = 30;
  const std::string path = dir / "a.mdd";
  REQUIRE(WriteMdd(a, path).ok());
  CHECK(std::filesystem::file_size(path) == 8u + 4u * 6u + 12u * 5u * 6u);
  const auto r = ReadMdd(path);
  REQUIRE(r.ok());
  CHECK(r->positions() == a.positions());
  CHECK(r->metadata().fps == Approx(30).epsilon(1e-5));
  CHECK(r->metadata().start_frame == Approx(0).margin(1e-6));
}

TEST_CASE("mdd: big-endian frame-major layout and fps from the times", "[io]") {
  const auto r = ParseMdd(MddBytes(3, 2, false), "x.mdd");
  REQUIRE(r.ok());
  CHECK(r->num_frames() == 3);
  CHECK(r->num_vertices() == 2);
  CHECK(r->vertex(1, 0) == Eigen::Vector3d(6, 7, 8));
  CHECK(r->vertex(2, 1) == Eigen::Vector3d(15, 16, 17));
  CHECK(r->metadata().fps == Approx(10).epsilon(1e-5));  // times 0, 0.1, 0.2 s
}

TEST_CASE("mdd: the extra rest-pose block is an error, or dropped with the option", "[io]") {
  const std::vector<uint8_t> bytes = MddBytes(3, 2, true);
  const auto bad = ParseMdd(bytes, "blender.mdd");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.status().message(), Contains("blender.mdd") && Contains("has one extra rest-pose block of 2 points") &&
                                         Contains("old Blender exporters") && Contains("--mdd-skip-rest-block"));
  const auto good = ParseMdd(bytes, "blender.mdd", /*skip_rest_block=*/true);
  REQUIRE(good.ok());
  CHECK(good->num_frames() == 3);
  CHECK(good->vertex(0, 0) == Eigen::Vector3d(0, 1, 2));  // the -1 block is gone
  CHECK(good->vertex(2, 1) == Eigen::Vector3d(15, 16, 17));
}

TEST_CASE("mdd: size disagreeing with the header names both numbers", "[io]") {
  const auto r = ParseMdd(MddBytes(3, 2, false, 10), "short.mdd");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains("short.mdd") && Contains("file has 60 bytes") && Contains("implies 92"));
  const auto t = ParseMdd(std::vector<uint8_t>{0, 0, 0}, "tiny.mdd");
  REQUIRE_FALSE(t.ok());
  CHECK_THAT(t.status().message(), Contains("tiny.mdd") && Contains("truncated"));
}

TEST_CASE("mdd: hostile counts and non-finite values are rejected", "[io]") {
  const int32_t huge = std::numeric_limits<int32_t>::max();
  ByteWriter w;
  w.PutI32BE(huge);
  w.PutI32BE(huge);
  w.PutF32BE(0);
  const auto r = ParseMdd(w.bytes(), "hostile.mdd");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains("hostile.mdd") && Contains("2147483647 frames"));
  const auto z = ParseMdd(MddBytes(0, 2, false), "zero.mdd");
  REQUIRE_FALSE(z.ok());
  CHECK_THAT(z.status().message(), Contains("zero.mdd") && Contains("frame count 0"));

  std::vector<uint8_t> bytes = MddBytes(2, 1, false);
  const float inf = std::numeric_limits<float>::infinity();
  const uint32_t bits = std::bit_cast<uint32_t>(inf);
  const size_t at = 8 + 4 * 2 + 12 + 4;  // frame 1, vertex 0, y
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<uint8_t>(bits >> (24 - 8 * i));
  const auto n = ParseMdd(bytes, "inf.mdd");
  REQUIRE_FALSE(n.ok());
  CHECK_THAT(n.status().message(), Contains("inf.mdd: frame 1, vertex 0") && Contains("not finite"));
}

TEST_CASE("mdd: frame times so close that the fps is above kMaxFps are refused naming the file", "[io]") {
  auto with_times = [](float t0, float t1) {
    ByteWriter w;
    w.PutI32BE(2);
    w.PutI32BE(1);
    w.PutF32BE(t0);
    w.PutF32BE(t1);
    for (int i = 0; i < 6; ++i) w.PutF32BE(static_cast<float>(i));
    return w.Take();
  };
  // 1.4e-45 s apart (the smallest float32): 7.1e44 fps.
  const auto tiny = ParseMdd(with_times(0.0f, std::numeric_limits<float>::denorm_min()), "tiny.mdd");
  REQUIRE_FALSE(tiny.ok());
  CHECK(tiny.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(tiny.status().message(), Contains("tiny.mdd: frame times 0 .. 1.40129846e-45 s over 2 frames give "
                                               "7.13624e+44 fps, above 1e+06"));
  // 2 us apart is 5e5 fps, within the limit (1 us in float32 is just under
  // 1e-6, so slightly above it).
  const auto fast = ParseMdd(with_times(0.0f, 2e-6f), "fast.mdd");
  INFO(fast.status().ToString());
  REQUIRE(fast.ok());
  CHECK(fast->metadata().fps == Approx(5e5).epsilon(1e-6));
}

TEST_CASE("mdd: writing refuses frame times float32 cannot hold and leaves no file", "[io]") {
  TempDir dir;
  Animation a = SmallAnimation(3);
  a.mutable_metadata().fps = 1e-300;  // frame 1 at 1e300 s
  const Status s = WriteMdd(a, dir / "slow.mdd");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.message(), Contains("slow.mdd: frame 1: time") && Contains("does not fit in float32"));
  CHECK(dir.Entries().empty());
}
