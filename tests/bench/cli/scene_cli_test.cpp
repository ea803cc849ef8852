// famcbench info / convert / encode / sweep on scene assets (Debian's
// assimp-testmodels) and their bad input: exit 2, a message naming the file,
// no output (issue 21).
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"

namespace {

const std::string kModels = "/usr/share/assimp/models/";

class SceneDir : public famc::test::ScratchDir {
 public:
  SceneDir() : ScratchDir("famc_scene_cli") {}
  famc::test::RunResult Famcbench(const std::string& args) const { return Exec(FAMC_CLI_PATH, args); }
};

TEST_CASE("scene cli: info describes a skinned FBX and its evaluation", "[cli][scene]") {
  SceneDir d;
  const std::string fbx = kModels + "FBX/animation_with_skeleton.fbx";
  REQUIRE(std::filesystem::is_regular_file(fbx));
  const auto r = d.Famcbench("info '" + fbx + "' --json");
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["asset"]["skins"] == 1);
  CHECK(j["asset"]["joints"] == 14);
  CHECK(j["asset"]["animations"][0]["name"] == "Armature|ArmatureAction");
  CHECK(j["asset"]["animations"][0]["keys"] == 126);
  CHECK(j["asset"]["evaluation"]["fps"] == 24);
  CHECK(j["asset"]["evaluation"]["vertices_before_weld"] == 4224);
  CHECK(j["animation"]["num_vertices"] == 1058);
  CHECK(j["animation"]["num_frames"] == 21);
  CHECK(j["animation"]["num_triangles"] == 2112);
  const auto raw = d.Famcbench("info '" + fbx + "' --json --no-weld --fps 10 --time 0:0.5");
  REQUIRE(raw.exit_status == 0);
  const auto k = nlohmann::json::parse(raw.out);
  CHECK(k["animation"]["num_vertices"] == 4224);
  CHECK(k["animation"]["num_frames"] == 6);
}

TEST_CASE("scene cli: convert and encode take glTF and FBX directly, and the .glb reads back", "[cli][scene]") {
  SceneDir d;
  const std::string gltf = kModels + "glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf";
  REQUIRE(d.Famcbench("convert '" + gltf + "' '" + d.Path("cube.pc2") + "'").exit_status == 0);
  CHECK(std::filesystem::file_size(d.Path("cube.pc2")) == 32u + 12u * 8u * 126u);
  const std::string fbx = kModels + "FBX/huesitos.fbx";
  const auto enc =
      d.Famcbench("encode '" + fbx + "' -o '" + d.Path("h.famc") + "' --coder lift --set qCoord=8 --fps 20");
  INFO(enc.err);
  REQUIRE(enc.exit_status == 0);
  REQUIRE(d.Famcbench("convert '" + d.Path("h.famc") + "' '" + d.Path("h.glb") + "'").exit_status == 0);
  const auto info = d.Famcbench("info '" + d.Path("h.glb") + "' --json");
  REQUIRE(info.exit_status == 0);
  const auto j = nlohmann::json::parse(info.out);
  CHECK(j["animation"]["num_vertices"] == 62);
  CHECK(j["animation"]["num_frames"] == 32);  // 1.56 s at 20 fps
  CHECK(j["animation"]["fps"] == 20);
  REQUIRE(d.Famcbench("convert '" + d.Path("h.glb") + "' '" + d.Path("h_%02d.ply") + "' --ply-ascii").exit_status == 0);
  CHECK(std::filesystem::is_regular_file(d.Path("h_32.ply")));
}

TEST_CASE("scene cli: bad input exits 2 naming the file and writes nothing", "[cli][scene]") {
  SceneDir d;
  const std::string out = d.Path("out.pc2");
  SECTION("a file with no animation") {
    const std::string still = kModels + "glTF2/BoxTextured-glTF/BoxTextured.gltf";
    REQUIRE(std::filesystem::is_regular_file(still));
    const auto r = d.Famcbench("convert '" + still + "' '" + out + "'");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(still + ": has no animation"));
  }
  SECTION("an unknown animation lists the available ones") {
    const auto r = d.Famcbench("convert '" + kModels + "FBX/huesitos.fbx' '" + out + "' --animation run");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains("no animation 'run'; the file has: 0 'Armature|Action'"));
  }
  SECTION("a mesh whose bones its hierarchy lacks") {
    const auto r = d.Famcbench("convert '" + kModels + "X/anim_test.x' '" + out + "'");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains("anim_test.x: mesh 'pCylinder1': bone 'joint3' names no node of the scene"));
  }
  SECTION("a file assimp cannot read") {
    const std::string bad = d.Write("bad.dae", "<COLLADA><garbage");
    const auto r = d.Famcbench("convert '" + bad + "' '" + out + "'");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains(bad + ": assimp: "));
  }
  SECTION("a bad time range") {
    const auto r = d.Famcbench("convert '" + kModels + "FBX/huesitos.fbx' '" + out + "' --time 2:1");
    CHECK(r.exit_status == 2);
    CHECK_THAT(r.err, Catch::Contains("--time"));
  }
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("scene cli: --max-vertex-frames bounds what a scene asset's evaluation may produce", "[cli][scene]") {
  SceneDir d;
  // 256 vertices before the weld x 32 frames at 20 fps: 8,192 positions.
  const std::string fbx = kModels + "FBX/huesitos.fbx";
  const std::string out = d.Path("h.pc2");
  const auto refused = d.Famcbench("convert '" + fbx + "' '" + out + "' --fps 20 --max-vertex-frames 8191");
  CHECK(refused.exit_status == 2);
  CHECK_THAT(refused.err, Catch::Contains("more than the limit of 8191 vertex positions"));
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(d.Famcbench("convert '" + fbx + "' '" + out + "' --fps 20 --max-vertex-frames 8192").exit_status == 0);
}

TEST_CASE("scene cli: a sweep takes a scene asset with its options", "[cli][scene]") {
  SceneDir d;
  const std::string config = d.Write(
      "c.json", R"({"name": "scene", "fps": 25, "anchor": "none",
    "sequences": [{"name": "bones", "path": ")" +
                    kModels + R"(FBX/huesitos.fbx", "fps": 20, "time": [0, 1], "weld": true},
                  {"name": "cube", "path": ")" +
                    kModels +
                    R"(glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", "animation": 0}],
    "coders": [{"coder": "none"}, {"coder": "quant-zstd", "params": {"q": 12}}]})");
  const auto r = d.Famcbench("sweep '" + config + "' -o '" + d.Path("r.json") + "' -q");
  INFO(r.err);
  REQUIRE(r.exit_status == 0);
  const auto j = nlohmann::json::parse(d.Slurp(d.Path("r.json")));
  REQUIRE(j["sequences"].size() == 2);
  CHECK(j["sequences"][0]["num_vertices"] == 62);
  CHECK(j["sequences"][0]["num_frames"] == 21);  // [0, 1] s at the sequence's 20 fps
  CHECK(j["sequences"][0]["fps"] == 20);
  CHECK(j["sequences"][1]["num_frames"] == 105);  // 4.2 s at the config's 25 fps
  for (const auto& p : j["points"]) CHECK(p["rate"]["fps"] == (p["sequence"] == "bones" ? 20 : 25));
}

}  // namespace
