#include "codec/pipeline/registry.h"

#include <string>

#include <catch2/catch.hpp>

#include "codec/pipeline/pipeline.h"
#include "tests/codec/pipeline/fake_coder.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::testing::FakeOptions;
using famc::testing::MakeFakeCoder;
using famc::testing::MakeNamedFakeCoder;

namespace {

CoderRegistry TestRegistry() {
  CoderRegistry r;
  REQUIRE(r.Register([] { return CoderRegistry::Builtin().Create("none").value()->Clone(); }).ok());
  REQUIRE(r.Register(&MakeFakeCoder).ok());
  return r;
}

}  // namespace

TEST_CASE("registry: unknown coder name lists the known names", "[pipeline]") {
  auto c = CoderRegistry::Builtin().Create("lifty");
  REQUIRE_FALSE(c.ok());
  CHECK(c.status().code() == StatusCode::kInvalidArgument);
  // Every built-in name, in registration order (the list grows with coders).
  CHECK_THAT(c.status().message(), Catch::StartsWith("unknown coder 'lifty' (known coders: none, dct, lift"));
  CHECK_THAT(c.status().message(), Catch::Contains(", quant-zstd, draco"));
  CHECK_THAT(c.status().message(), Catch::Contains(", pca, lift-opt, ld"));
  CHECK_THAT(TestRegistry().Create("x").status().message(), Catch::EndsWith("(known coders: none, fake)"));
}

TEST_CASE("registry: none has no parameters, so every --set key is unknown", "[pipeline]") {
  auto c = CoderRegistry::Builtin().Create("none", {{"qCoord", "8"}});
  REQUIRE_FALSE(c.ok());
  CHECK(c.status().code() == StatusCode::kInvalidArgument);
  CHECK(c.status().message() == "coder 'none': unknown parameter 'qCoord' (this coder has no parameters)");
}

TEST_CASE("registry: unknown key lists the coder's keys, bad values name key and value", "[pipeline]") {
  const CoderRegistry r = TestRegistry();
  auto msg = [&](std::vector<CoderParamValue> s) { return r.Create("fake", s).status().message(); };
  CHECK(msg({{"bitz", "3"}}) ==
        "coder 'fake': unknown parameter 'bitz' (known parameters: bits, scale, flag, mode, label)");
  CHECK(msg({{"bits", "abc"}}) ==
        "coder 'fake': parameter 'bits': value 'abc' is not an integer (allowed [1, 16] bits)");
  CHECK(msg({{"bits", "8.5"}}) ==
        "coder 'fake': parameter 'bits': value '8.5' is not an integer (allowed [1, 16] bits)");
  CHECK(msg({{"bits", "17"}}) == "coder 'fake': parameter 'bits': value '17' is outside [1, 16] bits");
  CHECK(msg({{"scale", "nan"}}) ==
        "coder 'fake': parameter 'scale': value 'nan' is not a finite number (allowed [0.125, 4])");
  CHECK(msg({{"scale", "0.1"}}) == "coder 'fake': parameter 'scale': value '0.1' is outside [0.125, 4]");
  CHECK(msg({{"scale", ""}}) ==
        "coder 'fake': parameter 'scale': value '' is not a finite number (allowed [0.125, 4])");
  // Cross-field / option checks come from the options' Validate().
  CHECK(msg({{"bits", "13"}}) == "fake: bits must not be 13");
  CHECK(r.Create("fake", {{"bits", "12"}, {"scale", "0.5"}}).ok());
}

TEST_CASE("registry: parameter table reports units, defaults and ranges", "[pipeline]") {
  auto c = TestRegistry().Create("fake");
  REQUIRE(c.ok());
  const auto params = (*c)->Params();
  REQUIRE(params.size() == 5);
  CHECK(params[0].key == "bits");
  CHECK(params[0].unit == "bits");
  CHECK(params[0].kind == ParamKind::kInteger);
  CHECK(params[0].default_value.number == 8);
  CHECK(params[0].min_value == 1);
  CHECK(params[0].max_value == 16);
  CHECK(params[1].kind == ParamKind::kReal);
  CHECK(params[1].default_value.number == 1.0);
  CHECK(params[2].kind == ParamKind::kBoolean);
  CHECK(params[2].default_value.number == 1);
  CHECK(params[3].AllowedText() == "plain (0), fancy (3)");
  CHECK(params[4].default_value.text == "x");
}

