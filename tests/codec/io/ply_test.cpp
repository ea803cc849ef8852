// PLY meshes and sequences: round trips (ASCII exact, binary float32),
// big-endian and polygon input, and bad files.
#include "codec/io/ply.h"

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "io_test_util.h"

namespace famc {
namespace {

using testing::TempDir;

StatusOr<PlyMesh> ParseText(const std::string& text) {
  PlyMesh mesh;
  const Status s =
      ParsePly(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()), "m.ply", &mesh);
  if (!s.ok()) return s;
  return mesh;
}

TEST_CASE("ply: ASCII and binary sequences round trip", "[io][ply]") {
  TempDir dir;
  Animation in = testing::SmallAnimation(3);
  in.vertex(1, 2) = Eigen::Vector3d(0.1, -1.0 / 3, 1e-300);  // not float32: ASCII keeps it exactly
  for (const bool ascii : {true, false}) {
    INFO((ascii ? "ascii" : "binary"));
    const std::string pattern = dir / (ascii ? "a_%02d.ply" : "b_%02d.ply");
    WriteOptions options;
    options.ply_ascii = ascii;
    REQUIRE(WriteAnimation(in, pattern, options).ok());
    auto format = FormatFromPath(pattern);
    REQUIRE(format.ok());
    CHECK(*format == AnimationFormat::kPly);
    auto back = ReadAnimation(pattern);
    REQUIRE(back.ok());
    REQUIRE(back->num_frames() == 3);
    CHECK(back->triangles() == in.triangles());
    if (ascii) {
      CHECK(back->positions() == in.positions());
    } else {
      CHECK((back->positions() - in.positions()).cwiseAbs().maxCoeff() <= 1e-7);
    }
  }
  // A folder of .ply frames is a PLY sequence too.
  std::filesystem::create_directory(dir / "seq");
  REQUIRE(WriteAnimation(in, dir / "seq/f_%d.ply").ok());
  auto folder = ReadAnimation(dir / "seq");
  REQUIRE(folder.ok());
  CHECK(folder->num_frames() == 3);
}

TEST_CASE("ply: big-endian binary, extra properties and elements, polygons", "[io][ply]") {
  std::string text =
      "ply\nformat binary_big_endian 1.0\ncomment scanner\nelement vertex 4\nproperty double x\nproperty float y\n"
      "property uchar red\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element camera 1\nproperty list uchar float k\nend_header\n";
  auto put_be = [&](auto v) {
    std::array<char, sizeof(v)> b;
    std::memcpy(b.data(), &v, sizeof(v));
    std::reverse(b.begin(), b.end());
    text.append(b.data(), b.size());
  };
  for (int v = 0; v < 4; ++v) {
    put_be(static_cast<double>(v));
    put_be(static_cast<float>(2 * v));
    text += static_cast<char>(200);
    put_be(static_cast<float>(-v));
  }
  text += static_cast<char>(4);
  for (int i : {0, 1, 2, 3}) put_be(static_cast<int32_t>(i));
  text += static_cast<char>(1);
  put_be(1.5f);
  auto mesh = ParseText(text);
  REQUIRE(mesh.ok());
  CHECK(mesh->positions == std::vector<double>{0, 0, 0, 1, 2, -1, 2, 4, -2, 3, 6, -3});
  CHECK(mesh->triangles == std::vector<int32_t>{0, 1, 2, 0, 2, 3});
}

TEST_CASE("ply: bad files are errors naming the file", "[io][ply]") {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  CHECK(ParseText(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").ok());
  // An element without properties holds no bytes, whatever its count (no loop over it).
  std::string empty_element = head;
  empty_element.insert(empty_element.find("end_header"), "element nothing 18446744073709551615\n");
  CHECK(ParseText(empty_element + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").ok());
  CHECK(ParseText("plx\n").status().message() == "m.ply: not a PLY file: it does not start with \"ply\"");
  CHECK_THAT(ParseText(head + "0 0 0\n1 0 0\n").status().message(), Catch::Contains("ends early"));
  CHECK_THAT(ParseText(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").status().message(),
             Catch::Contains("m.ply: PLY face 0: vertex index 7"));
  CHECK_THAT(ParseText(head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").status().message(),
             Catch::Contains("vertex 1 is not finite"));
  // A hostile count is refused before anything is allocated.
  CHECK_THAT(ParseText("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n\x01\x02")
                 .status()
                 .message(),
             Catch::Contains("declares 4000000000000 records"));
  CHECK_THAT(ParseText("ply\nformat ascii 1.0\nelement vertex 1\nend\n").status().message(),
             Catch::Contains("unknown header keyword 'end'"));
}

TEST_CASE("ply: a sequence whose triangle count changes is refused naming the frame", "[io][ply]") {
  TempDir dir;
  Animation a = testing::SmallAnimation(2);
  REQUIRE(WriteAnimation(a, dir / "f_%d.ply").ok());
  Animation fewer(a.positions().topRows(1), a.triangles().topRows(2));
  REQUIRE(WriteAnimation(fewer, dir / "g.ply").ok());
  std::filesystem::copy_file(dir / "g.ply", dir / "f_2.ply", std::filesystem::copy_options::overwrite_existing);
  auto back = ReadAnimation(dir / "f_%d.ply");
  REQUIRE_FALSE(back.ok());
  CHECK_THAT(back.status().message(), Catch::Contains("f_2.ply: frame 1 has other triangles than frame 0") &&
                                          Catch::Contains("2 against 3; the connectivity must stay constant"));
}

}  // namespace
}  // namespace famc
