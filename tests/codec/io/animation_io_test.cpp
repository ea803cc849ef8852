#include "codec/io/animation_io.h"

#include <catch2/catch.hpp>

#include "codec/io/obj_sequence.h"
#include "tests/codec/io/io_test_util.h"

using namespace famc;
using Catch::Matchers::Contains;
using famc::testing::SmallAnimation;
using famc::testing::TempDir;
using famc::testing::WriteText;

TEST_CASE("animation_io: format from extension, folder or pattern", "[io]") {
  TempDir dir;
  CHECK(*FormatFromPath("a/b.PC2") == AnimationFormat::kPc2);
  CHECK(*FormatFromPath("b.mdd") == AnimationFormat::kMdd);
  CHECK(*FormatFromPath("b.md2") == AnimationFormat::kMd2);
  CHECK(*FormatFromPath("b.famc") == AnimationFormat::kFamc);
  CHECK(*FormatFromPath("b.obj") == AnimationFormat::kObjSequence);
  CHECK(*FormatFromPath("out/frame_%04d.obj") == AnimationFormat::kObjSequence);
  CHECK(*FormatFromPath(dir.str()) == AnimationFormat::kObjSequence);
  CHECK(*FormatFromPath("b.ply") == AnimationFormat::kPly);
  CHECK(*FormatFromPath("scan/f_%03d.ply") == AnimationFormat::kPly);
  CHECK(*FormatFromPath("a.gltf") == AnimationFormat::kGltf);
  CHECK(*FormatFromPath("a.GLB") == AnimationFormat::kGltf);
  CHECK(*FormatFromPath("clip.fbx") == AnimationFormat::kAssimp);  // every extension assimp imports
  CHECK(*FormatFromPath("clip.dae") == AnimationFormat::kAssimp);
  CHECK(IsSceneFormat(AnimationFormat::kAssimp));
  CHECK_FALSE(IsSceneFormat(AnimationFormat::kPly));
  const auto bad = FormatFromPath("clip.xyzw");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(bad.status().message(),
             Contains("clip.xyzw") && Contains(".pc2") && Contains(".mdd") && Contains(".glb") && Contains(".fbx"));
  CHECK(std::string(AnimationFormatName(AnimationFormat::kMdd)) == "mdd");
}

TEST_CASE("animation_io: PC2 and MDD round trips through WriteAnimation/ReadAnimation", "[io]") {
  TempDir dir;
  const Animation a = SmallAnimation();
  for (const char* name : {"a.pc2", "a.mdd"}) {
    REQUIRE(WriteAnimation(a, dir / name).ok());
    const auto r = ReadAnimation(dir / name);
    REQUIRE(r.ok());
    CHECK(r->positions() == a.positions());
  }
}

TEST_CASE("animation_io: a companion mesh gives triangles to a point cache", "[io]") {
  TempDir dir;
  const Animation a = SmallAnimation();
  REQUIRE(WriteAnimation(a, dir / "a.pc2").ok());
  Animation frame0 = SmallAnimation(1);
  REQUIRE(WriteAnimation(frame0, dir / "mesh.obj").ok());
  ReadOptions options;
  options.mesh_path = dir / "mesh.obj";
  const auto r = ReadAnimation(dir / "a.pc2", options);
  REQUIRE(r.ok());
  CHECK(r->triangles() == a.triangles());

  WriteText(dir / "small.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  options.mesh_path = dir / "small.obj";
  const auto wrong = ReadAnimation(dir / "a.pc2", options);
  REQUIRE_FALSE(wrong.ok());
  CHECK_THAT(wrong.status().message(), Contains("small.obj") && Contains("3 vertices") && Contains("a.pc2 has 5"));
  options.mesh_path = dir / "mesh.txt";
  CHECK_THAT(options.Validate().message(), Contains("mesh_path") && Contains("mesh.txt"));
  options.mesh_path = dir / "mesh.obj";
  CHECK_FALSE(ReadAnimation(dir / "mesh.obj", options).ok());  // OBJ input has its own faces
}

TEST_CASE("animation_io: MD2 and famc are not writable, famc not readable here", "[io]") {
  TempDir dir;
  const Status md2 = WriteAnimation(SmallAnimation(), dir / "x.md2");
  REQUIRE_FALSE(md2.ok());
  CHECK(md2.code() == StatusCode::kInvalidArgument);
  CHECK_THAT(md2.message(), Contains("x.md2"));
  CHECK(WriteAnimation(SmallAnimation(), dir / "x.famc").code() == StatusCode::kInvalidArgument);
  CHECK(ReadAnimation(dir / "x.famc").status().code() == StatusCode::kInvalidArgument);
  CHECK(dir.Entries().empty());
}

TEST_CASE("animation_io: MDD rest-pose option reaches the reader", "[io]") {
  TempDir dir;
  ByteWriter w;
  w.PutI32BE(1);
  w.PutI32BE(1);
  w.PutF32BE(0);
  for (float v : {9.f, 9.f, 9.f, 1.f, 2.f, 3.f}) w.PutF32BE(v);
  famc::testing::WriteBytes(dir / "rest.mdd", w.bytes());
  CHECK_THAT(ReadAnimation(dir / "rest.mdd").status().message(), Contains("rest-pose block"));
  ReadOptions options;
  options.mdd_skip_rest_block = true;
  const auto r = ReadAnimation(dir / "rest.mdd", options);
  REQUIRE(r.ok());
  CHECK(r->vertex(0, 0) == Eigen::Vector3d(1, 2, 3));
}
