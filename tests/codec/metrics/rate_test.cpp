#include "codec/metrics/rate.h"

#include <cmath>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

using namespace famc;

TEST_CASE("rate: 1 bpvf at 25 fps in FAMC kbps on Chicken and Cow", "[metrics]") {
  // V·F bits = V·F/8 bytes, all residual.
  StreamBytes chicken;
  chicken[RateCategory::kResidual] = 3030 * 400 / 8;
  auto r = ComputeRate(chicken, 3030, 400);
  REQUIRE(r.ok());
  CHECK(r->bpvf == Approx(1.0).epsilon(1e-15));
  CHECK(r->kbps == Approx(73.97).margin(0.005));  // 3030·25/1024 = 73.9746
  CHECK(r->kbps_1000 == Approx(75.75).epsilon(1e-15));

  StreamBytes cow;
  cow[RateCategory::kResidual] = 2904 * 204 / 8;
  r = ComputeRate(cow, 2904, 204);
  REQUIRE(r.ok());
  CHECK(r->bpvf == Approx(1.0).epsilon(1e-15));
  CHECK(r->kbps == Approx(70.90).margin(0.005));  // 2904·25/1024 = 70.8984
}

TEST_CASE("rate: figures with and without frame 0 by hand", "[metrics]") {
  StreamBytes b;
  b[RateCategory::kHeader] = 10;
  b[RateCategory::kFrame0] = 100;
  b[RateCategory::kAffine] = 12;
  b[RateCategory::kResidual] = 18;
  CHECK(b.total() == 140);
  auto r = ComputeRate(b, 10, 4);  // V = 10, F = 4, fps 25
  REQUIRE(r.ok());
  CHECK(r->bytes == 140);
  CHECK(r->bytes_frame0 == 100);
  CHECK(r->bytes_by_chunk[static_cast<int>(RateCategory::kAffine)] == 12);
  CHECK(r->fps == 25.0);
  // Without frame 0: 40 bytes = 320 bits.
  CHECK(r->bpvf == 8.0);       // 320 / 40
  CHECK(r->kbps == 1.953125);  // 320·25 / (1024·4)
  CHECK(r->kbps_1000 == 2.0);  // 320·25 / (1000·4)
  // With frame 0: 140 bytes = 1120 bits.
  CHECK(r->bpvf_with_frame0 == 28.0);       // 1120 / 40
  CHECK(r->kbps_with_frame0 == 6.8359375);  // 1120·25 / 4096
  CHECK(r->kbps_1000_with_frame0 == 7.0);   // 1120·25 / 4000

  RateOptions o;
  o.fps = 10;
  r = ComputeRate(b, 10, 4, o);
  REQUIRE(r.ok());
  CHECK(r->kbps_1000 == 0.8);  // 320·10 / 4000
  CHECK(r->bpvf == 8.0);       // bpvf does not depend on fps
  CHECK(r->fps == 10.0);
}

TEST_CASE("rate: category names are the results-JSON keys", "[metrics]") {
  CHECK(std::string(RateCategoryName(RateCategory::kHeader)) == "header");
  CHECK(std::string(RateCategoryName(RateCategory::kFrame0)) == "frame0");
  CHECK(std::string(RateCategoryName(RateCategory::kGlobalMotion)) == "global_motion");
  CHECK(std::string(RateCategoryName(RateCategory::kPartition)) == "partition");
  CHECK(std::string(RateCategoryName(RateCategory::kAffine)) == "affine");
  CHECK(std::string(RateCategoryName(RateCategory::kWeights)) == "weights");
  CHECK(std::string(RateCategoryName(RateCategory::kResidual)) == "residual");
  CHECK(std::string(RateCategoryName(static_cast<RateCategory>(99))) == "unknown");
}

TEST_CASE("rate: bad counts, fps and overflowing totals are errors", "[metrics]") {
  StreamBytes b;
  b[RateCategory::kResidual] = 100;
  auto r = ComputeRate(b, 0, 10);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("V = 0") != std::string::npos);
  r = ComputeRate(b, 10, -1);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("F = -1") != std::string::npos);
  for (double fps : {0.0, -25.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    RateOptions o;
    o.fps = fps;
    CHECK_FALSE(o.Validate().ok());
    r = ComputeRate(b, 10, 10, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.status().message().find("fps") != std::string::npos);
  }
  b[RateCategory::kHeader] = std::numeric_limits<uint64_t>::max();
  r = ComputeRate(b, 10, 10);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("overflows") != std::string::npos);
}
