#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/residual/bit_allocation.h"
#include "codec/residual/lift_opt_encoder.h"
#include "codec/residual/lifting_transform.h"

namespace famc {
namespace {

const GgQuantizerTables& Tables() {
  static const GgQuantizerTables t = GgQuantizerTables::Build({0.75, 0.4}).value();
  return t;
}

// Unit-variance GG samples: |x| = Y^(1/α)/η with Y ~ Gamma(1/α, 1).
std::vector<double> GgSamples(double alpha, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::gamma_distribution<double> gamma(1.0 / alpha, 1.0);
  std::bernoulli_distribution sign(0.5);
  const double eta = std::sqrt(std::tgamma(3.0 / alpha) / std::tgamma(1.0 / alpha));
  std::vector<double> x(static_cast<size_t>(count));
  for (double& v : x) v = (sign(rng) ? -1.0 : 1.0) * std::pow(gamma(rng), 1.0 / alpha) / eta;
  return x;
}

std::vector<SubbandModel> Mixed() {
  // Weights and models like a lifting transform's: few, heavy coarse
  // coefficients, many light fine ones.
  std::vector<SubbandModel> s;
  const double weights[] = {20.0, 7.5, 3.7, 1.9, 0.98, 0.67};
  const double sigmas[] = {5.0, 1.0, 0.6, 0.4, 0.2, 0.1};
  const double shapes[] = {1.8, 1.2, 1.0, 0.8, 0.7, 0.6};
  for (int i = 0; i < 6; ++i)
    s.push_back({int64_t{64} << i, weights[i], {shapes[i], sigmas[i]}});
  return s;
}

TEST_CASE("bit allocation: equal weights and equal models give equal steps", "[residual]") {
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

TEST_CASE("bit allocation: the weights of a long signal match DESIGN.md 5.1 in the interior", "[residual]") {
  const int n = 1024;  // long enough: H4 has 64 coefficients, its middle is far from both borders
  auto e = ComputeLiftingEnergies(n);
  REQUIRE(e.ok());
  const std::vector<LiftingSubband> bands = LiftingSubbands(n);
  const double expected[] = {0.6733, 0.9760, 1.8781, 3.7449};  // H1..H4
  for (int j = 1; j <= 4; ++j) {
    const LiftingSubband& b = bands[bands.size() - static_cast<size_t>(j)];  // H1 is last
    REQUIRE(b.level == j);
    const double interior = e->per_coefficient[static_cast<size_t>(b.offset + b.length / 2)];
    INFO("H" << j);
    CHECK(std::abs(interior - expected[j - 1]) < 1e-3);
  }
}

TEST_CASE("bit allocation: higher lambda gives larger steps and lower model rate", "[residual]") {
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
  CHECK(changes > 50);       // the sweep moved the steps
  CHECK(last_bits == 0.0);   // and ended with everything skipped
}

TEST_CASE("bit allocation: the model rate meets the target, finest steps cap it", "[residual]") {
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

TEST_CASE("bit allocation: the shape estimate recovers GG, Laplacian and Gaussian data", "[residual]") {
  for (double alpha : {0.5, 0.8, 1.0, 1.5, 2.0}) {
    INFO("alpha " << alpha);
    SubbandMoments m;
    for (double x : GgSamples(alpha, 200000, static_cast<uint64_t>(alpha * 1000))) m.Add(3.0 * x);
    const GgModel g = FitGgModel(m);
    CHECK(std::abs(g.shape - alpha) < 0.05 * alpha);
    CHECK(g.sigma == Approx(3.0).epsilon(0.03));
  }
  CHECK(GgAbsMomentRatio(1.0) == Approx(std::sqrt(0.5)).epsilon(1e-12));
  CHECK(GgAbsMomentRatio(2.0) == Approx(std::sqrt(2.0 / M_PI)).epsilon(1e-12));
  CHECK(EstimateGgShape(0.01) == kGgMinShape);
  CHECK(EstimateGgShape(0.86) == kGgMaxShape);
  const GgModel zero = FitGgModel(SubbandMoments{});
  CHECK(zero.sigma == 0.0);
}

TEST_CASE("bit allocation: tables follow the exact curves and their limits", "[residual]") {
  // Plain rounding of a Gaussian at a fine step: D = u²/12, R = h - log2 u
  // with h = log2(2πe)/2 (high-rate theory).
  const NormalisedRd fine = ExactGgQuantizerRd(2.0, 0.05, {0.5, 0.5});
  CHECK(fine.distortion == Approx(0.05 * 0.05 / 12).epsilon(0.01));
  CHECK(fine.rate == Approx(0.5 * std::log2(2 * M_PI * M_E) - std::log2(0.05)).epsilon(0.001));
  // Coarse: everything in the zero bin.
  const NormalisedRd coarse = ExactGgQuantizerRd(1.0, 40.0, {0.75, 0.4});
  CHECK(coarse.distortion == Approx(1.0).epsilon(1e-9));
  CHECK(coarse.rate < 1e-9);
  // Interpolated against exact, between grid points of both α and u.
  for (double alpha : {0.45, 0.77, 1.23, 2.61})
    for (double u : {0.013, 0.11, 0.9, 3.3, 17.0}) {
      INFO("alpha " << alpha << " u " << u);
      const NormalisedRd e = ExactGgQuantizerRd(alpha, u, {0.75, 0.4});
      const NormalisedRd t = Tables().Evaluate(alpha, u);
      CHECK(t.distortion == Approx(e.distortion).epsilon(0.02));
      CHECK(std::abs(t.rate - e.rate) < 0.01 + 0.01 * e.rate);
    }
  // Monotone in u: coarser steps, fewer bits, more distortion.
  double last_rate = 1e300, last_d = 0;
  for (double l = kMinLog2Step; l <= kMaxTableLog2Step + 1; l += 0.1) {
    const NormalisedRd rd = Tables().Evaluate(0.9, std::exp2(l));
    CHECK(rd.rate <= last_rate + 1e-12);
    CHECK(rd.distortion >= last_d - 1e-12);
    last_rate = rd.rate, last_d = rd.distortion;
  }
  CHECK_FALSE(GgQuantizerTables::Build({0.2, 0.5}).ok());
}

TEST_CASE("bit allocation: lazily built tables give the built ones' values", "[residual]") {
  // BuildLazy computes a shape row on first use; its values must be Build's
  // exactly (lift-opt's bytes depend on them), from two threads as well.
  const GgQuantizerTables lazy = GgQuantizerTables::BuildLazy({0.75, 0.4}).value();
  const GgQuantizerTables copy = lazy;  // copies share the rows
  const double shapes[] = {0.2, 0.45, 0.77, 2.61, 5.0};
  const double steps[] = {1e-4, 0.013, 0.11, 0.9, 3.3, 17.0, 100.0};
  std::vector<NormalisedRd> from_thread(std::size(shapes) * std::size(steps));
  std::thread other([&] {
    size_t i = 0;
    for (double alpha : shapes)
      for (double u : steps) from_thread[i++] = copy.Evaluate(alpha, u);
  });
  for (double alpha : shapes)
    for (double u : steps) {
      INFO("alpha " << alpha << " u " << u);
      const NormalisedRd l = lazy.Evaluate(alpha, u), b = Tables().Evaluate(alpha, u);
      CHECK(l.distortion == b.distortion);
      CHECK(l.rate == b.rate);
    }
  other.join();
  size_t i = 0;
  for (double alpha : shapes)
    for (double u : steps) {
      const NormalisedRd b = Tables().Evaluate(alpha, u);
      CHECK(from_thread[i].distortion == b.distortion);
      CHECK(from_thread[i].rate == b.rate);
      ++i;
    }
  CHECK_FALSE(GgQuantizerTables::BuildLazy({0.2, 0.5}).ok());
}

TEST_CASE("bit allocation: the tables generated by the build are Build's cells bit for bit", "[residual]") {
  // lift-opt reads tables computed at build time (gg_tables_gen); its bytes
  // depend on every cell being the one Build computes in the process.
  const GgQuantizerTables::Cells built = Tables().cells();
  const GgQuantizerTables::Cells generated = LiftOptGgTables().cells();
  CHECK(LiftOptGgTables().shape().dead_zone == 0.75);
  CHECK(LiftOptGgTables().shape().reconstruction == 0.4);
  REQUIRE(generated.log_distortion.size() == built.log_distortion.size());
  REQUIRE(generated.rate.size() == built.rate.size());
  size_t differing = 0;
  for (size_t i = 0; i < built.rate.size(); ++i)
    differing += generated.log_distortion[i] != built.log_distortion[i] || generated.rate[i] != built.rate[i];
  CHECK(differing == 0);
  const NormalisedRd g = LiftOptGgTables().Evaluate(0.63, 0.37), b = Tables().Evaluate(0.63, 0.37);
  CHECK(g.distortion == b.distortion);
  CHECK(g.rate == b.rate);

  // FromCells refuses what Build could not have made.
  const DeadZoneShape shape{0.75, 0.4};
  CHECK(GgQuantizerTables::FromCells(shape, built.log_distortion, built.rate).ok());
  std::vector<double> short_rate(built.rate.begin(), built.rate.end() - 1);
  const auto cut = GgQuantizerTables::FromCells(shape, built.log_distortion, short_rate);
  REQUIRE_FALSE(cut.ok());
  CHECK(cut.status().message().find("shapes x") != std::string::npos);
  std::vector<double> bad = built.rate;
  bad[17] = std::nan("");
  const auto nan = GgQuantizerTables::FromCells(shape, built.log_distortion, bad);
  REQUIRE_FALSE(nan.ok());
  CHECK(nan.status().message().find("cell 17") != std::string::npos);
  CHECK_FALSE(GgQuantizerTables::FromCells({0.2, 0.5}, built.log_distortion, built.rate).ok());
}

}  // namespace
}  // namespace famc
