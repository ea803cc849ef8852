#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "codec/io/obj_sequence.h"
#include "codec/mesh/adjacency.h"
#include "codec/rate/gg_model.h"
#include "codec/residual/lift_opt_decoder.h"
#include "codec/residual/lift_opt_encoder.h"
#include "famc_test_paths.h"
#include "tests/codec/residual/corrupt_payload_for_test.h"

namespace famc {
namespace {

// N x 3V smooth trajectories plus noise, like prediction residuals
// (deterministic).
SignalBlock SmoothPlusNoise(int n, int v, uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  SignalBlock r(n, 3 * v);
  for (int t = 0; t < n; ++t)
    for (int c = 0; c < 3 * v; ++c)
      r(t, c) = 0.02 * std::sin(0.07 * t * (1 + c % 5) + 0.3 * c) + 0.002 * g(rng) * (1 + c % 3);
  return r;
}

// The first `frames` frames of a data sequence, each vertex minus its
// temporal mean: a residual proxy with real motion statistics.
SignalBlock RealResidualProxy(const std::string& name, int frames) {
  const std::string folder = std::string(FAMC_DATA_DIR) + "/" + name;
  auto files = ListObjSequence(folder);
  if (!files.ok()) FAIL("cannot list " << folder << " (run scripts/fetch-data.sh): " << files.status().message());
  REQUIRE(files->size() >= static_cast<size_t>(frames));
  files->resize(static_cast<size_t>(frames));
  auto anim = ReadObjFrames(*files, name);
  if (!anim.ok()) FAIL("cannot read " << folder << ": " << anim.status().message());
  SignalBlock r = anim->positions();
  r.rowwise() -= r.colwise().mean();
  return r;
}

// Resumes a preview's search (its hint) and checks that the payload meets
// the budget.
ResidualEncoding ResumePreview(const SignalBlock& r, LiftOptParams p, const LiftOptReport& preview,
                               LiftOptReport* report) {
  p.preview = false;
  p.hint = preview.hint;
  auto resumed = EncodeLiftOptResidual(r, p, report);
  REQUIRE(resumed.ok());
  const double budget = static_cast<double>(p.budget_bytes);
  CHECK(std::abs(static_cast<double>(resumed->bytes.size()) - budget) <= 0.02 * budget);
  return *std::move(resumed);
}

struct Point {
  double bytes = 0;
  double error = 0;  // squared error of the reconstruction
};

Point Encode(const SignalBlock& r, int64_t budget, bool allocate) {
  LiftOptParams p;
  p.budget_bytes = budget;
  p.allocate = allocate;
  auto enc = EncodeLiftOptResidual(r, p);
  REQUIRE(enc.ok());
  return {static_cast<double>(enc->bytes.size()), (enc->reconstruction - r).squaredNorm()};
}

// Checks the size of every budget (within 2 %) and that error falls as the
// budget grows. With common_from >= 0, also that the common step needs more
// bytes for the same error: the common step is run at budgets
// [common_from - 1, common_from + 1] and its error, interpolated (log-log)
// at the allocation's real bytes at budgets[common_from], is higher.
void CheckLadder(const SignalBlock& r, const std::vector<int64_t>& budgets, int common_from) {
  std::vector<Point> opt;
  for (int64_t b : budgets) {
    INFO("budget " << b);
    opt.push_back(Encode(r, b, true));
    CHECK(std::abs(opt.back().bytes - b) <= 0.02 * b);
    if (opt.size() > 1) CHECK(opt.back().error <= opt[opt.size() - 2].error);
  }
  if (common_from < 1) return;
  std::vector<Point> common;
  for (int i = common_from - 1; i <= common_from + 1; ++i) {
    common.push_back(Encode(r, budgets[static_cast<size_t>(i)], false));
    CHECK(std::abs(common.back().bytes - budgets[static_cast<size_t>(i)]) <= 0.02 * budgets[static_cast<size_t>(i)]);
  }
  const Point& o = opt[static_cast<size_t>(common_from)];
  // common[k], common[k+1] bracket o.bytes (sizes are within 2 % of budgets
  // that grow by more than 4 %).
  const size_t k = common[1].bytes < o.bytes ? 1 : 0;
  const double f = std::log(o.bytes / common[k].bytes) / std::log(common[k + 1].bytes / common[k].bytes);
  const double common_error =
      std::exp(std::log(common[k].error) + f * (std::log(common[k + 1].error) - std::log(common[k].error)));
  INFO("budget " << budgets[static_cast<size_t>(common_from)] << ": allocation error " << o.error << ", common step "
                 << common_error);
  CHECK(o.error < common_error);
}

TEST_CASE("lift-opt coder: decode equals the encoder reconstruction bit for bit", "[residual]") {
  for (int n : {1, 6, 7, 20, 99}) {
    const SignalBlock r = SmoothPlusNoise(n, 40);
    for (int64_t per_row : {8, 60, 600}) {
      INFO("n = " << n << ", budget " << per_row << " bytes per frame");
      LiftOptParams p;
      p.budget_bytes = std::max<int64_t>(LiftOptMinimumBytes(n) + 50, per_row * n);
      LiftOptReport report;
      auto enc = EncodeLiftOptResidual(r, p, &report);
      REQUIRE(enc.ok());
      CHECK(report.passes >= 1);
      CHECK(report.passes <= kLiftOptMaxPasses);
      auto dec = DecodeLiftOptResidual(enc->bytes, n, 120, "lift-opt");
      REQUIRE(dec.ok());
      CHECK(*dec == enc->reconstruction);  // exact, not approximate
      // (Not at the lowest budget: the model's w_i assume uncorrelated
      // errors, and on a 20-frame block dominated by its low band the
      // cheapest allocation can cost more than sending nothing.)
      if (per_row >= 60) CHECK((enc->reconstruction - r).norm() < r.norm());
    }
  }
}

TEST_CASE("lift-opt coder: consuming the residual gives the copying encode's stream", "[residual]") {
  // famc_encoder.cc hands over a residual it needs no more (transformed in
  // place); the copying overload must code exactly the same, errors included.
  const SignalBlock r = SmoothPlusNoise(99, 1000);
  LiftOptParams p;
  p.budget_bytes = 20000;
  LiftOptReport copied_report, consumed_report;
  auto copied = EncodeLiftOptResidual(r, p, &copied_report);
  SignalBlock handed = r;
  auto consumed = EncodeLiftOptResidual(std::move(handed), p, &consumed_report);
  REQUIRE((copied.ok() && consumed.ok()));
  CHECK(consumed->bytes == copied->bytes);
  CHECK(consumed->reconstruction == copied->reconstruction);
  CHECK(consumed_report.passes == copied_report.passes);
  SignalBlock bad = r;
  bad(7, 11) = std::nan("");
  const auto refused = EncodeLiftOptResidual(std::move(bad), p, nullptr);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.status().message().find("(7, 11)") != std::string::npos);
}

TEST_CASE("lift-opt coder: the stream does not depend on the thread count", "[residual]") {
#ifdef _OPENMP
  const SignalBlock r = SmoothPlusNoise(99, 300);
  LiftOptParams p;
  p.budget_bytes = 20000;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = EncodeLiftOptResidual(r, p);
  omp_set_num_threads(3);
  auto three = EncodeLiftOptResidual(r, p);
  omp_set_num_threads(threads);
  REQUIRE((one.ok() && three.ok()));
  CHECK(one->bytes == three->bytes);
  CHECK(one->reconstruction == three->reconstruction);
#else
  SUCCEED("built without OpenMP: one thread only");
#endif
}

TEST_CASE("lift-opt coder: payload within 2 % of the budget, error falls with the budget (synthetic)", "[residual]") {
  const SignalBlock r = SmoothPlusNoise(99, 1000);  // 99 x 3000
  CheckLadder(r, {3000, 8000, 20000, 50000, 120000}, 2);
}

// The common-step comparison runs on Cow: on this Chicken proxy (the
// walking chicken minus its mean trajectory, a smooth signal dominated by
// the low band, unlike a skinning residual) the allocation measured 4 %
// higher RMS error than the common step at 6 kB, within 1 % of it at 15 and
// 80 kB and 8-9 % lower at 35 and 180 kB; on Cow 11-16 % lower at every
// budget of the ladder below.
TEST_CASE("lift-opt coder: payload within 2 % of the budget on Chicken, error falls with the budget", "[residual]") {
  CheckLadder(RealResidualProxy("chicken", 100), {6000, 15000, 35000, 80000, 180000}, -1);
}

TEST_CASE("lift-opt coder: payload within 2 % of the budget on Cow, allocation beats a common step", "[residual]") {
  CheckLadder(RealResidualProxy("cow", 100), {6000, 15000, 35000, 80000, 180000}, 2);
}

// With the spatial prediction the probe (no mesh) lacks its gain: the
// calibration rows measure it before the first full pass (header comment),
// and a preview stops there. On the Chicken proxy with Chicken's own mesh:
// every payload within 2 % of its budget and decoded to the reconstruction,
// a resumed preview meets its budget too, and the calibrated scale is
// within 12 % of the one the full passes measure (measured +0.8, -4.5,
// -1.6, -9.7, -7.4 %: 100 frames hold one calibration window, on a smooth
// signal; on the whole sequences' skinning residuals -3.5 to +3 %, see
// lift_opt_encoder.h). Calibration rows coded without the spatial
// prediction would give about the vertex ratio, 8: 2-3x off.
TEST_CASE("lift-opt coder: with the spatial prediction the calibrated scale and a preview stand on Chicken",
          "[residual]") {
  const std::string folder = std::string(FAMC_DATA_DIR) + "/chicken";
  auto files = ListObjSequence(folder);
  if (!files.ok()) FAIL("cannot list " << folder << " (run scripts/fetch-data.sh): " << files.status().message());
  files->resize(100);
  auto anim = ReadObjFrames(*files, "chicken");
  REQUIRE(anim.ok());
  SignalBlock r = anim->positions();
  r.rowwise() -= r.colwise().mean();
  auto adjacency = BuildVertexAdjacency(anim->triangles(), anim->num_vertices());
  REQUIRE(adjacency.ok());
  for (int64_t budget : {6000, 15000, 35000, 80000, 180000}) {
    INFO("budget " << budget);
    LiftOptParams p;
    p.budget_bytes = budget;
    p.spatial = &*adjacency;
    LiftOptReport report;
    auto enc = EncodeLiftOptResidual(r, p, &report);
    REQUIRE(enc.ok());
    CHECK(std::abs(static_cast<double>(enc->bytes.size()) - budget) <= 0.02 * budget);
    REQUIRE(report.calibrated_scale > 0);
    INFO("calibrated scale " << report.calibrated_scale << ", measured " << report.hint.scale << ", passes "
                             << report.passes);
    CHECK(std::abs(report.calibrated_scale / report.hint.scale - 1) < 0.12);
    auto dec = DecodeLiftOptResidual(enc->bytes, 100, static_cast<int>(r.cols()), "lift-opt", &*adjacency);
    REQUIRE(dec.ok());
    CHECK(*dec == enc->reconstruction);

    p.preview = true;
    LiftOptReport preview_report;
    auto preview = EncodeLiftOptResidual(r, p, &preview_report);
    REQUIRE(preview.ok());
    CHECK_FALSE(preview_report.complete);
    CHECK(preview->bytes.empty());
    CHECK(preview_report.passes == 0);  // stopped before its first full pass
    CHECK(preview_report.hint.scale == preview_report.calibrated_scale);
    CHECK(preview->reconstruction.rows() == r.rows());
    LiftOptReport resumed_report;
    const ResidualEncoding resumed = ResumePreview(r, p, preview_report, &resumed_report);
    CHECK(resumed_report.calibrated_scale == 0);  // the hint's scale stands
    CHECK(resumed_report.passes >= 1);
    CHECK_FALSE(resumed.bytes.empty());
  }
}

TEST_CASE("lift-opt coder: budgets below the header, bad parameters and bad input are errors", "[residual]") {
  const SignalBlock r = SmoothPlusNoise(20, 4);
  const int64_t minimum = LiftOptMinimumBytes(20);
  LiftOptParams p;
  p.budget_bytes = minimum - 1;
  auto low = EncodeLiftOptResidual(r, p);
  REQUIRE_FALSE(low.ok());
  CHECK(low.status().code() == StatusCode::kInvalidArgument);
  CHECK(low.status().message() == "lift-opt residual: budget " + std::to_string(minimum - 1) + " bytes below the " +
                                      std::to_string(minimum) + " bytes its header needs");
  // At the minimum exactly: everything skipped, a zero reconstruction.
  p.budget_bytes = minimum;
  auto at = EncodeLiftOptResidual(r, p);
  REQUIRE(at.ok());
  CHECK(static_cast<int64_t>(at->bytes.size()) == minimum);
  CHECK(at->reconstruction.isZero(0.0));
  p.budget_bytes = 0;
  CHECK_FALSE(p.Validate().ok());
  p.budget_bytes = 1000;
  SignalBlock bad = r;
  bad(3, 5) = NAN;
  CHECK(EncodeLiftOptResidual(bad, p).status().code() == StatusCode::kInvalidArgument);
  CHECK_FALSE(EncodeLiftOptResidual(SignalBlock(5, 4), p).ok());
  // Far above near-lossless: capped, smaller than the budget, tiny error.
  p.budget_bytes = 10'000'000;
  LiftOptReport report;
  auto big = EncodeLiftOptResidual(r, p, &report);
  REQUIRE(big.ok());
  CHECK(report.capped);
  CHECK(big->bytes.size() < 1'000'000);
  CHECK((big->reconstruction - r).norm() < 1e-2 * r.norm());
}

// famc_encoder.cc picks its matched qAT from a preview's reconstruction
// and codes the probe qAT's residual, when it stands, by resuming the
// preview: both must stand for the plain encode.
TEST_CASE("lift-opt coder: a preview stands for the encode and resuming it gives the same payload", "[residual]") {
  const SignalBlock r = SmoothPlusNoise(99, 1000);  // a probe block of every 8th vertex
  int previews_stopped = 0;
  for (int64_t budget : {8000, 20000, 50000}) {
    INFO("budget " << budget);
    LiftOptParams p;
    p.budget_bytes = budget;
    LiftOptReport plain_report;
    auto plain = EncodeLiftOptResidual(r, p, &plain_report);
    REQUIRE(plain.ok());
    // Without a reconstruction: the same stream, no reconstruction, except
    // for a preview that stops, which returns the one it stands for.
    LiftOptParams bare = p;
    bare.reconstruction = false;
    auto bare_plain = EncodeLiftOptResidual(r, bare, nullptr);
    REQUIRE(bare_plain.ok());
    CHECK(bare_plain->bytes == plain->bytes);
    CHECK(bare_plain->reconstruction.size() == 0);
    p.preview = bare.preview = true;
    LiftOptReport preview_report;
    auto preview = EncodeLiftOptResidual(r, p, &preview_report);
    REQUIRE(preview.ok());
    auto bare_preview = EncodeLiftOptResidual(r, bare, nullptr);
    REQUIRE(bare_preview.ok());
    CHECK(bare_preview->bytes == preview->bytes);
    if (preview_report.complete) {
      // The first pass met the budget: the preview is the encode.
      CHECK(preview->bytes == plain->bytes);
      CHECK(preview->reconstruction == plain->reconstruction);
      CHECK(bare_preview->reconstruction.size() == 0);
      continue;
    }
    ++previews_stopped;
    CHECK(bare_preview->reconstruction == preview->reconstruction);
    CHECK(preview->bytes.empty());
    CHECK(preview_report.passes == 1);
    CHECK(preview_report.hint.scale > 0);
    CHECK(preview_report.hint.target_ratio > 0);
    LiftOptReport resumed_report;
    const ResidualEncoding resumed = ResumePreview(r, p, preview_report, &resumed_report);
    auto dec = DecodeLiftOptResidual(resumed.bytes, 99, 3000, "lift-opt");
    REQUIRE(dec.ok());
    CHECK(*dec == resumed.reconstruction);
    // The plain encode's second pass met the budget: the resumed search
    // codes that pass first, the preview's reconstruction is its.
    if (plain_report.passes == 2) {
      CHECK(resumed_report.passes == 1);
      CHECK(resumed.bytes == plain->bytes);
      CHECK(preview->reconstruction == plain->reconstruction);
    }
  }
  CHECK(previews_stopped > 0);  // the case famc_encoder.cc saves a pass on
  LiftOptParams bad;
  bad.budget_bytes = 1000;
  bad.hint.scale = -1;
  CHECK_FALSE(bad.Validate().ok());
  bad.hint.scale = 0;
  bad.hint.target_ratio = NAN;
  CHECK_FALSE(bad.Validate().ok());
}

// Budgets just under what the finest steps cost: every target above that
// cost gives the same (finest) allocation, and the search must still come
// down to the budget. (On a 1200 kbps Chicken target the search once
// stalled there and returned the capped payload, 52 % over; that case needs
// the whole sequence, so it is in the note, not here.)
TEST_CASE("lift-opt coder: a budget just under the near-lossless size is met, not overshot", "[residual]") {
  const SignalBlock r = SmoothPlusNoise(99, 1000);  // 1000 vertices: a probe block of every 8th
  LiftOptParams p;
  p.budget_bytes = 50'000'000;
  LiftOptReport report;
  auto cap = EncodeLiftOptResidual(r, p, &report);
  REQUIRE(cap.ok());
  REQUIRE(report.capped);
  const double capped = static_cast<double>(cap->bytes.size());
  for (double f : {0.6, 0.7, 0.8, 0.9, 0.95}) {
    p.budget_bytes = static_cast<int64_t>(f * capped);
    INFO("budget " << p.budget_bytes << " = " << f << " x the capped " << capped);
    auto enc = EncodeLiftOptResidual(r, p, &report);
    REQUIRE(enc.ok());
    CHECK(std::abs(static_cast<double>(enc->bytes.size()) - p.budget_bytes) <= 0.02 * p.budget_bytes);
  }
}

TEST_CASE("lift-opt coder: truncated, padded or altered payloads give errors, never crashes", "[residual]") {
  const SignalBlock r = SmoothPlusNoise(12, 4);
  LiftOptParams p;
  p.budget_bytes = 400;
  auto enc = EncodeLiftOptResidual(r, p);
  REQUIRE(enc.ok());
  const std::vector<uint8_t>& b = enc->bytes;
  testing::CheckCutAndFlippedPayloads(b, [](std::span<const uint8_t> bytes, const std::string& name) {
    return DecodeLiftOptResidual(bytes, 12, 12, name);
  });
  std::vector<uint8_t> padded = b;
  padded.push_back(0);
  CHECK(DecodeLiftOptResidual(padded, 12, 12, "pad").status().code() == StatusCode::kCorruptStream);
  // Steps: NaN, negative, infinite, too large.
  auto with_step = [&](float step) {
    std::vector<uint8_t> bad = b;
    std::memcpy(bad.data(), &step, 4);  // subband 0's step (little-endian host)
    return DecodeLiftOptResidual(bad, 12, 12, "step");
  };
  for (float step : {std::nanf(""), -1.0f, INFINITY, 1e38f}) {
    auto d = with_step(step);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
    CHECK(d.status().message().find("subband 0") != std::string::npos);
  }
}

TEST_CASE("lift-opt coder: the tables generated by the build are Build's cells bit for bit", "[residual]") {
  // lift-opt reads tables computed at build time (gg_tables_gen); its bytes
  // depend on every cell being the one Build computes in the process.
  const GgQuantizerTables built_tables = GgQuantizerTables::Build({0.75, 0.4}).value();
  const GgQuantizerTables::Cells built = built_tables.cells();
  const GgQuantizerTables::Cells generated = LiftOptGgTables().cells();
  CHECK(LiftOptGgTables().shape().dead_zone == 0.75);
  CHECK(LiftOptGgTables().shape().reconstruction == 0.4);
  REQUIRE(generated.log_distortion.size() == built.log_distortion.size());
  REQUIRE(generated.rate.size() == built.rate.size());
  size_t differing = 0;
  for (size_t i = 0; i < built.rate.size(); ++i)
    differing += generated.log_distortion[i] != built.log_distortion[i] || generated.rate[i] != built.rate[i];
  CHECK(differing == 0);
  const NormalisedRd g = LiftOptGgTables().Evaluate(0.63, 0.37), b = built_tables.Evaluate(0.63, 0.37);
  CHECK(g.distortion == b.distortion);
  CHECK(g.rate == b.rate);
}

}  // namespace
}  // namespace famc
