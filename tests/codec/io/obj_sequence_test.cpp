#include "codec/io/obj_sequence.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "famc_test_paths.h"
#include "tests/codec/io/io_test_util.h"

using namespace famc;
using Catch::Matchers::Contains;
using famc::testing::RequireData;
using famc::testing::SmallAnimation;
using famc::testing::TempDir;
using famc::testing::WriteText;

namespace {

const char* kQuad =
    "# a unit square and a pentagon\n"
    "mtllib x.mtl\n"
    "o square\n"
    "v 0 0 0\n"
    "v 1 0 0\n"
    "vn 0 0 1\n"
    "vt 0.5 0.5\n"
    "v 1 1 0\n"
    "v +0 1 0 7.0\n"
    "v 2 0 0\n"
    "g group\n"
    "s off\n"
    "usemtl red\n"
    "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
    "f -4//1 5 -3\n"
    "f 1 2 3 4 5\n";

std::string ParseObjError(const std::string& text, const std::string& name = "bad.obj") {
  ObjMesh mesh;
  const Status s = ParseObj(text, name, &mesh);
  REQUIRE_FALSE(s.ok());
  return s.message();
}

// Writes a 3-frame sequence of a 4-vertex, 2-triangle quad into `dir`
// (1.obj 2.obj 3.obj), with `frame2` replacing frame 2's text when given.
void WriteQuadSequence(const TempDir& dir, const std::string& frame2 = "") {
  for (int f = 1; f <= 3; ++f) {
    std::string text;
    for (int v = 0; v < 4; ++v) {
      text += "v " + std::to_string(v) + " " + std::to_string(f) + " 0\n";
    }
    text += "f 1 2 3\nf 1 3 4\n";
    WriteText(dir / (std::to_string(f) + ".obj"), f == 2 && !frame2.empty() ? frame2 : text);
  }
}

}  // namespace

TEST_CASE("obj: natural sort orders numbers by value", "[io]") {
  std::vector<std::string> names = {"10.obj", "2.obj", "1.obj", "400.obj", "100.obj", "20.obj"};
  std::sort(names.begin(), names.end(), NaturalLess);
  CHECK(names == std::vector<std::string>{"1.obj", "2.obj", "10.obj", "20.obj", "100.obj", "400.obj"});
  std::vector<std::string> padded = {"mesh_0010.obj", "mesh_0002.obj", "mesh_0000.obj", "mesh_0100.obj"};
  std::sort(padded.begin(), padded.end(), NaturalLess);
  CHECK(padded == std::vector<std::string>{"mesh_0000.obj", "mesh_0002.obj", "mesh_0010.obj", "mesh_0100.obj"});
  CHECK(NaturalLess("a2b", "a10a"));
  CHECK_FALSE(NaturalLess("a10a", "a2b"));
  CHECK(NaturalLess("1.obj", "01.obj"));  // same value: shorter run first
  CHECK_FALSE(NaturalLess("x.obj", "x.obj"));
  CHECK(NaturalLess("frame", "frame1"));
}

TEST_CASE("obj: polygons are fan-triangulated, relative and v/vt/vn indices resolved", "[io]") {
  ObjMesh mesh;
  REQUIRE(ParseObj(kQuad, "quad.obj", &mesh).ok());
  CHECK(mesh.num_vertices() == 5);
  CHECK(mesh.positions[9] == 0);   // "+0"
  CHECK(mesh.positions[10] == 1);  // the w component is not a coordinate
  CHECK(mesh.positions[12] == 2);
  // quad -> (1 2 3)(1 3 4); relative (-4 5 -3) with 5 defined -> (2 5 3); pentagon -> 3 triangles.
  const std::vector<int32_t> expected = {0, 1, 2, 0, 2, 3, 1, 4, 2, 0, 1, 2, 0, 2, 3, 0, 3, 4};
  CHECK(mesh.triangles == expected);
  CHECK(mesh.triangle_lines == std::vector<int32_t>{14, 14, 15, 16, 16, 16});
}

