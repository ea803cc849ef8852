// The glTF reader on hand-made files (every interpolation against the
// reference of scene_reference.h, every kind of bad input of issue 21), the
// .glb writer's round trip, and the assimp reader's refusal of what it cannot
// read.
#include "codec/io/gltf.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/io/animation_io.h"
#include "codec/io/scene_rig.h"
#include "io_test_util.h"
#include "scene_reference.h"

namespace famc {
namespace {

using nlohmann::json;
using testing::TempDir;

std::string Base64(const std::vector<uint8_t>& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < b.size(); i += 3) {
    uint32_t v = static_cast<uint32_t>(b[i]) << 16;
    if (i + 1 < b.size()) v |= static_cast<uint32_t>(b[i + 1]) << 8;
    if (i + 2 < b.size()) v |= b[i + 2];
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < b.size() ? k[v & 63] : '=';
  }
  return out;
}

// A triangle skinned to two joints (node 1 the root joint, node 2 its child,
// animated in translation), with one morph target animated in weight: the
// buffer is built here, one view per accessor.
struct Fixture {
  json j;
  std::vector<uint8_t> bin;

  template <class T>
  int Add(const std::vector<T>& values, int component, const char* type, size_t count) {
    const size_t offset = bin.size();
    const auto* p = reinterpret_cast<const uint8_t*>(values.data());
    bin.insert(bin.end(), p, p + values.size() * sizeof(T));
    while (bin.size() % 4) bin.push_back(0);
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
    json a = {
        {"bufferView", j["bufferViews"].size() - 1}, {"componentType", component}, {"count", count}, {"type", type}};
    j["accessors"].push_back(a);
    return static_cast<int>(j["accessors"].size() - 1);
  }

  explicit Fixture(const std::string& interpolation = "LINEAR") {
    j["asset"] = {{"version", "2.0"}};
    const int pos = Add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, 5126, "VEC3", 3);
    j["accessors"][pos]["min"] = {0, 0, 0};
    j["accessors"][pos]["max"] = {1, 1, 0};
    const int idx = Add<uint16_t>({0, 1, 2}, 5123, "SCALAR", 3);
    const int joints = Add<uint8_t>({0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, 5121, "VEC4", 3);
    const int weights = Add<float>({1, 0, 0, 0, 1, 0, 0, 0, 0.5, 0.5, 0, 0}, 5126, "VEC4", 3);
    std::vector<float> ibm;
    for (int m = 0; m < 2; ++m)
      for (int k = 0; k < 16; ++k) ibm.push_back(k % 5 == 0 ? 1.0f : 0.0f);
    const int inverse_bind = Add<float>(ibm, 5126, "MAT4", 2);
    const int times = Add<float>({0, 1, 2}, 5126, "SCALAR", 3);
    j["accessors"][times]["min"] = {0};
    j["accessors"][times]["max"] = {2};
    const bool cubic = interpolation == "CUBICSPLINE";
    std::vector<float> tr = {0, 0, 0, 0, 2, 0, 1, 2, 0};
    if (cubic) tr = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 0, 1, 0, 0, 1, 2, 0, 0, 0, 0};
    const int translation = Add<float>(tr, 5126, "VEC3", tr.size() / 3);
    const int target = Add<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, 5126, "VEC3", 3);
    j["accessors"][target]["min"] = {0, 0, 1};
    j["accessors"][target]["max"] = {0, 0, 1};
    const int morph = Add<float>({0, 1, 0.5f}, 5126, "SCALAR", 3);
    j["buffers"] = json::array({{{"byteLength", bin.size()}}});
    j["meshes"] =
        json::array({{{"name", "tri"},
                      {"primitives",
                       json::array({{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
                                     {"indices", idx},
                                     {"targets", json::array({{{"POSITION", target}}})}}})},
                      {"weights", {0}}}});
    j["skins"] = json::array({{{"joints", {1, 2}}, {"inverseBindMatrices", inverse_bind}}});
    j["nodes"] = json::array({{{"mesh", 0}, {"skin", 0}}, {{"children", {2}}}, {{"name", "tip"}}});
    j["scenes"] = json::array({{{"nodes", {0, 1}}}});
    j["scene"] = 0;
    j["animations"] = json::array(
        {{{"name", "move"},
          {"samplers", json::array({{{"input", times}, {"output", translation}, {"interpolation", interpolation}},
                                    {{"input", times}, {"output", morph}}})},
          {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 2}, {"path", "translation"}}}},
                                    {{"sampler", 1}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  }

