#include <random>

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "codec/keyframe/connectivity_coder.h"
#include "codec/keyframe/keyframe_decoder.h"
#include "codec/keyframe/keyframe_encoder.h"
#include "famc_test_paths.h"

using namespace famc;

namespace {

// An n x n grid of vertices on a gently curved sheet, two triangles a cell.
void Sheet(int n, FramePositions* pos, TriangleMatrix* tris) {
  pos->resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pos->row(i * n + j) << i * 0.1, j * 0.1, 0.05 * std::sin(i * 0.3) * std::cos(j * 0.2);
  tris->resize(2 * (n - 1) * (n - 1), 3);
  int t = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      tris->row(t++) << a, b, d;
      tris->row(t++) << a, d, c;
    }
}

const Animation& Chicken() {
  static const Animation anim = [] {
    auto a = ReadAnimation(std::string(FAMC_DATA_DIR) + "/chicken");
    if (!a.ok()) FAIL("Chicken data missing (run scripts/fetch-data.sh): " << a.status().ToString());
    return std::move(a).value();
  }();
  return anim;
}

}  // namespace

TEST_CASE("keyframe: traversal visits every vertex once", "[keyframe]") {
  FramePositions pos;
  TriangleMatrix tris;
  Sheet(9, &pos, &tris);
  // Two stray vertices in no triangle.
  const auto plan = PlanKeyframeTraversal(tris, 83);
  std::vector<int> seen(83, 0);
  for (const auto& s : plan) ++seen[s.vertex];
  for (int v = 0; v < 83; ++v) CHECK(seen[v] == 1);
  int parallelograms = 0;
  for (const auto& s : plan) parallelograms += s.Kind() == 0;
  CHECK(parallelograms > 81 / 2);  // most of a regular sheet is predicted by parallelograms
}

TEST_CASE("keyframe: decoder reproduces the encoder's reconstruction bit for bit", "[keyframe]") {
  FramePositions pos;
  TriangleMatrix tris;
  Sheet(20, &pos, &tris);
  for (int bits : {4, 10, 14, 24}) {
    auto enc = EncodeKeyframe(pos, tris, KeyframeOptions{bits});
    REQUIRE(enc.ok());
    auto dec = DecodeKeyframe(enc->bytes, 400, tris, "frame0");
    REQUIRE(dec.ok());
    CHECK((*dec).cwiseEqual(enc->reconstruction).all());
    // Peak error is half a step per coordinate.
    const double peak = (enc->reconstruction - pos).cwiseAbs().maxCoeff();
    CHECK(peak <= enc->grid.step / 2 * (1 + 1e-12));
  }
}

TEST_CASE("keyframe: no triangles and a single vertex still round trip", "[keyframe]") {
  FramePositions one(1, 3);
  one << 1.5, -2, 3;
  auto enc = EncodeKeyframe(one, TriangleMatrix(), KeyframeOptions{});
  REQUIRE(enc.ok());
  auto dec = DecodeKeyframe(enc->bytes, 1, TriangleMatrix(), "f0");
  REQUIRE(dec.ok());
  CHECK((*dec - one).norm() == 0);
}

TEST_CASE("keyframe: bad options and input are refused", "[keyframe]") {
  FramePositions pos(1, 3);
  pos << 0, 0, std::nan("");
  CHECK_FALSE(EncodeKeyframe(pos, TriangleMatrix(), KeyframeOptions{}).ok());
  pos << 0, 0, 0;
  const Status s = EncodeKeyframe(pos, TriangleMatrix(), KeyframeOptions{30}).status();
  CHECK(s.message().find("qFrame0") != std::string::npos);
}

TEST_CASE("keyframe: every truncation and byte flip is an error or a valid grid", "[keyframe]") {
  FramePositions pos;
  TriangleMatrix tris;
  Sheet(6, &pos, &tris);
  auto enc = EncodeKeyframe(pos, tris, KeyframeOptions{12});
  REQUIRE(enc.ok());
  const auto& bytes = enc->bytes;
  for (size_t n = 0; n < bytes.size(); ++n) {
    CHECK_FALSE(DecodeKeyframe(std::span(bytes.data(), n), 36, tris, "cut").ok());
  }
  for (size_t i = 0; i < bytes.size(); ++i) {
    auto flipped = bytes;
    flipped[i] ^= 0x5A;
    auto dec = DecodeKeyframe(flipped, 36, tris, "flip");
    // The container's CRC catches flips; here we only require no crash and,
    // when it decodes, finite positions.
    if (dec.ok()) CHECK(dec->allFinite());
  }
}

TEST_CASE("connectivity: round trip and hostile counts", "[keyframe]") {
  FramePositions pos;
  TriangleMatrix tris;
  Sheet(15, &pos, &tris);
  const auto bytes = EncodeConnectivity(tris);
  auto dec = DecodeConnectivity(bytes, 225, tris.rows(), "conn");
  REQUIRE(dec.ok());
  CHECK(*dec == tris);
  CHECK_FALSE(DecodeConnectivity(bytes, 225, tris.rows() + 1, "conn").ok());
  CHECK_FALSE(DecodeConnectivity(bytes, 100, tris.rows(), "conn").ok());  // indices out of range
  for (size_t n = 0; n < bytes.size(); ++n)
    CHECK_FALSE(DecodeConnectivity(std::span(bytes.data(), n), 225, tris.rows(), "cut").ok());
}

TEST_CASE("keyframe: Chicken frame 0 at 14 bits costs under 80 % of the raw bits", "[keyframe][data]") {
  const Animation& a = Chicken();
  FramePositions f0 = a.frame(0);
  auto enc = EncodeKeyframe(f0, a.triangles(), KeyframeOptions{14});
  REQUIRE(enc.ok());
  auto dec = DecodeKeyframe(enc->bytes, a.num_vertices(), a.triangles(), "chicken f0");
  REQUIRE(dec.ok());
  CHECK((*dec).cwiseEqual(enc->reconstruction).all());
  // 14 bits x 3 axes raw is 5.25 bytes a vertex. Chicken's mean parallelogram
  // error is ~360 grid steps at 14 bits (measured: 11725 bytes, 3.9 bytes a vertex),
  // so prediction saves about a quarter; require at least 20 %.
  CHECK(enc->bytes.size() < static_cast<size_t>(0.8 * 5.25 * a.num_vertices()));
  auto coarse = EncodeKeyframe(f0, a.triangles(), KeyframeOptions{10});
  REQUIRE(coarse.ok());
  CHECK(coarse->bytes.size() < enc->bytes.size());
  const auto conn = EncodeConnectivity(a.triangles());
  auto tris = DecodeConnectivity(conn, a.num_vertices(), a.num_triangles(), "chicken conn");
  REQUIRE(tris.ok());
  CHECK(*tris == a.triangles());
  INFO("frame0 bytes " << enc->bytes.size() << ", connectivity bytes " << conn.size());
  CHECK(conn.size() < 12 * static_cast<size_t>(a.num_triangles()));  // below raw uint32 x 3
}