TEST_CASE("obj: bad lines name the file and the line", "[io]") {
  CHECK_THAT(ParseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
             Contains("bad.obj: line 4") && Contains("vertex index 4 out of range") && Contains("3 vertices"));
  CHECK_THAT(ParseObjError("v 0 0 0\nv 1 nan 0\n"), Contains("bad.obj: line 2") && Contains("not finite"));
  CHECK_THAT(ParseObjError("v 0 0 0\n\nv inf 0 0\n"), Contains("bad.obj: line 3") && Contains("not finite"));
  CHECK_THAT(ParseObjError("v 0 0 0\nv 1 0 0\nf 1 2\n"), Contains("line 3") && Contains("at least 3"));
  CHECK_THAT(ParseObjError("v 0 0\n"), Contains("line 1") && Contains("3 coordinates"));
  CHECK_THAT(ParseObjError("v 0 0 x1\n"), Contains("line 1") && Contains("bad coordinate 'x1'"));
  CHECK_THAT(ParseObjError("v 0 0 0\nf 0 1 1\n"), Contains("line 2") && Contains("index 0"));
  CHECK_THAT(ParseObjError("v 0 0 0\nf -2 1 1\n"), Contains("line 2") && Contains("relative"));
  CHECK_THAT(ParseObjError("v 0 0 0\r\nf 1 a 1\r\n"), Contains("line 2") && Contains("bad vertex index 'a'"));
}

TEST_CASE("obj: folder, pattern and single file read the same frames", "[io]") {
  TempDir dir;
  WriteQuadSequence(dir);
  WriteText(dir / "notes.txt", "not a frame");
  const auto folder = ReadObjSequence(dir.str());
  REQUIRE(folder.ok());
  CHECK(folder->num_frames() == 3);
  CHECK(folder->num_vertices() == 4);
  CHECK(folder->num_triangles() == 2);
  CHECK(folder->vertex(2, 3) == Eigen::Vector3d(3, 3, 0));
  CHECK(folder->metadata().source == dir.str());
  const auto pattern = ReadAnimation(dir / "%d.obj");
  REQUIRE(pattern.ok());
  CHECK(pattern->positions() == folder->positions());
  CHECK(pattern->triangles() == folder->triangles());
  const auto single = ReadAnimation(dir / "2.obj");
  REQUIRE(single.ok());
  CHECK(single->num_frames() == 1);
  CHECK(single->vertex(0, 1) == Eigen::Vector3d(1, 2, 0));
}

TEST_CASE("obj: patterns match exactly and sort numerically", "[io]") {
  TempDir dir;
  for (const char* name : {"f_0010.obj", "f_0002.obj", "f_0001.obj", "f_10.obj", "g_0003.obj"}) {
    WriteText(dir / name, "v 0 0 0\n");
  }
  const auto files = ListObjSequence(dir / "f_%04d.obj");
  REQUIRE(files.ok());
  CHECK(*files == std::vector<std::string>{dir / "f_0001.obj", dir / "f_0002.obj", dir / "f_0010.obj"});
  const auto plain = ListObjSequence(dir / "f_%d.obj");
  REQUIRE(plain.ok());
  CHECK(*plain == std::vector<std::string>{dir / "f_10.obj"});  // "%d" does not match "0002"
  CHECK(IsFramePattern("out/frame_%04d.obj"));
  CHECK(IsFramePattern("100%%_%d.obj"));
  CHECK_FALSE(IsFramePattern("out/frame.obj"));
  CHECK_FALSE(IsFramePattern("out/%d_%d.obj"));
  CHECK_FALSE(IsFramePattern("out%d/frame.obj"));
  CHECK(*FormatFramePath("out/frame_%04d.obj", 7) == "out/frame_0007.obj");
  CHECK(*FormatFramePath("100%%_%d.obj", 3) == "100%_3.obj");
  const auto none = ListObjSequence(dir / "h_%d.obj");
  REQUIRE_FALSE(none.ok());
  CHECK_THAT(none.status().message(), Contains(dir.str()) && Contains("matches the pattern"));
}

TEST_CASE("obj: a frame with a different face list names its file and line", "[io]") {
  TempDir dir;
  WriteQuadSequence(dir, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n");
  const auto r = ReadObjSequence(dir.str());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains(dir / "2.obj" + ": line 6: face list differs from frame 0") &&
                                       Contains("triangle 1 is (1 4 3) here, (1 3 4) in frame 0 (line 6)"));
  TempDir fewer;
  WriteQuadSequence(fewer, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\n");
  const auto f = ReadObjSequence(fewer.str());
  REQUIRE_FALSE(f.ok());
  CHECK_THAT(f.status().message(), Contains(fewer / "2.obj") && Contains("1 triangles here, 2 in frame 0"));
}

TEST_CASE("obj: a frame with fewer vertices names its file and both counts", "[io]") {
  TempDir dir;
  WriteQuadSequence(dir, "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 3 2\n");
  const auto r = ReadObjSequence(dir.str());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains(dir / "2.obj" + ": has 3 vertices, frame 0") && Contains("1.obj) has 4"));
}