  std::string Text() {
    json out = j;
    out["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64(bin);
    return out.dump();
  }
  std::vector<uint8_t> Bytes() {
    const std::string t = Text();
    return std::vector<uint8_t>(t.begin(), t.end());
  }
  // Accessor `a`'s bytes, for corrupting them.
  uint8_t* Data(int a) {
    return bin.data() + j["bufferViews"][j["accessors"][a]["bufferView"].get<size_t>()]["byteOffset"].get<size_t>();
  }
};

StatusOr<Animation> Parse(Fixture& f, AssetOptions options = {}) {
  options.fps = options.fps > 0 ? options.fps : 4;
  return ParseGltf(f.Bytes(), "mem.gltf", options);
}

// The message of a failed parse (the test fails if it parsed).
std::string Failure(Fixture& f, AssetOptions options = {}) {
  auto a = Parse(f, options);
  REQUIRE_FALSE(a.ok());
  INFO(a.status().message());
  CHECK(a.status().message().rfind("mem.gltf: ", 0) == 0);
  return a.status().message();
}

void CheckAgainstReference(Fixture& f) {
  TempDir dir;
  const std::string path = dir / "fixture.gltf";
  testing::WriteText(path, f.Text());
  AssetOptions options;
  options.fps = 8;  // keys 1 s apart: every frame between keys is interpolated
  options.weld = false;
  auto a = ReadGltf(path, options);
  REQUIRE(a.ok());
  REQUIRE(a->num_frames() == 17);
  const testing::reference::Gltf g = testing::reference::LoadGltf(path);
  for (int fr = 0; fr < a->num_frames(); ++fr) {
    const std::vector<double> expected = testing::reference::EvaluateGltf(g, fr / 8.0);
    for (int v = 0; v < 3; ++v)
      for (int c = 0; c < 3; ++c)
        CHECK(a->vertex(fr, v)[c] == Approx(expected[static_cast<size_t>(3 * v + c)]).margin(1e-12));
  }
}

TEST_CASE("gltf: LINEAR, STEP and CUBICSPLINE channels with skin and morph equal the reference", "[io][gltf]") {
  for (const char* interpolation : {"LINEAR", "STEP", "CUBICSPLINE"}) {
    INFO(interpolation);
    Fixture f(interpolation);
    CheckAgainstReference(f);
  }
}

TEST_CASE("gltf: known values of the interpolations", "[io][gltf]") {
  rig::Track t;
  t.times = {0, 2};
  t.width = 1;
  t.values = {1, 3};
  double v = 0;
  rig::SampleTrack(t, 0.5, &v);
  CHECK(v == 1.5);
  t.interpolation = rig::Interpolation::kStep;
  rig::SampleTrack(t, 1.9, &v);
  CHECK(v == 1);
  rig::SampleTrack(t, 5, &v);
  CHECK(v == 3);
  // Hermite: values 0 and 1, tangents 0 (in, value, out per key): smoothstep.
  t.interpolation = rig::Interpolation::kCubicSpline;
  t.values = {0, 0, 0, 0, 1, 0};
  rig::SampleTrack(t, 0.5, &v);  // s = 1/4: 3s^2 - 2s^3
  CHECK(v == Approx(3.0 / 16 - 2.0 / 64));
  // Rotations slerp: halfway between identity and 90 degrees about z is 45.
  rig::Track r;
  r.times = {0, 1};
  r.width = 4;
  r.rotation = true;
  r.values = {0, 0, 0, 1, 0, 0, std::sqrt(0.5), std::sqrt(0.5)};
  double q[4];
  rig::SampleTrack(r, 0.5, q);
  CHECK(q[2] == Approx(std::sin(M_PI / 8)));
  CHECK(q[3] == Approx(std::cos(M_PI / 8)));
}

TEST_CASE("gltf: bad input is an error naming the file and the part", "[io][gltf]") {
  SECTION("no animation") {
    Fixture f;
    f.j.erase("animations");
    CHECK(Failure(f) == "mem.gltf: has no animation (nothing moves to benchmark)");
  }
  SECTION("an animation that moves nothing") {
    Fixture f;
    f.j["animations"][0]["channels"].erase(1);  // no morph
    float* tr = reinterpret_cast<float*>(f.Data(6));
    std::fill(tr, tr + 9, 0.0f);
    CHECK(Failure(f) == "mem.gltf: animation 'move' moves nothing over the time range");
  }
  SECTION("a joint index out of range") {
    Fixture f;
    f.Data(2)[4] = 5;
    CHECK_THAT(Failure(f),
               Catch::Contains("mesh 'tri' primitive 0: vertex 1: joint 5 out of range: skin '#0' has 2 joints"));
  }
  SECTION("weights that sum to zero") {
    Fixture f;
    float* w = reinterpret_cast<float*>(f.Data(3));
    std::fill(w + 4, w + 8, 0.0f);
    CHECK_THAT(Failure(f), Catch::Contains("mesh 'tri' primitive 0: the weights of vertex 1 sum to zero"));
  }
  SECTION("NaN in an accessor") {
    Fixture f;
    reinterpret_cast<float*>(f.Data(0))[4] = std::numeric_limits<float>::quiet_NaN();
    CHECK_THAT(Failure(f), Catch::Contains("accessor 0 (mesh 'tri' primitive 0 POSITION): element 1 is not finite"));
  }
  SECTION("NaN in a morph target (read where it lies in the buffer otherwise)") {
    Fixture f;
    reinterpret_cast<float*>(f.Data(7))[4] = std::numeric_limits<float>::quiet_NaN();
    CHECK_THAT(Failure(f), Catch::Contains("accessor 7 (mesh 'tri' primitive 0 morph target 0 POSITION): element 1 is "
                                           "not finite"));
  }
  SECTION("a morph target's view shorter than its accessor") {
    Fixture f;
    f.j["bufferViews"][7]["byteLength"] = 24;
    CHECK_THAT(Failure(f), Catch::Contains("accessor 7 (mesh 'tri' primitive 0 morph target 0 POSITION): 3 elements"));
    CHECK_THAT(Failure(f), Catch::Contains("the buffer is shorter than the accessor"));
  }
  SECTION("a buffer shorter than its accessor") {
    Fixture f;
    f.j["accessors"][0]["count"] = 4;
    CHECK_THAT(Failure(f), Catch::Contains("accessor 0 (mesh 'tri' primitive 0 POSITION): 4 elements of 12 bytes"));
    CHECK_THAT(Failure(f), Catch::Contains("the buffer is shorter than the accessor"));
  }
  SECTION("a hostile count allocates nothing") {
    Fixture f;
    f.j["accessors"][0]["count"] = uint64_t{1} << 61;
    CHECK_THAT(Failure(f), Catch::Contains("the buffer is shorter than the accessor"));
  }
  SECTION("a morph target count that differs between primitives") {
    Fixture f;
    json second = f.j["meshes"][0]["primitives"][0];
    second.erase("targets");
    f.j["meshes"][0]["primitives"].push_back(second);
    CHECK(Failure(f) == "mem.gltf: mesh 'tri' primitive 1 has 0 morph targets, primitive 0 of the mesh 1");
  }
  SECTION("a required extension famcbench does not read") {
    Fixture f;
    f.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    f.j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    CHECK(Failure(f) ==
          "mem.gltf: requires the glTF extension KHR_draco_mesh_compression, which famcbench does not read");
  }
  SECTION("an unknown animation lists the available ones") {
    Fixture f;
    AssetOptions options;
    options.animation = "run";
    CHECK(Failure(f, options) == "mem.gltf: no animation 'run'; the file has: 0 'move'");
  }
  SECTION("a node cycle") {
    Fixture f;
    f.j["nodes"][2]["children"] = {1};
    CHECK(Failure(f) == "mem.gltf: node 1 is in a cycle of parents");
  }
  SECTION("not JSON at all") {
    Fixture f;
    auto a = ParseGltf(std::vector<uint8_t>{'{', 'x'}, "mem.gltf", AssetOptions());
    REQUIRE_FALSE(a.ok());
    CHECK(a.status().message().rfind("mem.gltf: glTF: ", 0) == 0);
  }
}

TEST_CASE("gltf: a missing .bin names the file and the buffer", "[io][gltf]") {
  TempDir dir;
  Fixture f;
  json j = f.j;
  j["buffers"][0]["uri"] = "missing.bin";
  const std::string path = dir / "scene.gltf";
  testing::WriteText(path, j.dump());
  auto a = ReadAnimation(path);
  REQUIRE_FALSE(a.ok());
  INFO(a.status().message());
  CHECK(a.status().message().rfind(path + ": glTF: ", 0) == 0);
  CHECK_THAT(a.status().message(), Catch::Contains("missing.bin"));
}

TEST_CASE("gltf: a file assimp cannot read gives its message after the file name", "[io][gltf]") {
  TempDir dir;
  const std::string path = dir / "broken.fbx";
  testing::WriteText(path, "Kaydara FBX Binary  garbage");
  auto a = ReadAnimation(path);
  REQUIRE_FALSE(a.ok());
  CHECK(a.status().message().rfind(path + ": assimp: ", 0) == 0);
}

TEST_CASE("gltf: a released morph target gives the same zero terms, sign included", "[io][gltf]") {
  // Every sign of weight and offset, zeros of both signs among the offsets
  // and the float64 storage (a value float32 cannot hold) as well.
  // And float32 values read where they lie (Borrowing, a glTF buffer's).
  const double values[] = {1.5, -2.0, 0.0, -0.0, 3.0, -1e-300};
  for (const int mode : {0, 1, 2}) {
    const bool as_float = mode != 1, borrowed = mode == 2;
    rig::MorphOffsets::Doubles d(2, 3);
    for (int i = 0; i < 6; ++i) d(i / 3, i % 3) = values[i];
    if (as_float) d(1, 2) = -0.25;
    std::vector<float> in_buffer(6);
    for (int i = 0; i < 6; ++i) in_buffer[static_cast<size_t>(i)] = static_cast<float>(d(i / 3, i % 3));
    rig::MorphOffsets t = borrowed ? rig::MorphOffsets::Borrowing(in_buffer.data(), 2) : rig::MorphOffsets(d);
    CHECK(t.borrowed() == borrowed);
    for (int v = 0; v < 2; ++v) {
      CHECK(t.row(v) == d.row(v).transpose());
      for (int c = 0; c < 3; ++c) CHECK(std::signbit(t(v, c)) == std::signbit(d(v, c)));
    }
    std::vector<double> before;
    for (const double w : {0.0, -0.0})
      for (int v = 0; v < 2; ++v)
        for (int c = 0; c < 3; ++c) before.push_back(t.Term(w, v, c));
    CHECK_FALSE(t.released());
    t.ReleaseValues();
    CHECK(t.released());
    size_t k = 0;
    for (const double w : {0.0, -0.0})
      for (int v = 0; v < 2; ++v)
        for (int c = 0; c < 3; ++c, ++k) {
          INFO("mode " << mode << ", weight " << w << ", value (" << v << ", " << c << ")");
          const double after = t.Term(w, v, c);
          CHECK(after == 0.0);
          CHECK(std::signbit(after) == std::signbit(before[k]));
        }
  }
}

TEST_CASE("gltf: the .glb writer's output reads back frame by frame", "[io][gltf]") {
  Animation in = testing::SmallAnimation(5);
  in.mutable_metadata().fps = 30;
  auto bytes = EncodeGlb(in, "out.glb");
  REQUIRE(bytes.ok());
  AssetOptions options;
  options.weld = false;
  AssetInfo info;
  auto back = ParseGltf(*bytes, "out.glb", options, &info);
  REQUIRE(back.ok());
  CHECK(info.fps == 30);  // from the key spacing
  CHECK(info.morph_targets == 4);
  REQUIRE(back->num_frames() == 5);
  REQUIRE(back->num_vertices() == in.num_vertices());
  CHECK(back->triangles() == in.triangles());
  // float32 storage: base + offset within float rounding.
  const double tol = 1e-6 * std::max(1.0, in.positions().cwiseAbs().maxCoeff());
  CHECK((back->positions() - in.positions()).cwiseAbs().maxCoeff() <= tol);
}

uint32_t Get32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t{b[at]} | uint32_t{b[at + 1]} << 8 | uint32_t{b[at + 2]} << 16 | uint32_t{b[at + 3]} << 24;
}
void Put32(std::vector<uint8_t>* b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) (*b)[at + static_cast<size_t>(k)] = static_cast<uint8_t>(v >> (8 * k));
}

