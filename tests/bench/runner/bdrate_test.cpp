#include "bench/runner/bdrate.h"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

// DESIGN.md §8 golden curves (x265 presets, kbps and PSNR dB).
const std::vector<RdPoint> kAnchor = {{9487.76, 40.037}, {4593.60, 38.615}, {2486.44, 36.845}, {1358.24, 34.851}};
const std::vector<RdPoint> kTest = {{9787.80, 40.121}, {4469.00, 38.651}, {2451.52, 36.970}, {1356.24, 34.987}};

constexpr BdMethod kAllMethods[] = {BdMethod::kPchip, BdMethod::kCubic, BdMethod::kAkima};

BdResult MustCompute(std::span<const RdPoint> a, std::span<const RdPoint> t, ValueKind kind, BdMethod m,
                     const BdOptions& o = {}) {
  auto r = ComputeBdRate(a, t, kind, m, o);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  return *r;
}

std::string ErrorOf(std::span<const RdPoint> a, std::span<const RdPoint> t, ValueKind kind, BdMethod m,
                    const BdOptions& o = {}) {
  auto r = ComputeBdRate(a, t, kind, m, o);
  REQUIRE_FALSE(r.ok());
  return r.status().message();
}

}  // namespace

TEST_CASE("bdrate: golden values of DESIGN.md section 8", "[runner]") {
  // Tolerance 1e-3 percentage points / 1e-3 dB, as the design asks; the
  // goldens are printed to 4 decimals.
  const BdResult p = MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kPchip);
  CHECK(p.bd_rate_percent == Approx(-4.4175).margin(1e-3));
  CHECK(p.bd_quality == Approx(0.1197).margin(1e-3));
  CHECK(MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kCubic).bd_rate_percent ==
        Approx(-4.4205).margin(1e-3));
  CHECK(MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kAkima).bd_rate_percent ==
        Approx(-4.4252).margin(1e-3));
  // Q ranges [34.987, 40.037] within the union [34.851, 40.121].
  CHECK(p.overlap_fraction == Approx((40.037 - 34.987) / (40.121 - 34.851)).epsilon(1e-12));
  CHECK(p.warnings.empty());
}

TEST_CASE("bdrate: point order does not matter", "[runner]") {
  std::vector<RdPoint> shuffled = {kAnchor[2], kAnchor[0], kAnchor[3], kAnchor[1]};
  for (BdMethod m : kAllMethods) {
    CHECK(MustCompute(shuffled, kTest, ValueKind::kQuality, m).bd_rate_percent ==
          Approx(MustCompute(kAnchor, kTest, ValueKind::kQuality, m).bd_rate_percent).epsilon(1e-13));
  }
}

TEST_CASE("bdrate: identical curves give zero for every method", "[runner]") {
  for (BdMethod m : kAllMethods) {
    const BdResult r = MustCompute(kAnchor, kAnchor, ValueKind::kQuality, m);
    CHECK(r.bd_rate_percent == 0.0);
    CHECK(r.bd_quality == 0.0);
    CHECK(r.overlap_fraction == 1.0);
    CHECK(r.rate_overlap_fraction == 1.0);
  }
}

TEST_CASE("bdrate: test rates scaled by 0.9 give -10 percent for every method", "[runner]") {
  std::vector<RdPoint> scaled = kAnchor;
  for (RdPoint& p : scaled) p.rate *= 0.9;
  for (BdMethod m : kAllMethods) {
    const BdResult r = MustCompute(kAnchor, scaled, ValueKind::kQuality, m);
    CHECK(r.bd_rate_percent == Approx(-10.0).margin(1e-9));
    CHECK(r.bd_quality > 0);  // same quality for fewer bits: better
    // And the other way round: the anchor needs 1/0.9 of the test's rate.
    CHECK(MustCompute(scaled, kAnchor, ValueKind::kQuality, m).bd_rate_percent ==
          Approx(100.0 / 0.9 - 100.0).margin(1e-9));
  }
}

