#include "codec/metrics/distortion.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/io/animation_io.h"
#include "famc_test_paths.h"
#include "tests/codec/metrics/metrics_test_util.h"

using namespace famc;

namespace {

// Two vertices, two frames; every figure below is worked out by hand.
//   original f0: v0 (0,0,0) v1 (3,4,0)   f1: v0 (2,0,0) v1 (5,4,0)
//   decoded  f0: v0 (0,0,1) v1 (3,4,0)   f1: v0 (2,0,0) v1 (5,4,2)
// Squared errors: frame 0: 1, frame 1: 4 (total 5). diag0 = 5.
// Frame centroids (1.5,2,0), (3.5,2,0): every vertex is 2.5 away -> denom² = 4·6.25 = 25.
// Vertex means (1,0,0), (4,4,0): every vertex is 1 away -> denom² = 4.
void MakeTiny(Animation* original, Animation* decoded) {
  *original = Animation(2, 2);
  original->vertex(0, 1) = Eigen::Vector3d(3, 4, 0);
  original->vertex(1, 0) = Eigen::Vector3d(2, 0, 0);
  original->vertex(1, 1) = Eigen::Vector3d(5, 4, 0);
  *decoded = *original;
  decoded->vertex(0, 0) = Eigen::Vector3d(0, 0, 1);
  decoded->vertex(1, 1) = Eigen::Vector3d(5, 4, 2);
}

// The unit square (two triangles) in frame f, translated in its plane by
// (0.1·f, 0, 0).
Animation UnitSquare(int frames) {
  Animation a(frames, 4);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d shift(0.1 * f, 0, 0);
    a.vertex(f, 0) = Eigen::Vector3d(0, 0, 0) + shift;
    a.vertex(f, 1) = Eigen::Vector3d(1, 0, 0) + shift;
    a.vertex(f, 2) = Eigen::Vector3d(1, 1, 0) + shift;
    a.vertex(f, 3) = Eigen::Vector3d(0, 1, 0) + shift;
  }
  TriangleMatrix t(2, 3);
  t << 0, 1, 2, 0, 2, 3;
  a.set_triangles(t);
  return a;
}

}  // namespace

TEST_CASE("distortion: every vertex figure of a tiny animation by hand", "[metrics]") {
  Animation a, b;
  MakeTiny(&a, &b);
  DistortionOptions o;
  o.surface = false;
  auto d = ComputeDistortion(a, b, o);
  REQUIRE(d.ok());
  CHECK(d->diag0 == Approx(5.0).epsilon(1e-15));
  CHECK(d->kg_denominator == Approx(5.0).epsilon(1e-15));
  CHECK(d->kg_vertex_mean_denominator == Approx(2.0).epsilon(1e-15));
  CHECK(d->kg == Approx(100 * std::sqrt(5.0) / 5).epsilon(1e-14));
  CHECK(d->kg_vertex_mean == Approx(100 * std::sqrt(5.0) / 2).epsilon(1e-14));
  CHECK(d->rmse == Approx(std::sqrt(5.0 / 4)).epsilon(1e-15));
  CHECK(d->rmse_rel == Approx(std::sqrt(5.0 / 4) / 5).epsilon(1e-15));
  REQUIRE(d->per_frame_rmse.size() == 2);
  CHECK(d->per_frame_rmse[0] == Approx(std::sqrt(0.5)).epsilon(1e-15));
  CHECK(d->per_frame_rmse[1] == Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(d->da_vertex == Approx((std::sqrt(0.5) + std::sqrt(2.0)) / 2 / 5).epsilon(1e-15));
  CHECK(d->max_err == 2.0);
  CHECK(std::isnan(d->da_surface));
  CHECK(d->per_frame_surface_rms.empty());
}

TEST_CASE("distortion: unit square moved along its normal gives the offset", "[metrics]") {
  const Animation a = UnitSquare(3);
  Animation b = a;
  const double h[3] = {0.01, 0.02, 0.03};
  for (int f = 0; f < 3; ++f)
    for (int v = 0; v < 4; ++v) b.vertex(f, v).z() += h[f];
  DistortionOptions o;
  o.surface_step_fraction = 0.02;
  auto d = ComputeDistortion(a, b, o);
  REQUIRE(d.ok());
  REQUIRE(d->per_frame_surface_rms.size() == 3);
  for (int f = 0; f < 3; ++f) {
    CHECK(d->per_frame_surface_rms[f] == Approx(h[f]).epsilon(1e-12));
    CHECK(d->per_frame_rmse[f] == Approx(h[f]).epsilon(1e-12));
  }
  CHECK(d->diag0 == Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(d->da_surface * d->diag0 == Approx(0.02).epsilon(1e-12));
  CHECK(d->da_surface == Approx(d->da_vertex).epsilon(1e-12));
  CHECK(d->max_err == Approx(0.03).epsilon(1e-15));

  // The figure is the same with the meshes swapped (equal diag0 here).
  auto swapped = ComputeDistortion(b, a, o);
  REQUIRE(swapped.ok());
  CHECK(swapped->da_surface == Approx(d->da_surface).epsilon(1e-12));
}

TEST_CASE("distortion: identical animations give zero everywhere", "[metrics]") {
  const Animation a = famc::testing::WavyGrid(8, 6, 4, 0.01, 9);
  DistortionOptions o;
  o.surface_step_fraction = 0.02;
  auto d = ComputeDistortion(a, a, o);
  REQUIRE(d.ok());
  CHECK(d->kg == 0.0);
  CHECK(d->kg_vertex_mean == 0.0);
  CHECK(d->kg_denominator > 0);
  CHECK(d->rmse == 0.0);
  CHECK(d->rmse_rel == 0.0);
  CHECK(d->da_vertex == 0.0);
  // Samples are rebuilt from the corners with rounding, so they lie within
  // an ulp of the other (identical) surface, not exactly on it.
  CHECK(d->da_surface < 1e-15);
  CHECK(d->max_err == 0.0);
  for (double e : d->per_frame_rmse) CHECK(e == 0.0);
}

TEST_CASE("distortion: da_surface matches brute force per frame", "[metrics]") {
  const Animation a = famc::testing::WavyGrid(9, 8, 3, 0.01, 4);
  const Animation b = famc::testing::AddNoise(a, 0.01, 8);
  DistortionOptions o;
  o.surface_step_fraction = 0.05;
  auto d = ComputeDistortion(a, b, o);
  REQUIRE(d.ok());
  const double step = o.surface_step_fraction * a.Diagonal0();
  double mean = 0;
  for (int f = 0; f < a.num_frames(); ++f) {
    const double oracle = famc::testing::OracleSymmetricRms(a.frame(f), a.triangles(), b.frame(f), b.triangles(), step);
    CHECK(d->per_frame_surface_rms[f] == Approx(oracle).epsilon(1e-12));
    mean += oracle / a.num_frames();
  }
  CHECK(d->da_surface == Approx(mean / d->diag0).epsilon(1e-12));
  // Noise on the vertices moves the surface by less than the vertices move.
  CHECK(d->da_surface > 0);
  CHECK(d->da_surface < d->da_vertex);
}

TEST_CASE("distortion: results do not depend on the thread count", "[metrics]") {
  const Animation a = famc::testing::WavyGrid(10, 9, 8, 0.01, 21);
  const Animation b = famc::testing::AddNoise(a, 0.005, 22);
  DistortionOptions o;
  o.surface_step_fraction = 0.05;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = ComputeDistortion(a, b, o);
  omp_set_num_threads(3);
  auto three = ComputeDistortion(a, b, o);
  omp_set_num_threads(saved);
  REQUIRE(one.ok());
  REQUIRE(three.ok());
  // Bit-identical, not just close.
  CHECK(one->kg == three->kg);
  CHECK(one->kg_vertex_mean == three->kg_vertex_mean);
  CHECK(one->rmse == three->rmse);
  CHECK(one->da_vertex == three->da_vertex);
  CHECK(one->da_surface == three->da_surface);
  CHECK(one->per_frame_surface_rms == three->per_frame_surface_rms);
}

TEST_CASE("distortion: mismatched counts are errors naming both counts", "[metrics]") {
  const Animation a(3, 5), b(4, 5), c(3, 6);
  DistortionOptions o;
  o.surface = false;
  auto d = ComputeDistortion(a, b, o);
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().code() == StatusCode::kInvalidArgument);
  CHECK(d.status().message().find("original has 3 frames x 5 vertices") != std::string::npos);
  CHECK(d.status().message().find("decoded has 4 frames x 5 vertices") != std::string::npos);
  d = ComputeDistortion(a, c, o);
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().message().find("decoded has 3 frames x 6 vertices") != std::string::npos);
}