// A .glb of the fixture: its JSON (buffer 0 without a uri, padded with
// spaces to a multiple of 4, or to one more when `align_json` is false) and
// its buffer as the BIN chunk, `bin_extra` bytes of zeros after it. The
// lengths are the ones a writer would put; the tests below change them.
std::vector<uint8_t> Glb(const json& j, const std::vector<uint8_t>& bin, bool align_json = true, size_t bin_extra = 0) {
  std::string text = j.dump();
  while (text.size() % 4 != (align_json ? 0 : 1)) text += ' ';
  std::vector<uint8_t> payload = bin;
  payload.resize(bin.size() + bin_extra, 0);
  while (payload.size() % 4) payload.push_back(0);
  std::vector<uint8_t> out;
  const auto u32 = [&out](size_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<uint8_t>(v >> (8 * k)));
  };
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  u32(2);
  u32(28 + text.size() + payload.size());
  u32(text.size());
  u32(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  u32(payload.size());
  u32(0x004E4942);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

// ReadGltf of the bytes as a file against ParseGltf of the same bytes (the
// whole-file way): the same animation or the same message. Returns whether
// ReadGltf took the BIN chunk apart.
bool ReadsLikeParse(const std::vector<uint8_t>& bytes, const std::string& name = "scene.glb") {
  TempDir dir;
  const std::string path = dir / name;
  testing::WriteBytes(path, bytes);
  AssetOptions options;
  options.fps = 4;
  options.weld = false;
  AssetInfo read_info, parse_info;
  auto read = ReadGltf(path, options, &read_info);
  auto parsed = ParseGltf(bytes, path, options, &parse_info);
  REQUIRE(read.ok() == parsed.ok());
  if (!read.ok()) {
    CHECK(read.status().message() == parsed.status().message());
  } else {
    CHECK(read->positions() == parsed->positions());  // exactly
    CHECK(read->triangles() == parsed->triangles());
    CHECK(read_info.nodes == parse_info.nodes);
    CHECK(read_info.morph_targets == parse_info.morph_targets);
    CHECK(read_info.joints == parse_info.joints);
    CHECK(read_info.frames == parse_info.frames);
  }
  return gltf_internal::ReadsBinChunkApart(path);
}

TEST_CASE("gltf: a .glb read with its BIN chunk apart equals the whole-file read, errors included", "[io][gltf]") {
  SECTION("the usual layout is read apart, with the same animation") {
    Fixture f;
    CHECK(ReadsLikeParse(Glb(f.j, f.bin)));
    CHECK(ReadsLikeParse(Glb(f.j, f.bin, true, 8)));  // a BIN chunk longer than the buffer
    for (const char* interpolation : {"STEP", "CUBICSPLINE"}) {
      Fixture g(interpolation);
      CHECK(ReadsLikeParse(Glb(g.j, g.bin)));
    }
    // The writer's own .glb.
    auto bytes = EncodeGlb(testing::SmallAnimation(5), "small.glb");
    REQUIRE(bytes.ok());
    CHECK(ReadsLikeParse(*bytes));
  }
  SECTION("errors in the content are named alike") {
    // Each change, and whether the BIN chunk is still read apart.
    const std::vector<std::pair<std::function<void(Fixture&)>, bool>> breaks = {
        {[](Fixture& f) { reinterpret_cast<float*>(f.Data(0))[4] = std::numeric_limits<float>::quiet_NaN(); }, true},
        {[](Fixture& f) { reinterpret_cast<float*>(f.Data(7))[4] = std::numeric_limits<float>::quiet_NaN(); }, true},
        {[](Fixture& f) { f.j["bufferViews"][7]["byteLength"] = 24; }, true},
        {[](Fixture& f) { f.j["accessors"][0]["count"] = uint64_t{1} << 61; }, true},
        {[](Fixture& f) { f.Data(2)[4] = 5; }, true},
        {[](Fixture& f) { f.j["nodes"][2]["children"] = {1}; }, true},
        {[](Fixture& f) { f.j["buffers"][0]["byteLength"] = f.bin.size() + 4; }, false},  // longer than the chunk
        {[](Fixture& f) { f.j["buffers"][0]["byteLength"] = 0; }, false},
        {[](Fixture& f) { f.j["buffers"][0]["byteLength"] = -4; }, false},
        {[](Fixture& f) { f.j["buffers"][0]["byteLength"] = "12"; }, false},
        {[](Fixture& f) { f.j["buffers"][0]["uri"] = "famc:glb-bin-chunk"; }, false},  // no such file
        {[](Fixture& f) {
           f.j["buffers"].push_back({{"byteLength", 4}});
         },
         false},  // a second buffer in the chunk
        {[](Fixture& f) {
           f.j["images"] = json::array({{{"uri", "famc:glb-bin-chunk"}}});
         },
         false},
        {[](Fixture& f) { f.j.erase("buffers"); }, false},
    };
    for (size_t b = 0; b < breaks.size(); ++b) {
      INFO("break " << b);
      Fixture f;
      breaks[b].first(f);
      CHECK(ReadsLikeParse(Glb(f.j, f.bin)) == breaks[b].second);
    }
  }
  SECTION("a buffer of byteLength 0, on which tinygltf throws, is an error naming the file") {
    Fixture f;
    f.j["buffers"][0]["byteLength"] = 0;
    auto a = ParseGltf(Glb(f.j, f.bin), "mem.glb", AssetOptions());
    REQUIRE_FALSE(a.ok());
    CHECK(a.status().message().rfind("mem.glb: glTF: ", 0) == 0);
  }
  SECTION("a container tinygltf refuses, or one of another layout, is read whole") {
    Fixture f;
    const std::vector<uint8_t> good = Glb(f.j, f.bin);
    const size_t bin_at = 20 + Get32(good, 12);
    std::vector<std::vector<uint8_t>> variants;
    variants.push_back(Glb(f.j, f.bin, false));           // a JSON chunk whose end is not aligned
    variants.emplace_back(good.begin(), good.end() - 4);  // truncated
    std::vector<uint8_t> trailing = good;
    trailing.insert(trailing.end(), 8, 0);  // bytes after the length in the header
    variants.push_back(trailing);
    std::vector<uint8_t> long_bin = good;
    Put32(&long_bin, bin_at, Get32(good, bin_at) + 4);  // a BIN chunk past the end
    variants.push_back(long_bin);
    std::vector<uint8_t> odd_bin = good;
    Put32(&odd_bin, bin_at, Get32(good, bin_at) - 1);  // a BIN chunk not a multiple of 4
    variants.push_back(odd_bin);
    std::vector<uint8_t> bad_type = good;
    bad_type[bin_at + 4] = 'X';
    variants.push_back(bad_type);
    std::vector<uint8_t> version = good;
    Put32(&version, 4, 1);
    variants.push_back(version);
    std::vector<uint8_t> no_bin(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(bin_at));
    Put32(&no_bin, 8, static_cast<uint32_t>(bin_at));
    variants.push_back(no_bin);
    std::vector<uint8_t> hostile = good;
    Put32(&hostile, 12, 0xFFFFFFFFu);  // a JSON chunk of 4 GB
    variants.push_back(hostile);
    for (size_t v = 0; v < variants.size(); ++v) {
      INFO("variant " << v);
      CHECK_FALSE(ReadsLikeParse(variants[v]));
    }
  }
}

TEST_CASE("gltf: a large primitive evaluates to the same doubles on one and on two threads", "[io][gltf]") {
  // 201 x 200 = 40,200 vertices, above the evaluation's threaded size; four
  // frames of different motion (a zero offset among them).
  const int nx = 201, ny = 200, nv = nx * ny, nf = 4;
  PositionMatrix positions(nf, 3 * nv);
  for (int f = 0; f < nf; ++f)
    for (int v = 0; v < nv; ++v) {
      const double x = v % nx, y = v / nx;
      positions(f, 3 * v) = x + (f == 2 ? 0.0 : 0.01 * f * std::sin(0.1 * y));
      positions(f, 3 * v + 1) = y - 0.02 * f * std::cos(0.07 * x);
      positions(f, 3 * v + 2) = 0.5 * f * std::sin(0.05 * (x + y));
    }
  std::vector<int32_t> tris;
  for (int y = 0; y + 1 < ny; ++y)
    for (int x = 0; x + 1 < nx; ++x) {
      const int a = y * nx + x, b = a + 1, c = a + nx, d = c + 1;
      tris.insert(tris.end(), {a, b, d, a, d, c});
    }
  TriangleMatrix triangles(static_cast<Eigen::Index>(tris.size() / 3), 3);
  std::copy(tris.begin(), tris.end(), triangles.data());
  const Animation in(positions, triangles);
  auto bytes = EncodeGlb(in, "large.glb");
  REQUIRE(bytes.ok());
  AssetOptions options;
  options.weld = false;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = ParseGltf(*bytes, "large.glb", options);
  omp_set_num_threads(2);
  auto two = ParseGltf(*bytes, "large.glb", options);
  omp_set_num_threads(saved);
  REQUIRE(one.ok());
  REQUIRE(two.ok());
  REQUIRE(one->num_vertices() == nv);
  CHECK(std::memcmp(one->positions().data(), two->positions().data(),
                    static_cast<size_t>(one->positions().size()) * sizeof(double)) == 0);
  const double tol = 1e-6 * std::max(1.0, in.positions().cwiseAbs().maxCoeff());
  CHECK((two->positions() - in.positions()).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("gltf: two morph targets naming one accessor read the values of two copies of it", "[io][gltf]") {
  // A grid of 2,000 vertices, so that each target spans whole pages of the
  // buffer. Target 0 is spent after the first key, target 1 then still
  // reads the same accessor: the pages of a spent target read in place go
  // back to the system, which must not take the other's values. The same
  // file with the second target on a copy of the data is the reference.
  const int nx = 50, ny = 40, nv = nx * ny;
  for (const bool shared : {true, false}) {
    json j;
    std::vector<uint8_t> bin;
    const auto add = [&](const std::vector<uint8_t>& bytes, int component, const char* type, size_t count) {
      const size_t offset = bin.size();
      bin.insert(bin.end(), bytes.begin(), bytes.end());
      while (bin.size() % 4) bin.push_back(0);
      j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size()}});
      j["accessors"].push_back({{"bufferView", j["bufferViews"].size() - 1},
                                {"componentType", component},
                                {"count", count},
                                {"type", type}});
      return static_cast<int>(j["accessors"].size() - 1);
    };
    const auto floats = [](const std::vector<float>& v) {
      const auto* p = reinterpret_cast<const uint8_t*>(v.data());
      return std::vector<uint8_t>(p, p + v.size() * sizeof(float));
    };
    std::vector<float> pos, offsets;
    for (int v = 0; v < nv; ++v) {
      const float x = static_cast<float>(v % nx), y = static_cast<float>(v / nx);
      pos.insert(pos.end(), {x, y, 0.0f});
      offsets.insert(offsets.end(), {0.25f * std::sin(0.3f * y), 0.0f, 1.0f + 0.01f * x});
    }
    std::vector<uint32_t> tris;
    for (int y = 0; y + 1 < ny; ++y)
      for (int x = 0; x + 1 < nx; ++x) {
        const uint32_t a = static_cast<uint32_t>(y * nx + x), b = a + 1, c = a + nx, d = c + 1;
        tris.insert(tris.end(), {a, b, d, a, d, c});
      }
    const int p = add(floats(pos), 5126, "VEC3", nv);
    j["accessors"][p]["min"] = {0, 0, 0};
    j["accessors"][p]["max"] = {nx - 1, ny - 1, 0};
    const auto* ti = reinterpret_cast<const uint8_t*>(tris.data());
    const int idx = add(std::vector<uint8_t>(ti, ti + tris.size() * 4), 5125, "SCALAR", tris.size());
    const int t0 = add(floats(offsets), 5126, "VEC3", nv);
    const int t1 = shared ? t0 : add(floats(offsets), 5126, "VEC3", nv);
    const int times = add(floats({0, 1, 2}), 5126, "SCALAR", 3);
    j["accessors"][times]["min"] = {0};
    j["accessors"][times]["max"] = {2};
    const int weights = add(floats({1, 0, 0, 0.5f, 0, 1}), 5126, "SCALAR", 6);
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] =
        json::array({{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + Base64(bin)}}});
    j["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", p}}},
                                       {"indices", idx},
                                       {"targets", json::array({{{"POSITION", t0}}, {{"POSITION", t1}}})}}})},
          {"weights", {0, 0}}}});
    j["nodes"] = json::array({{{"mesh", 0}}});
    j["scenes"] = json::array({{{"nodes", {0}}}});
    j["scene"] = 0;
    j["animations"] =
        json::array({{{"samplers", json::array({{{"input", times}, {"output", weights}}})},
                      {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
    const std::string text = j.dump();
    AssetOptions options;
    options.fps = 4;
    options.weld = false;
    auto a = ParseGltf(std::vector<uint8_t>(text.begin(), text.end()), "two.gltf", options);
    REQUIRE(a.ok());
    REQUIRE(a->num_frames() == 9);
    REQUIRE(a->num_vertices() == nv);
    // Frame 8 (t = 2): target 0 at weight 0, target 1 at weight 1.
    for (int v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c) {
        const size_t i = static_cast<size_t>(3 * v + c);
        if (a->vertex(8, v)[c] != static_cast<double>(pos[i]) + static_cast<double>(offsets[i]))
          FAIL((shared ? "shared" : "copied")
               << " accessor: vertex " << v << " coordinate " << c << " is " << a->vertex(8, v)[c]);
      }
  }
}

}  // namespace
}  // namespace famc
