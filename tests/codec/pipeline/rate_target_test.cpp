// The rate-targeted FAMC coders (pca, lift-opt; issue 4 §1-§3) through the
// whole pipeline: the real stream, without frame 0, lands within 5 % of the
// target; more rate never gives more error; the target below the side
// information is a clear error; lift-opt's allocation beats one common step.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"
#include "tests/codec/pipeline/famc_test_util.h"

namespace famc {
namespace {

struct RatePoint {
  double kbps = 0;  // without frame 0, 25 fps
  double kg = 0;
  double rmse = 0;  // vertex RMSE / diag0 (da_vertex's companion)
};

RatePoint EncodeAt(const Animation& anim, const std::string& coder_name, const std::vector<CoderParamValue>& settings) {
  auto coder = CoderRegistry::Builtin().Create(coder_name, settings);
  REQUIRE(coder.ok());
  auto enc = Encode(anim, **coder);
  REQUIRE(enc.ok());
  // The decoder, from the bytes alone, gives the encoder's reconstruction.
  auto dec = Decode(enc->bytes, "mem.famc");
  REQUIRE(dec.ok());
  REQUIRE(dec->positions() == enc->reconstruction.positions());
  auto rate = ComputeRate(enc->stream_bytes, anim.num_vertices(), anim.num_frames(), RateOptions{});
  REQUIRE(rate.ok());
  DistortionOptions d_options;
  d_options.surface = false;
  auto d = ComputeDistortion(anim, *dec, d_options);
  REQUIRE(d.ok());
  return {rate->kbps, d->kg, d->rmse_rel};
}

// The ladder of issue 4 §2: five targets, each met within 5 %, error never
// rising with the rate.
void CheckLadder(const Animation& anim, const std::string& coder, const std::vector<double>& kbps) {
  double last_kg = 1e300;
  for (double target : kbps) {
    INFO(coder << " target_kbps=" << target);
    const RatePoint p = EncodeAt(anim, coder, {{"target_kbps", std::to_string(target)}});
    CHECK(std::abs(p.kbps - target) <= 0.05 * target);
    CHECK(p.kg <= last_kg);
    last_kg = p.kg;
  }
}

TEST_CASE("rate target: lift-opt meets five targets within 5 % on Chicken and Cow", "[pipeline][data]") {
  const Animation chicken = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 100);
  CheckLadder(chicken, "lift-opt", {130, 180, 250, 350, 500});
  const Animation cow = testing::ReadFirstFrames(FAMC_DATA_DIR "/cow", 100);
  CheckLadder(cow, "lift-opt", {150, 250, 400, 600, 900});
}

TEST_CASE("rate target: pca meets five targets within 5 % on Chicken and Cow", "[pipeline][data]") {
  const Animation chicken = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 100);
  CheckLadder(chicken, "pca", {130, 180, 250, 350, 500});
  const Animation cow = testing::ReadFirstFrames(FAMC_DATA_DIR "/cow", 100);
  CheckLadder(cow, "pca", {150, 250, 400, 600, 900});
}

TEST_CASE("rate target: bpvf targets are met as well", "[pipeline][data]") {
  const Animation cow = testing::ReadFirstFrames(FAMC_DATA_DIR "/cow", 60);
  for (const char* coder : {"pca", "lift-opt"}) {
    INFO(coder);
    auto c = CoderRegistry::Builtin().Create(coder, {{"target_bpvf", "4"}});
    REQUIRE(c.ok());
    auto enc = Encode(cow, **c);
    REQUIRE(enc.ok());
    auto rate = ComputeRate(enc->stream_bytes, cow.num_vertices(), cow.num_frames(), RateOptions{});
    REQUIRE(rate.ok());
    CHECK(std::abs(rate->bpvf - 4.0) <= 0.05 * 4.0);
  }
}

TEST_CASE("rate target: a target below the side information says so", "[pipeline][data]") {
  const Animation cow = testing::ReadFirstFrames(FAMC_DATA_DIR "/cow", 40);
  for (const char* coder : {"pca", "lift-opt"}) {
    INFO(coder);
    auto c = CoderRegistry::Builtin().Create(coder, {{"target_kbps", "1"}});
    REQUIRE(c.ok());
    auto enc = Encode(cow, **c);
    REQUIRE_FALSE(enc.ok());
    CHECK(enc.status().code() == StatusCode::kInvalidArgument);
    CHECK_THAT(enc.status().message(), Catch::Contains("side information") && Catch::Contains(coder));
  }
}

TEST_CASE("rate target: both targets set is refused naming them", "[pipeline]") {
  auto c = CoderRegistry::Builtin().Create("lift-opt", {{"target_kbps", "100"}, {"target_bpvf", "2"}});
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.status().message(), Catch::Contains("target_kbps") && Catch::Contains("target_bpvf"));
}

TEST_CASE("rate target: lift-opt's allocation beats one common step on real residuals", "[pipeline][data]") {
  const Animation chicken = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 100);
  for (double target : {150.0, 300.0}) {
    INFO("target_kbps=" << target);
    const std::string t = std::to_string(target);
    const RatePoint opt = EncodeAt(chicken, "lift-opt", {{"target_kbps", t}});
    const RatePoint flat = EncodeAt(chicken, "lift-opt", {{"target_kbps", t}, {"allocate", "0"}});
    // Same rate (both within 5 % of the target), lower error with allocation.
    CHECK(std::abs(opt.kbps - flat.kbps) <= 0.1 * target);
    CHECK(opt.rmse < flat.rmse);
  }
}

}  // namespace
}  // namespace famc