TEST_CASE("distortion: NaN in decoded is an error naming the frame", "[metrics]") {
  Animation a, b;
  MakeTiny(&a, &b);
  b.vertex(1, 0).y() = std::numeric_limits<double>::quiet_NaN();
  DistortionOptions o;
  o.surface = false;
  auto d = ComputeDistortion(a, b, o);
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().message().find("decoded") != std::string::npos);
  CHECK(d.status().message().find("frame 1") != std::string::npos);
  CHECK(d.status().message().find("vertex 0") != std::string::npos);
}

TEST_CASE("distortion: surface without triangles, bad options, flat frame 0", "[metrics]") {
  Animation a, b;
  MakeTiny(&a, &b);
  auto d = ComputeDistortion(a, b);  // surface on by default, no triangles
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().message().find("triangles") != std::string::npos);

  DistortionOptions o;
  for (double bad : {0.0, 5e-5, 1.5, std::nan("")}) {
    o.surface_step_fraction = bad;
    CHECK_FALSE(o.Validate().ok());
    d = ComputeDistortion(a, b, o);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("surface_step_fraction") != std::string::npos);
  }

  const Animation flat(2, 3);  // all vertices at the origin
  o = DistortionOptions{};
  o.surface = false;
  d = ComputeDistortion(flat, flat, o);
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().message().find("diagonal") != std::string::npos);
}

TEST_CASE("distortion: KG denominators on Chicken", "[metrics]") {
  // Real data: Chicken walks across the scene, so the vertex-mean denominator
  // is 6.2x the frame-centroid one (DESIGN.md §7: 730.1 vs 4556.8).
  const std::string path = std::string(FAMC_DATA_DIR) + "/chicken";
  if (!std::filesystem::is_directory(path)) {
    FAIL("missing data folder " << path << " (run scripts/fetch-data.sh)");
  }
  auto anim = ReadAnimation(path);
  if (!anim.ok()) FAIL("cannot read " << path << ": " << anim.status().ToString());
  REQUIRE(anim->num_frames() == 400);
  REQUIRE(anim->num_vertices() == 3030);
  DistortionOptions o;
  o.surface = false;  // the surface figure is far too slow under ASan; see metrics_bench
  auto d = ComputeDistortion(*anim, *anim, o);
  REQUIRE(d.ok());
  CHECK(d->kg_denominator == Approx(730.1).margin(0.1));
  CHECK(d->kg_vertex_mean_denominator == Approx(4556.8).margin(0.1));
  CHECK(d->kg == 0.0);
  CHECK(d->diag0 > 0);
}
