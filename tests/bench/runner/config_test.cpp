// Sweep config validation (bench/runner/config.h): every error names the
// config and the JSON path of the bad key.
#include "bench/runner/config.h"

#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "bench/runner/sequence_input.h"
#include "codec/mesh/refine.h"
#include "famc_test_paths.h"

using namespace famc;

namespace {

// A valid config: two sequences, none + lift with a ladder + dct.
FiguresJson Base() {
  return FiguresJson::parse(R"({
    "name": "t",
    "sequences": [{"name": "a", "data": "cow", "frames": [0, 10]}, {"name": "b", "path": "x.md2"}],
    "coders": [{"coder": "none"},
               {"coder": "lift", "params": {"qAT": 10}, "ladder": {"qCoord": [4, 5, 6]}},
               {"coder": "dct", "label": "dct8", "params": {"qDCT": 8}}]
  })");
}

std::string ErrorOf(const FiguresJson& j) {
  auto c = ParseConfig(j, "cfg.json");
  REQUIRE_FALSE(c.ok());
  CHECK(c.status().code() == StatusCode::kInvalidArgument);
  CHECK(c.status().message().rfind("cfg.json: ", 0) == 0);  // starts with the file name
  return c.status().message();
}

}  // namespace

TEST_CASE("config: a valid config parses with its defaults", "[runner]") {
  auto c = ParseConfig(Base(), "cfg.json");
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  CHECK(c->name == "t");
  CHECK(c->fps == 25);
  CHECK(c->threads == 0);
  CHECK(c->repetitions == 1);
  CHECK_FALSE(c->metrics.surface);
  REQUIRE(c->sequences.size() == 2);
  CHECK(c->sequences[0].frames == std::make_pair(0, 10));
  CHECK_FALSE(c->sequences[1].frames.has_value());
  REQUIRE(c->coders.size() == 3);
  CHECK(c->coders[0].label == "none");
  CHECK(c->coders[2].label == "dct8");
  REQUIRE(c->coders[1].ladder.has_value());
  CHECK(c->coders[1].ladder->key == "qCoord");
  CHECK(c->coders[1].ladder->values == std::vector<double>{4, 5, 6});
  CHECK(c->json == Base());
}

TEST_CASE("config: errors name the JSON path of the bad key", "[runner]") {
  FiguresJson j = Base();
  SECTION("unknown key in a sequence") {
    j["sequences"][1]["frame"] = FiguresJson::array({0, 3});
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].frame: unknown key"));
  }
  SECTION("unknown top-level key") {
    j["repetition"] = 3;
    CHECK_THAT(ErrorOf(j), Catch::Contains("repetition: unknown key"));
  }
  SECTION("unknown coder") {
    j["coders"][2]["coder"] = "dctt";
    const std::string e = ErrorOf(j);
    CHECK_THAT(e, Catch::Contains("coders[2].coder"));
    CHECK_THAT(e, Catch::Contains("dctt"));
  }
  SECTION("unknown parameter in a ladder lists the known keys") {
    j["coders"][1]["ladder"] = FiguresJson::parse(R"({"qCoordd": [4]})");
    const std::string e = ErrorOf(j);
    CHECK_THAT(e, Catch::Contains("coders[1].ladder.qCoordd"));
    CHECK_THAT(e, Catch::Contains("qCoord, qAT"));
  }
  SECTION("unknown fixed parameter") {
    j["coders"][2]["params"]["qdct"] = 8;
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[2].params.qdct"));
  }
  SECTION("out-of-range ladder value names its index") {
    j["coders"][1]["ladder"]["qCoord"] = FiguresJson::array({4, 5, 30});
    const std::string e = ErrorOf(j);
    CHECK_THAT(e, Catch::Contains("coders[1].ladder.qCoord[2]"));
    CHECK_THAT(e, Catch::Contains("[1, 24]"));
  }
  SECTION("a fraction for an integer parameter") {
    j["coders"][1]["ladder"]["qCoord"] = FiguresJson::array({4.5});
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].ladder.qCoord[0]"));
  }
  SECTION("a string ladder value") {
    j["coders"][1]["ladder"]["qCoord"] = FiguresJson::array({4, "5"});
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].ladder.qCoord[1]: must be a number"));
  }
  SECTION("empty ladder") {
    j["coders"][1]["ladder"]["qCoord"] = FiguresJson::array();
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].ladder.qCoord: must be a non-empty list"));
  }
  SECTION("two ladder keys") {
    j["coders"][1]["ladder"]["qAT"] = FiguresJson::array({8});
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].ladder: must be an object with exactly one key"));
  }
  SECTION("duplicate label") {
    j["coders"][2]["label"] = "lift";
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[2].label: duplicate label 'lift'"));
  }
  SECTION("duplicate sequence name") {
    j["sequences"][1]["name"] = "a";
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].name: duplicate sequence name"));
  }
  SECTION("both data and path") {
    j["sequences"][0]["path"] = "x";
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[0]: needs exactly one of"));
  }
  SECTION("bad frame range") {
    j["sequences"][0]["frames"] = FiguresJson::array({5, 5});
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[0].frames"));
  }
  SECTION("wrong type") {
    j["threads"] = "two";
    CHECK_THAT(ErrorOf(j), Catch::Contains("threads: must be an integer"));
  }
  SECTION("anchor must be a label") {
    j["anchor"] = "pca";
    CHECK_THAT(ErrorOf(j), Catch::Contains("anchor: 'pca' is not the label"));
  }
  SECTION("missing name") {
    j.erase("name");
    CHECK_THAT(ErrorOf(j), Catch::Contains("name: required key is missing"));
  }
  SECTION("empty sequences") {
    j["sequences"] = FiguresJson::array();
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences: must be a non-empty list"));
  }
  SECTION("a swept key also fixed") {
    j["coders"][1]["params"]["qCoord"] = 4;
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].params.qCoord: is also the swept ladder key"));
  }
  SECTION("two points with one descriptor") {
    j["coders"][1]["ladder"]["qCoord"] = FiguresJson::array({4, 4});
    CHECK_THAT(ErrorOf(j), Catch::Contains("coders[1].ladder.qCoord[1]: the same coder descriptor"));
  }
}

