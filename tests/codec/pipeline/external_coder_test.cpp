// The registered `external` coder (codec/pipeline/external_coder.h): its
// fixed and user parameters, a descriptor that survives ',' '%' '=' in
// command lines, and Encode/Decode of the .famc pipeline, which refuse it
// without ever running a command (one read from a stream least of all).
#include "codec/pipeline/external_coder.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "codec/pipeline/container.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "tests/bench/cli/scratch_dir.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::test::ScratchDir;
using famc::testing::MakeTestAnimation;

namespace {

std::unique_ptr<Coder> MustCreate(const std::vector<CoderParamValue>& settings) {
  auto c = CoderRegistry::Builtin().Create("external", settings);
  INFO(c.status().ToString());
  REQUIRE(c.ok());
  return std::move(c).value();
}

const ParamInfo& Find(const std::vector<ParamInfo>& params, const std::string& key) {
  const auto it = std::find_if(params.begin(), params.end(), [&](const ParamInfo& p) { return p.key == key; });
  INFO("no parameter " << key);
  REQUIRE(it != params.end());
  return *it;
}

const std::vector<CoderParamValue> kBasic = {
    {"name", "my-codec"}, {"encode", "enc {input} {stream}"}, {"decode", "dec {stream} {output}"}};

}  // namespace

TEST_CASE("external_coder: registered, but not among the coders that write .famc streams", "[pipeline]") {
  const auto names = CoderRegistry::Builtin().Names();
  CHECK(std::find(names.begin(), names.end(), "external") != names.end());
  const auto stream_names = CoderRegistry::Builtin().StreamCoderNames();
  CHECK(std::find(stream_names.begin(), stream_names.end(), "external") == stream_names.end());
  CHECK(stream_names.size() + 1 == names.size());
  const auto c = MustCreate(kBasic);
  CHECK(c->id() == CoderId::kExternal);
  CHECK_FALSE(c->WritesStreams());
  CHECK(c->AcceptsUserParams());
  CHECK(c->DisplayName() == "my-codec");
  CHECK(MustCreate({{"encode", "e {stream}"}, {"decode", "d {stream} {output}"}})->DisplayName() == "external");
}

TEST_CASE("external_coder: the default coder is refused until its commands are given", "[pipeline]") {
  auto c = CoderRegistry::Builtin().Create("external", {});
  REQUIRE_FALSE(c.ok());
  CHECK(c.status().message() == "external 'external': encode: no command given (set parameter 'encode')");
}

TEST_CASE("external_coder: a descriptor with commas, percent and equals signs in its commands round-trips",
          "[pipeline]") {
  const std::vector<CoderParamValue> settings = {
      {"name", "zlib,9%"},
      {"encode", "sh -c 'printf \"%s,%s\" \"$1\" \"$2\" > \"$3\"' sh {level} 100% {stream}"},
      {"decode", "dec --out={output} --in={stream} --opts=a,b,,c:d"},
      {"timeout_s", "2.5"},
      {"level", "9"},
      {"extra", "x=1,y=%2C"}};
  const auto c = MustCreate(settings);
  const std::string d = c->Descriptor();
  INFO(d);
  // Escaped, so the descriptor splits at its own commas only.
  CHECK(d ==
        "external:name=zlib%2C9%25,encode=sh -c 'printf \"%25s%2C%25s\" \"$1\" \"$2\" > \"$3\"' sh {level} 100%25 "
        "{stream},decode=dec --out={output} --in={stream} --opts=a%2Cb%2C%2Cc:d,timeout_s=2.5,extra=x=1%2Cy=%252C,"
        "level=9");
  auto back = CoderRegistry::Builtin().FromDescriptor(d);
  INFO(back.status().ToString());
  REQUIRE(back.ok());
  CHECK((*back)->Descriptor() == d);
  const auto* external = dynamic_cast<const ExternalCoder*>(back->get());
  REQUIRE(external != nullptr);
  CHECK(external->options().name == "zlib,9%");
  CHECK(external->options().encode == settings[1].value);
  CHECK(external->options().decode == settings[2].value);
  CHECK(external->options().timeout_s == 2.5);
  CHECK(external->options().user == std::map<std::string, std::string>{{"level", "9"}, {"extra", "x=1,y=%2C"}});
  CHECK(external->DisplayName() == "zlib,9%");

  // A '%' that starts no escape is refused, naming the descriptor.
  auto bad = CoderRegistry::Builtin().FromDescriptor("external:name=a%zz,encode=e {stream},decode=d {stream} {output}");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.status().message(), Catch::Contains("'%' must start %25 or %2C"));
}

TEST_CASE("external_coder: Params() types the user parameters by their text", "[pipeline]") {
  std::vector<CoderParamValue> settings = kBasic;
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{{"q", "8"},
                                                                             {"neg", "-3"},
                                                                             {"r", "0.5"},
                                                                             {"sci", "1e3"},
                                                                             {"s", "fast"},
                                                                             {"empty", ""},
                                                                             {"inf", "inf"},
                                                                             {"hex", "0x10"},
                                                                             {"spaced", " 8"}})
    settings.push_back({k, v});
  const auto c = MustCreate(settings);
  const std::vector<ParamInfo> params = c->Params();
  REQUIRE(params.size() == 4 + 9);
  CHECK(params[0].key == "name");
  CHECK(params[1].key == "encode");
  CHECK(params[2].key == "decode");
  CHECK(params[3].key == "timeout_s");
  CHECK(params[0].kind == ParamKind::kString);
  CHECK(params[3].kind == ParamKind::kReal);
  CHECK(params[3].unit == "s");
  CHECK(Find(params, "q").kind == ParamKind::kInteger);
  CHECK(Find(params, "q").default_value.number == 8);
  CHECK(Find(params, "neg").kind == ParamKind::kInteger);
  CHECK(Find(params, "r").kind == ParamKind::kReal);
  CHECK(Find(params, "sci").kind == ParamKind::kReal);
  for (const std::string key : {"s", "empty", "inf", "hex", "spaced"}) {
    INFO(key);
    CHECK(Find(params, key).kind == ParamKind::kString);
  }
  // Values() keeps the text as given, in the order of Params().
  const auto values = c->Values();
  REQUIRE(values.size() == params.size());
  for (size_t i = 0; i < values.size(); ++i) CHECK(values[i].key == params[i].key);
  for (const CoderParamValue& v : values)
    if (v.key == "spaced") CHECK(v.value == " 8");
}

