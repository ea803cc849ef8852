// The decoded-size limit (coder.h DecodeLimits, docs/hostile_input.md
// "Decoding limits"): one number, checked by Decode against the header
// before any coder runs, raised by the caller.
#include <catch2/catch.hpp>

#include "codec/pipeline/coder.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

namespace famc {
namespace {

StreamHeader Header(int32_t v, int32_t f, int32_t t) {
  StreamHeader h;
  h.num_vertices = v;
  h.num_frames = f;
  h.num_triangles = t;
  return h;
}

}  // namespace

TEST_CASE("decode limits: the default, its range and the check against a header", "[pipeline]") {
  const DecodeLimits limits;
  CHECK(limits.max_vertex_frames == int64_t{1} << 25);
  CHECK(limits.Validate().ok());
  for (const int64_t bad : {int64_t{0}, int64_t{-1}, kMaxStreamVertexFrames + 1}) {
    DecodeLimits l;
    l.max_vertex_frames = bad;
    const Status s = l.Validate();
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK_THAT(s.message(),
               Catch::Contains("max_vertex_frames = " + std::to_string(bad)) && Catch::Contains("[1, 268435456]"));
  }
  // V·F and T, each against the one number.
  CHECK(limits.Check(Header(1 << 12, 1 << 13, 0), "s.famc").ok());
  CHECK(limits.Check(Header(1, 1, 1 << 25), "s.famc").ok());
  const Status frames = limits.Check(Header(1, (1 << 25) + 1, 0), "s.famc");
  CHECK(frames.code() == StatusCode::kInvalidArgument);
  CHECK(frames.message() ==
        "s.famc: header declares V x F = 1 x 33554433 = 33554433 vertex positions, above the decoding limit of "
        "33554432 (DecodeLimits::max_vertex_frames; raise it with --max-vertex-frames, up to 268435456)");
  const Status triangles = limits.Check(Header(3, 1, (1 << 25) + 1), "s.famc");
  CHECK_THAT(triangles.message(), Catch::StartsWith("s.famc: header declares T = 33554433 triangles"));
  // Products beyond 32 bits are computed exactly.
  CHECK_FALSE(limits.Check(Header(INT32_MAX, INT32_MAX, 0), "s.famc").ok());
}

TEST_CASE("decode limits: Admitting raises the default to a sequence's own size, up to the ceiling", "[pipeline]") {
  CHECK(DecodeLimits::Admitting(1000, 2000).max_vertex_frames == DecodeLimits::kDefaultMaxVertexFrames);
  CHECK(DecodeLimits::Admitting(int64_t{1} << 26, 7).max_vertex_frames == int64_t{1} << 26);
  CHECK(DecodeLimits::Admitting(5, int64_t{1} << 27).max_vertex_frames == int64_t{1} << 27);
  CHECK(DecodeLimits::Admitting(int64_t{1} << 40, 0).max_vertex_frames == kMaxStreamVertexFrames);
  CHECK(DecodeLimits::Admitting(int64_t{1} << 26, 0).Validate().ok());
}

TEST_CASE("decode limits: Decode refuses a stream above the limit before its coder runs", "[pipeline]") {
  const Animation a = testing::MakeTestAnimation(12, 16);  // V x F = 192, T = 14
  for (const char* name : {"none", "lift"}) {
    INFO("coder " << name);
    auto coder = CoderRegistry::Builtin().Create(name);
    REQUIRE(coder.ok());
    auto enc = Encode(a, **coder);
    REQUIRE(enc.ok());
    DecodeInputs inputs;
    inputs.limits.max_vertex_frames = 192;
    CHECK(Decode(enc->bytes, "s.famc", CoderRegistry::Builtin(), inputs).ok());
    inputs.limits.max_vertex_frames = 191;
    auto refused = Decode(enc->bytes, "s.famc", CoderRegistry::Builtin(), inputs);
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.status().code() == StatusCode::kInvalidArgument);
    CHECK_THAT(refused.status().message(), Catch::StartsWith("s.famc: header declares V x F = 16 x 12 = 192"));
    inputs.limits.max_vertex_frames = 0;
    auto invalid = Decode(enc->bytes, "s.famc", CoderRegistry::Builtin(), inputs);
    REQUIRE_FALSE(invalid.ok());
    CHECK_THAT(invalid.status().message(), Catch::Contains("max_vertex_frames = 0"));
  }
}

}  // namespace famc
