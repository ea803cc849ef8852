#include "codec/rate/gg_model.h"

#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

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

TEST_CASE("gg model: the shape estimate recovers GG, Laplacian and Gaussian data", "[rate]") {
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

TEST_CASE("gg model: tables follow the exact curves and their limits", "[rate]") {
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

TEST_CASE("gg model: lazily built tables give the built ones' values", "[rate]") {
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

TEST_CASE("gg model: tables from cells refuse what Build could not have made", "[rate]") {
  const GgQuantizerTables::Cells built = Tables().cells();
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