TEST_CASE("obj: errors in a sequence name the bad frame's file and line", "[io]") {
  TempDir dir;
  WriteQuadSequence(dir, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 5\n");
  const auto r = ReadObjSequence(dir.str());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains(dir / "2.obj" + ": line 6: vertex index 5 out of range"));
  TempDir nan;
  WriteQuadSequence(nan, "v 0 0 0\nv 1 0 0\nv 1 NaN 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const auto n = ReadObjSequence(nan.str());
  REQUIRE_FALSE(n.ok());
  CHECK_THAT(n.status().message(), Contains(nan / "2.obj" + ": line 3") && Contains("not finite"));
}

TEST_CASE("obj: an empty folder or a missing path is an error naming it", "[io]") {
  TempDir dir;
  const auto r = ReadObjSequence(dir.str());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.status().message(), Contains(dir.str()) && Contains("no .obj files"));
  WriteText(dir / "readme.txt", "x");
  CHECK_FALSE(ReadObjSequence(dir.str()).ok());
  const auto missing = ReadObjSequence(dir / "nothing_here");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.status().message(), Contains(dir / "nothing_here"));
}

TEST_CASE("obj: write/read round trip is exact for doubles", "[io]") {
  TempDir dir;
  Animation a = SmallAnimation(5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (Eigen::Index i = 0; i < a.positions().size(); ++i) a.mutable_positions().data()[i] = u(rng);
  a.vertex(1, 1).x() = 1e-300;
  a.vertex(1, 2).x() = -0.0;
  REQUIRE(WriteAnimation(a, dir / "frame_%04d.obj").ok());
  CHECK(dir.Entries() == std::vector<std::string>{"frame_0001.obj", "frame_0002.obj", "frame_0003.obj",
                                                  "frame_0004.obj", "frame_0005.obj"});
  const auto r = ReadAnimation(dir.str());
  REQUIRE(r.ok());
  CHECK(r->positions() == a.positions());
  CHECK(r->triangles() == a.triangles());
  // A one-frame animation may go to a plain .obj path.
  TempDir one;
  REQUIRE(WriteAnimation(SmallAnimation(1), one / "mesh.obj").ok());
  CHECK(ReadAnimation(one / "mesh.obj")->positions() == SmallAnimation(1).positions());
  CHECK_FALSE(WriteAnimation(a, one / "many.obj").ok());  // 5 frames need a pattern
}

TEST_CASE("obj: a failed WriteAnimation leaves no files", "[io]") {
  TempDir dir;
  // frame_3.obj is a folder, so renaming frame 3 fails after frames 1 and 2.
  std::filesystem::create_directory(dir / "frame_3.obj");
  const Status s = WriteAnimation(SmallAnimation(4), dir / "frame_%d.obj");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.message(), Contains("frame_3.obj"));
  CHECK(dir.Entries() == std::vector<std::string>{"frame_3.obj"});
  // A missing output folder fails before anything is written.
  const Status m = WriteAnimation(SmallAnimation(2), dir / "no_such_folder/f_%d.obj");
  REQUIRE_FALSE(m.ok());
  CHECK_THAT(m.message(), Contains("no_such_folder"));
  // A non-finite position is refused.
  Animation bad = SmallAnimation(2);
  bad.vertex(1, 0).z() = std::nan("");
  const Status b = WriteAnimation(bad, dir / "b_%d.obj");
  REQUIRE_FALSE(b.ok());
  CHECK_THAT(b.message(), Contains("frame 1, vertex 0"));
  CHECK(dir.Entries() == std::vector<std::string>{"frame_3.obj"});
}

namespace {

// Frames 1..n as "f_<k>.obj" holding "old <k>"; returns every file's content by name.
std::map<std::string, std::string> OldFrames(const TempDir& dir, int n) {
  std::map<std::string, std::string> files;
  for (int k = 1; k <= n; ++k) {
    const std::string name = "f_" + std::to_string(k) + ".obj";
    WriteText(dir / name, "old " + std::to_string(k));
    files[name] = "old " + std::to_string(k);
  }
  return files;
}

std::map<std::string, std::string> Contents(const TempDir& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : dir.Entries()) {
    if (std::filesystem::is_directory(dir / name)) continue;
    std::ifstream in(dir / name, std::ios::binary);
    files[name] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

}  // namespace

TEST_CASE("obj: a failed write over older frames leaves every old frame intact", "[io]") {
  TempDir dir;
  const auto old = OldFrames(dir, 10);
  std::filesystem::remove(dir / "f_4.obj");
  std::filesystem::create_directory(dir / "f_4.obj");
  const Status s = WriteAnimation(SmallAnimation(10), dir / "f_%d.obj");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.message(), Contains("f_4.obj: is a folder"));
  auto expected = old;
  expected.erase("f_4.obj");
  CHECK(Contents(dir) == expected);  // f_1..f_3 too, and no temporary or backup
  CHECK(dir.Entries().size() == 10);
}