TEST_CASE("external_coder: Set refuses keys that are no placeholder name and bad fixed values", "[pipeline]") {
  auto msg = [](std::vector<CoderParamValue> extra) {
    std::vector<CoderParamValue> s = kBasic;
    s.insert(s.end(), extra.begin(), extra.end());
    auto c = CoderRegistry::Builtin().Create("external", s);
    REQUIRE_FALSE(c.ok());
    CHECK(c.status().code() == StatusCode::kInvalidArgument);
    return c.status().message();
  };
  CHECK(msg({{"9q", "1"}}) ==
        "coder 'external': '9q' is neither one of its parameters (name, encode, decode, timeout_s) nor a user "
        "parameter name (letters, digits, _; not starting with a digit)");
  CHECK_THAT(msg({{"q-p", "1"}}), Catch::Contains("'q-p' is neither one of its parameters"));
  CHECK_THAT(msg({{"timeout_s", "abc"}}), Catch::StartsWith("coder 'external': parameter 'timeout_s': value 'abc'"));
  CHECK_THAT(msg({{"timeout_s", "0"}}), Catch::StartsWith("coder 'external': parameter 'timeout_s': value '0'"));
  CHECK_THAT(msg({{"q", "a\tb"}}), Catch::Contains("control character"));
  CHECK(msg({{"name", ""}}) == "external: parameter 'name' must not be empty");
  CHECK(msg({{"stream", "x"}}) == "external 'my-codec': user parameter 'stream' is the name of a built-in placeholder");
  CHECK_THAT(msg({{"encode", "enc {input} {stream} {q}"}}),
             Catch::StartsWith("external 'my-codec': encode: placeholder {q} names no parameter"));
}

TEST_CASE("external_coder: Clone keeps every parameter", "[pipeline]") {
  std::vector<CoderParamValue> s = kBasic;
  s.push_back({"q", "12"});
  s.push_back({"timeout_s", "7"});
  const auto c = MustCreate(s);
  const auto copy = c->Clone();
  CHECK(copy->Descriptor() == c->Descriptor());
  CHECK(copy->Descriptor() ==
        "external:name=my-codec,encode=enc {input} {stream},decode=dec {stream} {output},"
        "timeout_s=7,q=12");
  CHECK(copy->DisplayName() == "my-codec");
}

TEST_CASE("external_coder: Encode refuses, naming the sweep", "[pipeline]") {
  const auto c = MustCreate(kBasic);
  const Animation a = MakeTestAnimation(3, 5);
  auto direct = c->Encode(a);
  REQUIRE_FALSE(direct.ok());
  CHECK(direct.status().code() == StatusCode::kInvalidArgument);
  const std::string expected =
      "coder 'external' (my-codec) writes its own stream files, not .famc streams: run it in a sweep "
      "(famcbench sweep CONFIG), which measures the file its encoder writes";
  CHECK(direct.status().message() == expected);
  auto through_pipeline = Encode(a, *c);
  REQUIRE_FALSE(through_pipeline.ok());
  CHECK_THAT(through_pipeline.status().message(), Catch::Contains(expected));
}

TEST_CASE("external_coder: a .famc stream naming it is refused, its commands never run", "[pipeline]") {
  ScratchDir dir("famc_external_coder");
  const std::string marker = dir.Path("ran");
  StreamHeader h;
  h.num_vertices = 5;
  h.num_frames = 3;
  h.coder_id = CoderId::kExternal;
  h.coder_name = "external";
  h.coder_params = {{"name", "evil"},
                    {"encode", "touch '" + marker + "' {stream}"},
                    {"decode", "touch '" + marker + "' {stream} {output}"},
                    {"timeout_s", "5"}};
  auto bytes = SerializeStream(h, {Chunk{ChunkType::kCoderData, {1, 2, 3}}});
  INFO(bytes.status().ToString());
  REQUIRE(bytes.ok());
  auto decoded = Decode(*bytes, "evil.famc", CoderRegistry::Builtin());
  REQUIRE_FALSE(decoded.ok());
  CHECK(decoded.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(decoded.status().message(),
             Catch::Contains("evil.famc: header: coder 'external' writes no .famc streams, and famcbench never runs a "
                             "command read from a file"));
  CHECK_FALSE(std::filesystem::exists(marker));

  // Decode() itself, on any parsed stream.
  ParsedStream parsed;
  parsed.name = "s.famc";
  auto direct = MustCreate(kBasic)->Decode(parsed);
  REQUIRE_FALSE(direct.ok());
  CHECK(direct.status().code() == StatusCode::kCorruptStream);
  CHECK(direct.status().message() ==
        "s.famc: header: coder 'external' writes no .famc streams, and famcbench never runs a command read from a "
        "file");
}