TEST_CASE("registry: options changed in code are held to the table's ranges by Validate", "[pipeline]") {
  auto typed = std::make_unique<TypedCoder<FakeOptions>>(
      *dynamic_cast<const TypedCoder<FakeOptions>*>(TestRegistry().Create("fake").value().get()));
  CHECK(typed->Validate().ok());
  typed->mutable_options().bits = 40;
  CHECK(typed->Validate().message() == "coder 'fake': parameter 'bits': value '40' is outside [1, 16] bits");
  typed->mutable_options().bits = 13;  // in range, refused by the cross-field rule
  CHECK(typed->Validate().message() == "fake: bits must not be 13");
}

TEST_CASE("registry: booleans, enumerations and strings parse by name and keep a numeric canonical form",
          "[pipeline]") {
  const CoderRegistry r = TestRegistry();
  auto c = r.Create("fake", {{"flag", "false"}, {"mode", "fancy"}, {"label", "my-run_2"}});
  REQUIRE(c.ok());
  CHECK((*c)->Descriptor() == "fake:bits=8,scale=1,flag=0,mode=3,label=my-run_2");
  auto again = r.FromDescriptor((*c)->Descriptor());
  REQUIRE(again.ok());
  CHECK((*again)->Descriptor() == (*c)->Descriptor());
  // The numeric spelling parses too (descriptors of earlier streams).
  auto numeric = r.Create("fake", {{"flag", "1"}, {"mode", "3"}});
  REQUIRE(numeric.ok());
  CHECK((*numeric)->Descriptor() == "fake:bits=8,scale=1,flag=1,mode=3,label=x");
  auto msg = [&](std::vector<CoderParamValue> s) { return r.Create("fake", s).status().message(); };
  CHECK(msg({{"flag", "yes"}}) ==
        "coder 'fake': parameter 'flag': value 'yes' is not a boolean (allowed 0/1 (or "
        "false/true))");
  CHECK(msg({{"mode", "1"}}) ==
        "coder 'fake': parameter 'mode': value '1' is not one of the values (allowed plain (0), fancy (3))");
  CHECK(msg({{"label", "a\tb"}}) ==
        "coder 'fake': parameter 'label': value 'a\tb' holds a control character (allowed any text without "
        "control characters)");
}

TEST_CASE("registry: descriptor lists every parameter and parses back", "[pipeline]") {
  const CoderRegistry r = TestRegistry();
  auto c = r.Create("fake", {{"scale", "0.3"}});
  REQUIRE(c.ok());
  CHECK((*c)->Descriptor() == "fake:bits=8,scale=0.3,flag=1,mode=0,label=x");
  auto back = r.FromDescriptor((*c)->Descriptor());
  REQUIRE(back.ok());
  CHECK((*back)->Descriptor() == "fake:bits=8,scale=0.3,flag=1,mode=0,label=x");
  CHECK((*back)->Values() == (*c)->Values());
  CHECK(r.FromDescriptor("fake").value()->Descriptor() == "fake:bits=8,scale=1,flag=1,mode=0,label=x");
  CHECK(r.FromDescriptor("none").value()->Descriptor() == "none");
  CHECK_THAT(r.FromDescriptor("fake:bits").status().message(), Catch::Contains("'bits' is not of the form key=value"));
  CHECK_THAT(r.FromDescriptor("fake:bits=2,").status().message(), Catch::Contains("is not of the form key=value"));
}

TEST_CASE("registry: duplicate name or id is refused", "[pipeline]") {
  CoderRegistry r = TestRegistry();
  CHECK_THAT(r.Register(&MakeFakeCoder).message(), Catch::Contains("name 'fake' registered twice"));
}

