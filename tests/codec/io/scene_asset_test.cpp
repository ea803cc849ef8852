// The scene readers on real assets of Debian's assimp-testmodels
// (scripts/install-deps.sh installs it: a missing file fails the test),
// against the slow references of scene_reference.h, and the glTF reader
// against the assimp reader on the same file.
#include <filesystem>

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "codec/io/assimp_scene.h"
#include "codec/io/gltf.h"
#include "scene_reference.h"

namespace famc {
namespace {

namespace ref = testing::reference;

const std::string kModels = "/usr/share/assimp/models/";

std::string Asset(const std::string& relative) {
  const std::string path = kModels + relative;
  INFO("assimp-testmodels file " << path << " (scripts/install-deps.sh installs the package)");
  REQUIRE(std::filesystem::is_regular_file(path));
  return path;
}

// Largest distance between a frame of `a` and the reference positions, as a
// fraction of frame 0's diagonal.
double Deviation(const Animation& a, int f, const std::vector<double>& expected) {
  REQUIRE(expected.size() == static_cast<size_t>(3 * a.num_vertices()));
  double worst = 0;
  for (int v = 0; v < a.num_vertices(); ++v) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = a.vertex(f, v)[c] - expected[static_cast<size_t>(3 * v + c)];
      d2 += d * d;
    }
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst / a.Diagonal0();
}

// The tolerance of every comparison with a reference: the 1e-5 of
// frame 0's diagonal.
constexpr double kTolerance = 1e-5;

void CheckGltfAgainstReference(const std::string& path, int frames, double fps, int vertices) {
  AssetOptions options;
  options.weld = false;  // the reference does not weld
  AssetInfo info;
  auto animation = ReadGltf(path, options, &info);
  REQUIRE(animation.ok());
  CHECK(info.fps == fps);
  CHECK(animation->num_frames() == frames);
  CHECK(animation->num_vertices() == vertices);
  const ref::Gltf g = ref::LoadGltf(path);
  double worst = 0;
  for (int f = 0; f < animation->num_frames(); ++f)
    worst = std::max(worst, Deviation(*animation, f, ref::EvaluateGltf(g, info.start_seconds + f / info.fps)));
  WARN(path << ": largest deviation from the reference " << worst << " of the diagonal over " << frames << " frames");
  CHECK(worst <= kTolerance);
}

void CheckAssimpAgainstReference(const std::string& path, int frames, double fps, int vertices) {
  AssetOptions options;
  options.weld = false;
  AssetInfo info;
  auto animation = ReadAssimpScene(path, options, &info);
  REQUIRE(animation.ok());
  CHECK(info.fps == fps);
  CHECK(animation->num_frames() == frames);
  CHECK(animation->num_vertices() == vertices);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  REQUIRE(scene != nullptr);
  double worst = 0;
  for (int f = 0; f < animation->num_frames(); ++f)
    worst = std::max(worst, Deviation(*animation, f, ref::EvaluateAssimp(*scene, 0, info.start_seconds + f / fps)));
  WARN(path << ": largest deviation from the reference " << worst << " of the diagonal over " << frames << " frames");
  CHECK(worst <= kTolerance);
}

TEST_CASE("scene assets: glTF simple_skin equals the reference skinning", "[io][scene]") {
  // 12 keys 0.5 s apart: the default rate is 2 fps, 12 frames.
  CheckGltfAgainstReference(Asset("glTF2/simple_skin/simple_skin.gltf"), 12, 2, 10);
}

TEST_CASE("scene assets: glTF AnimatedMorphCube equals the reference morph", "[io][scene]") {
  // Keys 1/30 s apart over 4.2 s: 30 fps, 126 frames, 24 vertices (8 after the weld).
  const std::string path = Asset("glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  CheckGltfAgainstReference(path, 126, 30, 24);
  auto welded = ReadAnimation(path);
  REQUIRE(welded.ok());
  CHECK(welded->num_vertices() == 8);
  CHECK(welded->num_triangles() == 12);
}

TEST_CASE("scene assets: FBX animation_with_skeleton equals the reference skinning", "[io][scene]") {
  CheckAssimpAgainstReference(Asset("FBX/animation_with_skeleton.fbx"), 21, 24, 4224);
}

TEST_CASE("scene assets: FBX huesitos equals the reference skinning", "[io][scene]") {
  CheckAssimpAgainstReference(Asset("FBX/huesitos.fbx"), 40, 25, 256);
}

TEST_CASE("scene assets: the weld keeps every trajectory and numbers vertices in first-use order", "[io][scene]") {
  const std::string path = Asset("FBX/animation_with_skeleton.fbx");
  AssetOptions raw_options;
  raw_options.weld = false;
  auto raw = ReadAssimpScene(path, raw_options);
  AssetInfo info;
  auto welded = ReadAssimpScene(path, AssetOptions(), &info);
  REQUIRE(raw.ok());
  REQUIRE(welded.ok());
  CHECK(info.vertices_before_weld == 4224);
  CHECK(welded->num_vertices() == 1058);
  CHECK(welded->num_triangles() == 2112);
  // Every raw vertex has a welded vertex with the same trajectory, and the
  // welded vertices appear in the raw order of their first occurrence.
  int next = 0;
  for (int v = 0; v < raw->num_vertices() && next < welded->num_vertices(); ++v) {
    if ((raw->positions().col(3 * v) - welded->positions().col(3 * next)).cwiseAbs().maxCoeff() == 0 &&
        (raw->positions().col(3 * v + 1) - welded->positions().col(3 * next + 1)).cwiseAbs().maxCoeff() == 0)
      ++next;
  }
  CHECK(next == welded->num_vertices());
}

TEST_CASE("scene assets: the glTF reader and the assimp reader agree on simple_skin", "[io][scene]") {
  const std::string path = Asset("glTF2/simple_skin/simple_skin.gltf");
  AssetOptions options;
  options.fps = 10;  // between the keys too
  auto mine = ReadGltf(path, options);
  auto theirs = ReadAssimpScene(path, options);
  REQUIRE(mine.ok());
  REQUIRE(theirs.ok());
  REQUIRE(mine->num_frames() == theirs->num_frames());
  REQUIRE(mine->num_vertices() == theirs->num_vertices());
  // assimp may order vertices differently: match them by frame 0.
  double worst = 0;
  for (int v = 0; v < mine->num_vertices(); ++v) {
    int best = -1;
    double best_d = 1e300;
    for (int u = 0; u < theirs->num_vertices(); ++u) {
      const double d = (mine->vertex(0, v) - theirs->vertex(0, u)).norm();
      if (d < best_d) best_d = d, best = u;
    }
    for (int f = 0; f < mine->num_frames(); ++f)
      worst = std::max(worst, (mine->vertex(f, v) - theirs->vertex(f, best)).norm() / mine->Diagonal0());
  }
  WARN("simple_skin: glTF reader vs assimp reader, largest deviation " << worst << " of the diagonal");
  CHECK(worst <= kTolerance);
}

TEST_CASE("scene assets: anim_test.x, whose mesh names bones its hierarchy lacks, is refused clearly", "[io][scene]") {
  // assimp-testmodels' X/anim_test.txt: "the mesh referres to four bones, only
  // two of them are stored in the corresponding node hierarchy".
  const std::string path = Asset("X/anim_test.x");
  auto a = ReadAnimation(path);
  REQUIRE_FALSE(a.ok());
  CHECK(a.status().message().find(path) != std::string::npos);
  CHECK(a.status().message().find("bone 'joint3' names no node") != std::string::npos);
}

TEST_CASE("scene assets: --animation by name or index, an unknown one lists them", "[io][scene]") {
  const std::string path = Asset("FBX/huesitos.fbx");
  AssetOptions options;
  options.animation = "Armature|Action";
  CHECK(ReadAssimpScene(path, options).ok());
  options.animation = "0";
  CHECK(ReadAssimpScene(path, options).ok());
  options.animation = "walk";
  auto bad = ReadAssimpScene(path, options);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.status().message() == path + ": no animation 'walk'; the file has: 0 'Armature|Action'");
}

TEST_CASE("scene assets: a time range and a frame rate choose the samples", "[io][scene]") {
  const std::string path = Asset("FBX/huesitos.fbx");
  AssetOptions options;
  options.fps = 10;
  options.time_start = 0.5;
  options.time_end = 1.0;
  AssetInfo info;
  auto part = ReadAssimpScene(path, options, &info);
  REQUIRE(part.ok());
  CHECK(part->num_frames() == 6);
  CHECK(part->metadata().fps == 10);
  // Frame 0 of the range is the full animation's frame at 0.5 s.
  AssetOptions full_options;
  full_options.fps = 10;
  auto full = ReadAssimpScene(path, full_options);
  REQUIRE(full.ok());
  CHECK((part->positions().row(0) - full->positions().row(5)).cwiseAbs().maxCoeff() <= 1e-9 * full->Diagonal0());
}

}  // namespace
}  // namespace famc