TEST_CASE("config: bad JSON names the file, the line and the byte offset", "[runner]") {
  auto j = ParseJsonText("{\"name\": }", "cfg.json");
  REQUIRE_FALSE(j.ok());
  CHECK_THAT(j.status().message(), Catch::StartsWith("cfg.json: line 1, column 10 (byte 9): name: invalid JSON"));
}

// Every integer key, at 2^63 (read as an unsigned that get<long long>()
// would wrap to -2^63), at 2^64 - 1 and at -2^63 (below it the reader refuses
// the literal itself, json_text_test.cpp).
TEST_CASE("config: integers out of range are reported as written", "[runner]") {
  for (const char* big : {"9223372036854775808", "18446744073709551615", "-9223372036854775808"}) {
    INFO(big);
    const std::string b = big;
    auto with = [&](const std::string& text) {
      auto j = ParseJsonText(text, "cfg.json");
      REQUIRE(j.ok());
      return ErrorOf(*j);
    };
    const std::string seq = R"("sequences": [{"name": "a", "data": "cow"}], )";
    const std::string none = R"("coders": [{"coder": "none"}])";
    CHECK_THAT(with(R"({"name": "t", "threads": )" + b + ", " + seq + none + "}"),
               Catch::Contains("cfg.json: threads: value " + b + " is outside [1, 4096]"));
    CHECK_THAT(with(R"({"name": "t", "repetitions": )" + b + ", " + seq + none + "}"),
               Catch::Contains("cfg.json: repetitions: value " + b + " is outside [1, 1000]"));
    CHECK_THAT(
        with(R"({"name": "t", "sequences": [{"name": "a", "data": "cow", "frames": [0, )" + b + "]}], " + none + "}"),
        Catch::Contains("cfg.json: sequences[0].frames[1]: value " + b + " is outside [1, 1073741824]"));
    CHECK_THAT(with(R"({"name": "t", )" + seq + R"("coders": [{"coder": "lift", "params": {"qAT": )" + b + "}}]}"),
               Catch::Contains("cfg.json: coders[0].params.qAT: ") && Catch::Contains("value '" + b + "' is outside"));
    CHECK_THAT(
        with(R"({"name": "t", )" + seq + R"("coders": [{"coder": "lift", "ladder": {"qCoord": [4, )" + b + "]}}]}"),
        Catch::Contains("cfg.json: coders[0].ladder.qCoord[1]: ") && Catch::Contains("value '" + b + "' is outside"));
  }
}

TEST_CASE("config: points are planned in sequence then coder then ladder order", "[runner]") {
  auto c = ParseConfig(Base(), "cfg.json");
  REQUIRE(c.ok());
  auto plan = PlanPoints(*c);
  REQUIRE(plan.ok());
  REQUIRE(plan->size() == 10);  // 2 sequences x (1 + 3 + 1)
  const PlannedPoint& p = (*plan)[2];
  CHECK(p.index == 2);
  CHECK(p.sequence == "a");
  CHECK(p.label == "lift");
  CHECK(p.ladder_index == 1);
  REQUIRE(p.swept.has_value());
  CHECK(p.swept->first == "qCoord");
  CHECK(p.swept->second == 5);
  CHECK_THAT(p.descriptor, Catch::StartsWith("lift:qCoord=5,qAT=10,"));
  CHECK((*plan)[0].descriptor == "none");
  CHECK_FALSE((*plan)[0].swept.has_value());
  CHECK((*plan)[5].sequence == "b");
  CHECK((*plan)[9].label == "dct8");
}

TEST_CASE("config: booleans and enumerations by name give the canonical text of --set", "[runner]") {
  FiguresJson j = Base();
  j["coders"].push_back(FiguresJson::parse(
      R"({"coder": "ld", "params": {"ldPred": "rotation-invariant", "skinning": false}, "ladder": {"ldB": [2, 3]}})"));
  auto c = ParseConfig(j, "cfg.json");
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  const CoderSpec& ld = c->coders.back();
  REQUIRE(ld.params.size() == 2);
  CHECK(ld.params[0].value == "2");
  CHECK(ld.params[1].value == "0");
  j["coders"].back()["params"]["ldPred"] = "curly";
  CHECK_THAT(ErrorOf(j), Catch::Contains("coders[3].params.ldPred: coder 'ld': parameter 'ldPred': value 'curly' is "
                                         "not one of the values"));
}