TEST_CASE("registry: the stream header carries the configuration to the decoder", "[pipeline]") {
  const CoderRegistry r = TestRegistry();
  auto c = r.Create("fake", {{"scale", "0.25"}, {"bits", "5"}});
  REQUIRE(c.ok());
  const Animation a = famc::testing::MakeTestAnimation(3, 6);
  auto enc = Encode(a, **c);
  REQUIRE(enc.ok());
  CHECK(enc->descriptor == "fake:bits=5,scale=0.25,flag=1,mode=0,label=x");
  auto dec = Decode(enc->bytes, "f.famc", r);
  REQUIRE(dec.ok());
  CHECK(dec->positions() == enc->reconstruction.positions());
  auto info = InspectStream(enc->bytes, "f.famc", r);
  REQUIRE(info.ok());
  CHECK(info->descriptor == "fake:bits=5,scale=0.25,flag=1,mode=0,label=x");
  // In the built-in registry id 1 is `dct`: the recorded name 'fake' does not
  // match it, a clear error.
  auto builtin = Decode(enc->bytes, "f.famc");
  REQUIRE_FALSE(builtin.ok());
  CHECK(builtin.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(builtin.status().message(),
             Catch::Contains("f.famc: header: coder id 1 is 'dct' but the recorded name is 'fake'"));
}

TEST_CASE("registry: a copy of the built-in registry takes a coder of one's own and leaves the original as it was",
          "[pipeline]") {
  const std::vector<std::string> builtin_names = CoderRegistry::Builtin().Names();
  CoderRegistry mine = CoderRegistry::Builtin();
  REQUIRE(mine.Register([] { return MakeNamedFakeCoder("mine", CoderId::kUnregistered); }).ok());
  std::vector<std::string> expected = builtin_names;
  expected.push_back("mine");
  CHECK(mine.Names() == expected);
  CHECK(CoderRegistry::Builtin().Names() == builtin_names);
  CHECK(mine.Create("lift").ok());
  CHECK(mine.Create("mine").ok());
  CHECK_THAT(CoderRegistry::Builtin().Create("mine").status().message(), Catch::Contains("unknown coder 'mine'"));
  // A built-in name or id is still taken in the copy.
  CHECK_THAT(mine.Register([] { return MakeNamedFakeCoder("lift", CoderId::kUnregistered); }).message(),
             Catch::Contains("name 'lift' registered twice"));
  CHECK_THAT(mine.Register([] { return MakeNamedFakeCoder("other", CoderId::kLift); }).message(),
             Catch::Contains("coder id 2 of 'other' already used by 'lift'"));
}

TEST_CASE(
    "registry: coders outside famcbench share kUnregistered, decode by their recorded name, and the built-in "
    "registry refuses their streams",
    "[pipeline]") {
  CoderRegistry r = CoderRegistry::Builtin();
  REQUIRE(r.Register([] { return MakeNamedFakeCoder("half", CoderId::kUnregistered); }).ok());
  REQUIRE(r.Register([] { return MakeNamedFakeCoder("double", CoderId::kUnregistered); }).ok());
  const Animation a = famc::testing::MakeTestAnimation(3, 6);
  for (const auto& [name, scale] : {std::pair<std::string, double>{"half", 0.5}, {"double", 2.0}}) {
    INFO(name);
    auto c = r.Create(name, {{"scale", std::to_string(scale)}});
    REQUIRE(c.ok());
    auto enc = Encode(a, **c);
    REQUIRE(enc.ok());
    // The container parses the stream whoever registered its coder.
    auto parsed = ParseStream(enc->bytes, "u.famc");
    REQUIRE(parsed.ok());
    CHECK(parsed->header.coder_id == CoderId::kUnregistered);
    CHECK(parsed->header.coder_name == name);
    // Each stream reaches its own coder (by id alone, the second would meet
    // the first and a name mismatch), configured from the header.
    auto dec = Decode(enc->bytes, "u.famc", r);
    INFO(dec.status().ToString());
    REQUIRE(dec.ok());
    CHECK(dec->positions() == enc->reconstruction.positions());
    CHECK(dec->positions().isApprox(a.positions() * scale, 1e-6));  // float32 positions
    auto builtin = Decode(enc->bytes, "u.famc");
    REQUIRE_FALSE(builtin.ok());
    CHECK(builtin.status().code() == StatusCode::kCorruptStream);
    CHECK_THAT(builtin.status().message(),
               Catch::StartsWith("u.famc: header: coder '" + name +
                                 "' (id 255: a coder registered outside famcbench) is not in this registry"));
    CHECK_FALSE(InspectStream(enc->bytes, "u.famc").ok());
  }
  // The id alone names none of them.
  CHECK(r.CreateById(CoderId::kUnregistered).status().code() == StatusCode::kCorruptStream);
}