TEST_CASE("bdrate: an error metric equals its -10 log10 quality curve and is affine invariant", "[runner]") {
  // RMSE-like errors: err = 10^(-PSNR/10), so -10 log10(err) is the PSNR.
  auto as_error = [](std::vector<RdPoint> c, double a, double b) {
    for (RdPoint& p : c) p.value = std::pow(10.0, -(p.value - a) / b);
    return c;
  };
  const auto anchor_err = as_error(kAnchor, 0, 10), test_err = as_error(kTest, 0, 10);
  // err' = 10^(-(PSNR - 3)/20): Q' = -10 log10(err') = PSNR/2 - 1.5, an affine map.
  const auto anchor_err2 = as_error(kAnchor, 3, 20), test_err2 = as_error(kTest, 3, 20);
  // Quality Q'' = 7 - 20 log10(err) for the same errors: another affine map of Q.
  auto as_quality = [](std::vector<RdPoint> c) {
    for (RdPoint& p : c) p.value = 7.0 - 20.0 * std::log10(p.value);
    return c;
  };
  for (BdMethod m : kAllMethods) {
    const BdResult q = MustCompute(kAnchor, kTest, ValueKind::kQuality, m);
    const BdResult e = MustCompute(anchor_err, test_err, ValueKind::kError, m);
    CHECK(e.bd_rate_percent == Approx(q.bd_rate_percent).epsilon(1e-9));
    CHECK(e.bd_quality == Approx(q.bd_quality).epsilon(1e-9));  // in dB of -10 log10(err)
    const BdResult e2 = MustCompute(anchor_err2, test_err2, ValueKind::kError, m);
    CHECK(e2.bd_rate_percent == Approx(q.bd_rate_percent).epsilon(1e-9));
    CHECK(e2.bd_quality == Approx(q.bd_quality / 2).epsilon(1e-9));  // Q' = Q/2 - 1.5
    const BdResult q2 = MustCompute(as_quality(anchor_err), as_quality(test_err), ValueKind::kQuality, m);
    CHECK(q2.bd_rate_percent == Approx(q.bd_rate_percent).epsilon(1e-9));
    CHECK(q2.bd_quality == Approx(2 * q.bd_quality).epsilon(1e-9));
  }
  // Plain negation of the error is not such a map and changes the answer.
  std::vector<RdPoint> neg_a = anchor_err, neg_t = test_err;
  for (RdPoint& p : neg_a) p.value = -p.value;
  for (RdPoint& p : neg_t) p.value = -p.value;
  const BdResult neg = MustCompute(neg_a, neg_t, ValueKind::kQuality, BdMethod::kPchip);
  CHECK(std::abs(neg.bd_rate_percent - (-4.4175)) > 0.01);
}

TEST_CASE("bdrate: refuses too few points per method", "[runner]") {
  const std::vector<RdPoint> three(kAnchor.begin(), kAnchor.begin() + 3);
  const std::string msg = ErrorOf(three, kTest, ValueKind::kQuality, BdMethod::kCubic, {.anchor_name = "a.csv"});
  CHECK_THAT(msg, Catch::Contains("a.csv") && Catch::Contains("3 RD points") && Catch::Contains("at least 4"));
  CHECK(ComputeBdRate(three, kTest, ValueKind::kQuality, BdMethod::kPchip).ok());
  const std::vector<RdPoint> one(kAnchor.begin(), kAnchor.begin() + 1);
  CHECK_THAT(ErrorOf(kAnchor, one, ValueKind::kQuality, BdMethod::kAkima),
             Catch::Contains("test") && Catch::Contains("at least 2"));
  CHECK(MinPointsFor(BdMethod::kCubic) == 4);
  CHECK(MinPointsFor(BdMethod::kPchip) == 2);
}

TEST_CASE("bdrate: refuses non-monotone and duplicate points, naming the point", "[runner]") {
  const BdOptions names{.anchor_name = "anchor.csv", .test_name = "test.csv"};
  // Point of line 4 has a higher rate than line 5 but a lower PSNR.
  std::vector<RdPoint> bad = {{9487.76, 40.037, 2}, {4593.60, 38.615, 3}, {2486.44, 34.0, 4}, {1358.24, 34.851, 5}};
  for (BdMethod m : kAllMethods) {
    const std::string msg = ErrorOf(bad, kTest, ValueKind::kQuality, m, names);
    CHECK_THAT(msg, Catch::Contains("non-monotone") && Catch::Contains("anchor.csv line 4") &&
                        Catch::Contains("rate 2486.44") && Catch::Contains("value 34"));
  }
  // For an error metric the error must fall as the rate rises.
  const std::vector<RdPoint> good_err = {{100, 0.6}, {200, 0.5}, {300, 0.3}};
  std::vector<RdPoint> err = {{100, 0.5, 2}, {200, 0.4, 3}, {300, 0.45, 4}};
  CHECK_THAT(ErrorOf(good_err, err, ValueKind::kError, BdMethod::kPchip, names),
             Catch::Contains("test.csv line 4") && Catch::Contains("error must decrease"));
  std::vector<RdPoint> dup = {{100, 30, 2}, {200, 31, 3}, {100, 30, 4}};
  CHECK_THAT(ErrorOf(dup, kTest, ValueKind::kQuality, BdMethod::kPchip, names),
             Catch::Contains("duplicate") && Catch::Contains("line 4") && Catch::Contains("line 2"));
  std::vector<RdPoint> same_rate = {{100, 30}, {200, 31}, {200, 32}};
  CHECK_THAT(ErrorOf(same_rate, kTest, ValueKind::kQuality, BdMethod::kPchip),
             Catch::Contains("same rate") && Catch::Contains("anchor point #2"));
  std::vector<RdPoint> zero_err = {{100, 0.5}, {200, 0.0}};
  CHECK_THAT(ErrorOf(good_err, zero_err, ValueKind::kError, BdMethod::kPchip), Catch::Contains("must be > 0"));
  std::vector<RdPoint> nan_rate = {{NAN, 30}, {200, 31}};
  CHECK_THAT(ErrorOf(nan_rate, kTest, ValueKind::kQuality, BdMethod::kPchip), Catch::Contains("finite"));
}

