#include "codec/rate/bit_allocation.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

namespace famc {
namespace {

const GgQuantizerTables& Tables() {
  static const GgQuantizerTables t = GgQuantizerTables::Build({0.75, 0.4}).value();
  return t;
}

std::vector<SubbandModel> Mixed() {
  // Weights and models like a lifting transform's: few, heavy coarse
  // coefficients, many light fine ones.
  std::vector<SubbandModel> s;
  const double weights[] = {20.0, 7.5, 3.7, 1.9, 0.98, 0.67};
  const double sigmas[] = {5.0, 1.0, 0.6, 0.4, 0.2, 0.1};
  const double shapes[] = {1.8, 1.2, 1.0, 0.8, 0.7, 0.6};
  for (int i = 0; i < 6; ++i) s.push_back({int64_t{64} << i, weights[i], {shapes[i], sigmas[i]}});
  return s;
}

TEST_CASE("bit allocation: equal weights and equal models give equal steps", "[rate]") {
  std::vector<SubbandModel> s(6, SubbandModel{1000, 1.3, {0.9, 2.5}});
  for (double bits_per_coefficient : {0.1, 0.7, 2.0, 5.0}) {
    INFO("target " << bits_per_coefficient << " bits per coefficient");
    auto a = AllocateBits(s, bits_per_coefficient * 6000, Tables());
    REQUIRE(a.ok());
    REQUIRE(a->steps[0] > 0);
    for (double step : a->steps) CHECK(step == Approx(a->steps[0]).epsilon(1e-12));
    CHECK(a->model_bits <= bits_per_coefficient * 6000);
    CHECK(a->model_bits >= 0.99 * bits_per_coefficient * 6000);
  }
  // A heavier weight asks for a finer step, everything else equal.
  s[2].weight = 4 * s[0].weight;
  auto a = AllocateBits(s, 6000, Tables());
  REQUIRE(a.ok());
  CHECK(a->steps[2] < 0.8 * a->steps[0]);
}

TEST_CASE("bit allocation: higher lambda gives larger steps and lower model rate", "[rate]") {
  const std::vector<SubbandModel> s = Mixed();
  double last_bits = 1e300, last_distortion = -1;
  std::vector<double> last_steps(s.size(), 0.0);
  int changes = 0;
  for (double lambda = 1e-6; lambda < 1e4; lambda *= 1.5) {
    INFO("lambda " << lambda);
    const Allocation a = AllocateForLambda(s, lambda, Tables());
    CHECK(a.model_bits <= last_bits * (1 + 1e-9));
    CHECK(a.model_distortion >= last_distortion * (1 - 1e-9));
    for (size_t i = 0; i < s.size(); ++i) {
      // Skipped (0) is the infinite step.
      const double step = a.steps[i] > 0 ? a.steps[i] : 1e300;
      const double last = last_steps[i] > 0 ? last_steps[i] : 1e300;
      if (lambda > 1e-6) CHECK(step >= last * (1 - 1e-6));
      if (step != last) ++changes;
    }
    last_bits = a.model_bits, last_distortion = a.model_distortion, last_steps = a.steps;
  }
  CHECK(changes > 50);      // the sweep moved the steps
  CHECK(last_bits == 0.0);  // and ended with everything skipped
}

TEST_CASE("bit allocation: the model rate meets the target, finest steps cap it", "[rate]") {
  const std::vector<SubbandModel> s = Mixed();
  int64_t n = 0;
  for (const SubbandModel& m : s) n += m.count;
  for (double per : {0.02, 0.3, 1.0, 3.0}) {
    const double target = per * static_cast<double>(n);
    for (bool common : {false, true}) {
      INFO(per << " bits per coefficient, common step " << common);
      auto a = common ? AllocateCommonStep(s, target, Tables()) : AllocateBits(s, target, Tables());
      REQUIRE(a.ok());
      CHECK(a->model_bits <= target);
      CHECK(a->model_bits >= 0.995 * target);
      CHECK_FALSE(a->finest);
    }
  }
  // The common step is common, and at equal model rate the allocation has
  // the lower model distortion.
  auto c = AllocateCommonStep(s, 0.5 * static_cast<double>(n), Tables());
  auto o = AllocateBits(s, 0.5 * static_cast<double>(n), Tables());
  REQUIRE((c.ok() && o.ok()));
  for (double step : c->steps) CHECK(step == Approx(c->steps[0]).epsilon(1e-12));
  CHECK(o->model_distortion < 0.9 * c->model_distortion);
  // Far above near-lossless: the finest steps, 2^kMinLog2Step·σ.
  auto capped = AllocateBits(s, 1e3 * static_cast<double>(n), Tables());
  REQUIRE(capped.ok());
  CHECK(capped->finest);
  for (size_t i = 0; i < s.size(); ++i)
    CHECK(capped->steps[i] == Approx(std::exp2(kMinLog2Step) * s[i].model.sigma).epsilon(1e-9));
  // Zero target: everything skipped.
  auto none = AllocateBits(s, 0.0, Tables());
  REQUIRE(none.ok());
  for (double step : none->steps) CHECK(step == 0.0);
  CHECK_FALSE(AllocateBits(s, -1.0, Tables()).ok());
  CHECK_FALSE(AllocateBits(s, NAN, Tables()).ok());
  std::vector<SubbandModel> bad = s;
  bad[1].weight = 0;
  CHECK(AllocateBits(bad, 100, Tables()).status().code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace famc