TEST_CASE("config: a sequence's scene-asset keys (fps, animation, time, weld) are checked", "[runner]") {
  FiguresJson j = Base();
  j["sequences"][1] = FiguresJson::parse(
      R"({"name": "fbx", "path": "rig.fbx", "fps": 30, "animation": "Walk", "time": [0.5, 2], "weld": false})");
  auto c = ParseConfig(j, "cfg.json");
  REQUIRE(c.ok());
  const SequenceSpec& s = c->sequences[1];
  CHECK(s.fps == 30.0);
  CHECK(s.animation == "Walk");
  REQUIRE(s.time);
  CHECK(s.time->first == 0.5);
  CHECK(s.time->second == 2.0);
  CHECK_FALSE(s.weld);
  j["sequences"][1]["animation"] = 2;  // an index
  c = ParseConfig(j, "cfg.json");
  REQUIRE(c.ok());
  CHECK(c->sequences[1].animation == "2");
  CHECK_FALSE(c->sequences[0].fps);  // the config's
  CHECK(c->sequences[0].weld);

  SECTION("an unknown key still lists the known ones") {
    j["sequences"][1]["weld_tolerance"] = 1;
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].weld_tolerance: unknown key (known keys: name, data, path, "
                                           "frames, fps, animation, time, weld, subdivide, stretch)"));
  }
  SECTION("fps out of range") {
    j["sequences"][1]["fps"] = 0;
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].fps: must be in (0, 1e6] Hz"));
  }
  SECTION("time backwards") {
    j["sequences"][1]["time"] = FiguresJson::array({2, 1});
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].time: the end must not be before the start"));
  }
  SECTION("time not a pair") {
    j["sequences"][1]["time"] = 3;
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].time: must be [start, end] in seconds"));
  }
  SECTION("weld not a boolean") {
    j["sequences"][1]["weld"] = 1;
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].weld: must be true or false"));
  }
  SECTION("a negative animation index") {
    j["sequences"][1]["animation"] = -1;
    CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[1].animation: an index must not be negative"));
  }
}

TEST_CASE("config: the scaling keys subdivide and stretch are integers in their ranges", "[runner]") {
  FiguresJson j = Base();
  j["sequences"][0]["subdivide"] = 2;
  j["sequences"][0]["stretch"] = 4;
  auto c = ParseConfig(j, "cfg.json");
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  CHECK(c->sequences[0].subdivide == 2);
  CHECK(c->sequences[0].stretch == 4);
  CHECK(c->sequences[1].subdivide == 0);
  CHECK(c->sequences[1].stretch == 1);
  j["sequences"][0]["subdivide"] = 7;
  CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[0].subdivide"));
  CHECK_THAT(ErrorOf(j), Catch::Contains("outside [0, 6]"));
  j["sequences"][0]["subdivide"] = 1.5;
  CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[0].subdivide"));
  j["sequences"][0]["subdivide"] = 1;
  j["sequences"][0]["stretch"] = 0;
  CHECK_THAT(ErrorOf(j), Catch::Contains("sequences[0].stretch"));
  CHECK_THAT(ErrorOf(j), Catch::Contains("outside [1, 64]"));
}

TEST_CASE("a sequence with subdivide and stretch is the refined animation, with its own input hash",
          "[runner][refine]") {
  const std::string faerie = FAMC_DATA_DIR "/faerie/faerie.md2";
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << faerie << ")");
  REQUIRE(std::filesystem::exists(faerie));
  FiguresJson j = FiguresJson::parse(R"({"name": "t", "sequences": [], "coders": [{"coder": "none"}]})");
  j["sequences"].push_back({{"name", "plain"}, {"path", faerie}, {"frames", {0, 8}}});
  j["sequences"].push_back({{"name", "big"}, {"path", faerie}, {"frames", {0, 8}}, {"subdivide", 1}, {"stretch", 3}});
  auto c = ParseConfig(j, "cfg.json");
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  auto plain = LoadSequence(*c, 0, "cfg.json", "");
  auto big = LoadSequence(*c, 1, "cfg.json", "");
  REQUIRE(plain.ok());
  INFO(big.status().ToString());
  REQUIRE(big.ok());
  auto expected = StretchAnimation(SubdivideAnimation(plain->animation, 1).value(), 3).value();
  CHECK(big->animation.num_frames() == 22);
  CHECK(big->animation.num_vertices() == expected.num_vertices());
  CHECK(big->animation.num_vertices() > 3 * plain->animation.num_vertices());
  CHECK(big->animation.positions() == expected.positions());
  CHECK(big->animation.triangles() == expected.triangles());
  CHECK(big->result.facts.num_vertices == expected.num_vertices());
  CHECK(big->result.input_sha256 != plain->result.input_sha256);
  CHECK(big->result.input_sha256 == InputSha256(expected));
}