TEST_CASE("bdrate: overlap fraction and its warning below 75 percent", "[runner]") {
  // Test curve covers only the upper part of the anchor's PSNR range.
  const std::vector<RdPoint> high = {{5000, 38.0}, {7000, 39.0}, {9000, 40.0}, {12000, 41.0}};
  const BdResult r = MustCompute(kAnchor, high, ValueKind::kQuality, BdMethod::kPchip);
  const double expected = (40.037 - 38.0) / (41.0 - 34.851);
  CHECK(r.overlap_fraction == Approx(expected).epsilon(1e-12));
  REQUIRE(expected < 0.75);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("quality ranges overlap by only 33.1 %") != std::string::npos;
  CHECK(warned);
  // The golden pair overlaps by 95.8 %: no warning; a threshold of 0.99 adds one.
  CHECK(MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kPchip).warnings.empty());
  CHECK_FALSE(MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kPchip, {.warn_overlap_below = 0.99})
                  .warnings.empty());
  // Disjoint quality ranges: BD-rate undefined.
  const std::vector<RdPoint> far = {{100, 50}, {200, 51}};
  CHECK_THAT(ErrorOf(kAnchor, far, ValueKind::kQuality, BdMethod::kPchip), Catch::Contains("do not overlap"));
  // Disjoint rate ranges with overlapping qualities: BD-rate is defined,
  // BD-quality is NaN and says why.
  std::vector<RdPoint> cheap = kAnchor;
  for (RdPoint& p : cheap) p.rate /= 100;
  const BdResult c = MustCompute(kAnchor, cheap, ValueKind::kQuality, BdMethod::kPchip);
  CHECK(c.bd_rate_percent == Approx(-99.0).margin(1e-9));
  CHECK(std::isnan(c.bd_quality));
  CHECK(c.rate_overlap_fraction == 0.0);
  REQUIRE_FALSE(c.warnings.empty());
  CHECK_THAT(c.warnings.back(), Catch::Contains("BD-quality undefined"));
  CHECK_FALSE(BdOptions{.warn_overlap_below = 1.5}.Validate().ok());
}

TEST_CASE("bdrate: cubic fit that is not monotone on the overlap is flagged", "[runner]") {
  // A kinked curve: the cubic through these overshoots between points.
  const std::vector<RdPoint> kinked = {{100, 30.0}, {110, 36.0}, {120, 36.2}, {1000, 36.4}};
  const BdResult c = MustCompute(kinked, kinked, ValueKind::kQuality, BdMethod::kCubic);
  bool flagged = false;
  for (const auto& w : c.warnings) flagged |= w.find("not monotone") != std::string::npos;
  CHECK(flagged);
  const BdResult p = MustCompute(kinked, kinked, ValueKind::kQuality, BdMethod::kPchip);
  CHECK(p.warnings.empty());
}

TEST_CASE("bdrate: method names round trip and unknown names are refused", "[runner]") {
  for (BdMethod m : kAllMethods) {
    auto parsed = ParseBdMethod(BdMethodName(m));
    REQUIRE(parsed.ok());
    CHECK(*parsed == m);
  }
  auto bad = ParseBdMethod("spline");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.status().message(), Catch::Contains("spline") && Catch::Contains("pchip"));
}

TEST_CASE("bdrate: per-sequence average never pools points", "[runner]") {
  std::vector<RdPoint> scaled = kAnchor;
  for (RdPoint& p : scaled) p.rate *= 0.8;
  std::vector<SequenceBdResult> seqs;
  seqs.push_back({"chicken", MustCompute(kAnchor, kTest, ValueKind::kQuality, BdMethod::kPchip)});
  seqs.push_back({"cow", MustCompute(kAnchor, scaled, ValueKind::kQuality, BdMethod::kPchip)});
  auto avg = AverageBdRates(seqs);
  REQUIRE(avg.ok());
  CHECK(avg->sequences == 2);
  CHECK(avg->bd_rate_percent == Approx((seqs[0].result.bd_rate_percent - 20.0) / 2).epsilon(1e-12));
  CHECK(avg->bd_quality == Approx((seqs[0].result.bd_quality + seqs[1].result.bd_quality) / 2).epsilon(1e-12));
  seqs.push_back({"cow", seqs[1].result});
  auto twice = AverageBdRates(seqs);
  REQUIRE_FALSE(twice.ok());
  CHECK_THAT(twice.status().message(), Catch::Contains("cow") && Catch::Contains("twice"));
  CHECK_FALSE(AverageBdRates({}).ok());
  // A sequence's warnings come through with its name.
  BdResult warned = seqs[0].result;
  warned.warnings = {"quality ranges overlap by only 50 %"};
  const std::vector<SequenceBdResult> one = {{"dance", warned}};
  auto w = AverageBdRates(one);
  REQUIRE(w.ok());
  REQUIRE(w->warnings.size() == 1);
  CHECK(w->warnings[0] == "dance: quality ranges overlap by only 50 %");
}
