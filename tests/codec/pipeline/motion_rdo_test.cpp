// motion=rdo (codec/pipeline/famc_shared.h MotionMode, docs/motion.md):
// recorded only when set, less error than the standard's rules at a target
// rate on real data, and an infeasible target named with what the smallest
// motion model costs. Closed loop, thread independence, corrupt payloads
// and golden streams of every coder with motion=rdo: the conformance suite
// (tests/conformance, its "<coder>-rdo" cases).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/ld/ld_coder.h"
#include "codec/mesh/adjacency.h"
#include "codec/metrics/distortion.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "codec/residual/dct_coder.h"
#include "codec/residual/lift_coder.h"
#include "famc_test_paths.h"
#include "tests/codec/pipeline/famc_test_util.h"

namespace famc {
namespace {

constexpr const char* kFamcCoders[] = {"dct", "lift", "ld", "pca", "lift-opt"};

std::unique_ptr<Coder> Make(const std::string& name, const std::vector<CoderParamValue>& settings) {
  auto coder = CoderRegistry::Builtin().Create(name, settings);
  INFO(coder.status().ToString());
  REQUIRE(coder.ok());
  return std::move(coder).value();
}

double Kg(const Animation& a, const Animation& b) { return testing::VertexDistortion(a, b).kg; }

TEST_CASE("motion: the default famc is left out of descriptors, rdo is recorded and round-trips", "[pipeline]") {
  for (const char* name : kFamcCoders) {
    INFO(name);
    const std::unique_ptr<Coder> famc = Make(name, {});
    CHECK(famc->Descriptor().find("motion") == std::string::npos);
    const std::unique_ptr<Coder> rdo = Make(name, {{"motion", "rdo"}});
    CHECK(rdo->Descriptor().ends_with(",qGlobal=16,motion=1"));
    auto again = CoderRegistry::Builtin().FromDescriptor(rdo->Descriptor());
    REQUIRE(again.ok());
    CHECK((*again)->Descriptor() == rdo->Descriptor());
    // famc spelled out is the default: the same descriptor as none given.
    CHECK(Make(name, {{"motion", "famc"}})->Descriptor() == famc->Descriptor());
  }
  auto bad = CoderRegistry::Builtin().Create("lift", {{"motion", "best"}});
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.status().message(), Catch::Contains("motion") && Catch::Contains("rdo"));
}

TEST_CASE("motion: QuantizerStep is the step the fixed-quantizer coders code with", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(2, 9, /*affine=*/true);
  auto adjacency = BuildVertexAdjacency(anim.triangles(), anim.num_vertices());
  REQUIRE(adjacency.ok());
  ResidualContext ctx;
  ctx.num_vertices = anim.num_vertices();
  ctx.num_frames = anim.num_frames();
  ctx.triangles = &anim.triangles();
  ctx.vertex_adjacency = &*adjacency;
  SignalBlock residual = anim.positions().bottomRows(anim.num_frames() - 1);
  for (Eigen::Index r = 0; r < residual.rows(); ++r) residual.row(r) -= anim.positions().row(0);
  std::vector<std::pair<std::string, std::unique_ptr<ResidualEncoder>>> coders;
  coders.emplace_back("dct", DctCoderSpec::MakeEncoder(DctOptions{}));
  coders.emplace_back("lift", LiftCoderSpec::MakeEncoder(LiftOptions{}));
  coders.emplace_back("ld", LdCoderSpec::MakeEncoder(LdOptions{}));
  for (const auto& [name, coder] : coders) {
    INFO(name);
    MotionCandidate candidate;
    candidate.residual = residual;
    FixedMotionCandidates motion(std::move(candidate));
    auto coded = coder->Encode(ctx, 12, motion);
    REQUIRE(coded.ok());
    CHECK(coded->encoding.step > 0);
    CHECK(coder->QuantizerStep(residual) == coded->encoding.step);
    CHECK_FALSE(coder->RateTargeted());
  }
}

TEST_CASE("motion: on Chicken rdo errs less than famc at the same target rate", "[pipeline][data]") {
  const Animation chicken = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 80);
  for (const char* name : {"pca", "lift-opt"}) {
    INFO(name);
    auto famc = Encode(chicken, *Make(name, {{"target_kbps", "80"}}));
    auto rdo = Encode(chicken, *Make(name, {{"target_kbps", "80"}, {"motion", "rdo"}}));
    REQUIRE(famc.ok());
    REQUIRE(rdo.ok());
    CHECK(Kg(chicken, rdo->reconstruction) < Kg(chicken, famc->reconstruction));
    // Both meet the target within the rate control's tolerance.
    CHECK(std::abs(static_cast<double>(rdo->bytes.size()) / static_cast<double>(famc->bytes.size()) - 1.0) < 0.05);
  }
}

TEST_CASE("motion: an infeasible target under rdo names the target and the smallest model's side information",
          "[pipeline][data]") {
  const Animation cow = testing::ReadFirstFrames(FAMC_DATA_DIR "/cow", 40);
  for (const char* name : {"pca", "lift-opt"}) {
    INFO(name);
    auto enc = Encode(cow, *Make(name, {{"target_kbps", "1"}, {"motion", "rdo"}}));
    REQUIRE_FALSE(enc.ok());
    CHECK(enc.status().code() == StatusCode::kInvalidArgument);
    const std::string& m = enc.status().message();
    CHECK_THAT(m, Catch::Contains("target 1.0") && Catch::Contains("side information") &&
                      Catch::Contains("motion=rdo") && Catch::Contains("qAT 4") && Catch::Contains("12 clusters"));
  }
}

}  // namespace
}  // namespace famc