TEST_CASE("obj: older frames are replaced, stale frames beyond the new ones are refused or removed", "[io]") {
  TempDir dir;
  const auto old = OldFrames(dir, 20);
  WriteText(dir / "f_0.obj", "old 0");  // numbers outside 1..F are stale too
  WriteText(dir / "f_01.obj", "not frame 1 of %d");
  WriteText(dir / "other.obj", "not of the pattern");
  const auto before = Contents(dir);
  const Animation a = SmallAnimation(10);
  const Status s = WriteAnimation(a, dir / "f_%d.obj");
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK_THAT(s.message(), Contains("11 older frame files outside the 10 frames") && Contains(dir / "f_0.obj") &&
                              Contains(dir / "f_11.obj") && Contains(dir / "f_20.obj") && Contains("--remove-stale"));
  CHECK(Contents(dir) == before);

  WriteOptions options;
  options.remove_stale = true;
  REQUIRE(WriteAnimation(a, dir / "f_%d.obj", options).ok());
  const auto r = ReadAnimation(dir / "f_%d.obj");
  REQUIRE(r.ok());
  CHECK(r->positions() == a.positions());
  std::vector<std::string> expected{"f_01.obj", "other.obj"};
  for (int k = 1; k <= 10; ++k) expected.push_back("f_" + std::to_string(k) + ".obj");
  std::sort(expected.begin(), expected.end());
  CHECK(dir.Entries() == expected);

  // The same number of frames again: replaced, nothing stale.
  REQUIRE(WriteAnimation(SmallAnimation(10), dir / "f_%d.obj").ok());
  CHECK(dir.Entries() == expected);
}

TEST_CASE("obj: a folder as the output asks for a pattern in it", "[io]") {
  TempDir dir;
  std::filesystem::create_directory(dir / "out");
  for (const Status& s : {WriteAnimation(SmallAnimation(3), dir / "out"), CheckAnimationOutput(dir / "out")}) {
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Contains("out: is a folder; name the frame files in it with a printf pattern, e.g. ") &&
                                Contains("frame_%04d.obj"));
  }
  CHECK(CheckAnimationOutput(dir / "out/f_%d.obj").ok());
  CHECK_THAT(CheckAnimationOutput(dir / "nope/f_%d.obj").message(), Contains("folder") && Contains("does not exist"));
  CHECK_THAT(CheckAnimationOutput(dir / "out").message(), Contains("is a folder"));
  CHECK(CheckAnimationOutput(dir / "x.pc2").ok());
}

TEST_CASE("obj: real Chicken sequence, 400 frames of 3030 vertices", "[io][data]") {
  const std::string path = FAMC_DATA_DIR "/chicken";
  RequireData(path);
  const auto r = ReadAnimation(path);
  REQUIRE(r.ok());
  CHECK(r->num_frames() == 400);
  CHECK(r->num_vertices() == 3030);
  CHECK(r->num_triangles() == 5664);
  const BoundingBox box = r->BoundingBoxAllFrames();
  CHECK(box.min.x() == Approx(21.4006).margin(1e-4));
  CHECK(box.min.y() == Approx(-0.150446).margin(1e-4));
  CHECK(box.min.z() == Approx(-7.16977).margin(1e-4));
  CHECK(box.max.x() == Approx(27.039).margin(1e-4));
  CHECK(box.max.y() == Approx(2.82058).margin(1e-4));
  CHECK(box.max.z() == Approx(10.8023).margin(1e-4));
  CHECK(box.Diagonal() == Approx(19.0686).margin(1e-3));
  // Frame order is natural: frame 9 is 10.obj, not 100.obj.
  const auto f10 = ReadObjFile(path + "/10.obj");
  REQUIRE(f10.ok());
  CHECK(std::equal(f10->positions.begin(), f10->positions.end(), r->positions().row(9).data()));
}

TEST_CASE("obj: real horse-gallop sequence through a %04d pattern", "[io][data]") {
  const std::string folder = FAMC_DATA_DIR "/horse-gallop";
  RequireData(folder);
  const auto r = ReadAnimation(folder + "/%04d.obj");
  REQUIRE(r.ok());
  CHECK(r->num_frames() == 48);
  CHECK(r->num_vertices() == 8431);
  CHECK(r->num_triangles() == 16843);
  const BoundingBox box = r->BoundingBoxAllFrames();
  CHECK(box.min.z() == Approx(-1.34035).margin(1e-4));
  CHECK(box.max.y() == Approx(1.44625).margin(1e-4));
  const auto files = ListObjSequence(folder);
  REQUIRE(files.ok());
  CHECK(files->front() == folder + "/0001.obj");
  CHECK(files->back() == folder + "/0048.obj");
}
