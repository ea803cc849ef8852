// The .glb writer's output checked by the Khronos glTF validator (npm
// gltf-validator, pinned in tools/gltf-validator/package.json and installed
// by scripts/install-deps.sh: a missing validator fails this test).
#include <cstdio>
#include <filesystem>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "codec/io/animation_io.h"
#include "famc_test_paths.h"
#include "io_test_util.h"

namespace famc {
namespace {

const std::string kTool = std::string(FAMC_SOURCE_DIR) + "/tools/gltf-validator";

// Runs the validator on `path`; returns its report, `exit_code` its status.
nlohmann::json Validate(const std::string& path, int* exit_code) {
  INFO("the glTF validator is installed by scripts/install-deps.sh (npm ci --prefix tools/gltf-validator)");
  REQUIRE(std::filesystem::is_regular_file(kTool + "/node_modules/gltf-validator/package.json"));
  const std::string command = "node '" + kTool + "/validate.js' '" + path + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, n);
  const int status = ::pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  INFO(out);
  return nlohmann::json::parse(out);
}

void CheckValid(const Animation& animation, const std::string& path) {
  REQUIRE(WriteAnimation(animation, path).ok());
  int exit_code = -1;
  const nlohmann::json report = Validate(path, &exit_code);
  INFO(report.dump(2));
  CHECK(exit_code == 0);
  CHECK(report["issues"]["numErrors"] == 0);
  CHECK(report["issues"]["numWarnings"] == 0);
  CHECK(report["info"]["hasMorphTargets"] == (animation.num_frames() > 1));
  CHECK(report["info"]["animationCount"] == (animation.num_frames() > 1 ? 1 : 0));
}

TEST_CASE("gltf validator: decoded animations written as .glb have no error", "[io][gltf][validator]") {
  testing::TempDir dir;
  CheckValid(testing::SmallAnimation(6), dir / "small.glb");
  CheckValid(testing::SmallAnimation(1), dir / "still.glb");
  Animation points = testing::SmallAnimation(3);
  points.set_triangles(TriangleMatrix());
  CheckValid(points, dir / "points.glb");
  const std::string fbx = "/usr/share/assimp/models/FBX/animation_with_skeleton.fbx";
  REQUIRE(std::filesystem::is_regular_file(fbx));
  auto character = ReadAnimation(fbx);
  REQUIRE(character.ok());
  CheckValid(*character, dir / "character.glb");
}

TEST_CASE("gltf validator: it does find errors (a broken .glb fails)", "[io][gltf][validator]") {
  testing::TempDir dir;
  const std::string path = dir / "broken.glb";
  testing::WriteText(path, "glTF\x02\x00\x00\x00garbage");
  int exit_code = -1;
  const nlohmann::json report = Validate(path, &exit_code);
  CHECK(exit_code == 1);
  CHECK(report["issues"]["numErrors"].get<int>() > 0);
}

}  // namespace
}  // namespace famc
