#include "codec/metrics/surface_distance.h"

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "codec/metrics/triangle_geometry.h"
#include "codec/metrics/triangle_index.h"
#include "famc_test_paths.h"
#include "tests/codec/metrics/metrics_test_util.h"

using namespace famc;
using famc::testing::OraclePointTriangleDistanceSquared;
using famc::testing::OracleSymmetricRms;
using famc::testing::WavyGrid;

TEST_CASE("surface_distance: point-triangle distance in every Voronoi region", "[metrics]") {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  CHECK(PointTriangleDistanceSquared({0.2, 0.2, 3}, a, b, c) == Approx(9.0));  // face
  CHECK(PointTriangleDistanceSquared({0.2, 0.2, 0}, a, b, c) == 0.0);          // on the face
  CHECK(PointTriangleDistanceSquared({0.5, -1, 0}, a, b, c) == Approx(1.0));   // edge ab
  CHECK(PointTriangleDistanceSquared({1, 1, 0}, a, b, c) == Approx(0.5));      // edge bc
  CHECK(PointTriangleDistanceSquared({-2, 0.5, 1}, a, b, c) == Approx(5.0));   // edge ca
  CHECK(PointTriangleDistanceSquared({-1, -1, 1}, a, b, c) == Approx(3.0));    // vertex a
  CHECK(PointTriangleDistanceSquared({2, -1, 0}, a, b, c) == Approx(2.0));     // vertex b
  CHECK(PointTriangleDistanceSquared({-1, 3, 0}, a, b, c) == Approx(5.0));     // vertex c
  // Degenerate triangles: a point and a segment.
  CHECK(PointTriangleDistanceSquared({1, 2, 2}, a, a, a) == Approx(9.0));
  CHECK(PointTriangleDistanceSquared({0.5, 0, 2}, a, b, Eigen::Vector3d(0.5, 0, 0)) == Approx(4.0));
  CHECK(PointTriangleDistanceSquared({3, 0, 0}, a, b, Eigen::Vector3d(0.5, 0, 0)) == Approx(4.0));
}

TEST_CASE("surface_distance: point-triangle distance matches the Gram-system oracle", "[metrics]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rv = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d a = rv(), b = rv(), c = (i % 10 == 0) ? a + 0.5 * (b - a) : rv();
    const Eigen::Vector3d p = 2 * rv();
    const double fast = PointTriangleDistanceSquared(p, a, b, c);
    const double slow = OraclePointTriangleDistanceSquared(p, a, b, c);
    REQUIRE(fast == Approx(slow).epsilon(1e-9).margin(1e-14));
  }
}

TEST_CASE("surface_distance: sampling rule counts, positions and centroid", "[metrics]") {
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> v;
  v << 0, 0, 0, 1, 0, 0, 0, 0.5, 0;  // longest edge sqrt(1.25) = 1.118
  const ConstVertexMap verts(v);
  TriangleMatrix t(1, 3);
  t << 0, 1, 2;
  // step >= longest edge: exactly the centroid.
  std::vector<Eigen::Vector3d> s;
  ForEachSurfaceSample(verts, t, 2.0, [&](const Eigen::Vector3d& p, int tri) {
    CHECK(tri == 0);
    s.push_back(p);
  });
  REQUIRE(s.size() == 1);
  CHECK((s[0] - Eigen::Vector3d(1.0 / 3, 0.5 / 3, 0)).norm() < 1e-15);
  // step 0.3 -> n = ceil(1.118 / 0.3) = 4 -> 16 samples, all inside, mean = centroid.
  s.clear();
  ForEachSurfaceSample(verts, t, 0.3, [&](const Eigen::Vector3d& p, int) { s.push_back(p); });
  REQUIRE(s.size() == 16);
  CHECK(CountSurfaceSamples(verts, t, 0.3) == 16.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : s) {
    CHECK(p.x() > 0);
    CHECK(p.y() > 0);
    CHECK(p.x() + 2 * p.y() < 1);  // strictly inside the hypotenuse
    mean += p / 16.0;
  }
  CHECK((mean - Eigen::Vector3d(1.0 / 3, 0.5 / 3, 0)).norm() < 1e-14);
  // Distinct points (no duplicates on the sub-triangle grid).
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j) CHECK((s[i] - s[j]).norm() > 0.05);
}

TEST_CASE("surface_distance: BVH query equals brute force over all triangles", "[metrics]") {
  const Animation mesh = WavyGrid(17, 13, 1, 0.02, 11);
  const auto verts = mesh.frame(0);
  const TriangleMatrix& tris = mesh.triangles();
  const TriangleBvh bvh(verts, tris);
  REQUIRE(bvh.num_triangles() == tris.rows());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  std::uniform_int_distribution<int> pick(-1, static_cast<int>(tris.rows()) - 1);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.3 * u(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (int t = 0; t < tris.rows(); ++t) {
      brute = std::min(
          brute, PointTriangleDistanceSquared(p, verts.row(tris(t, 0)).transpose(), verts.row(tris(t, 1)).transpose(),
                                              verts.row(tris(t, 2)).transpose()));
    }
    const TriangleBvh::Nearest n = bvh.Query(p, pick(rng));  // any hint: same answer
    REQUIRE(n.distance_squared == Approx(brute).epsilon(1e-12).margin(1e-300));
    REQUIRE(n.triangle >= 0);
    const double at_reported = PointTriangleDistanceSquared(p, verts.row(tris(n.triangle, 0)).transpose(),
                                                            verts.row(tris(n.triangle, 1)).transpose(),
                                                            verts.row(tris(n.triangle, 2)).transpose());
    REQUIRE(at_reported == n.distance_squared);
  }
  // An empty mesh answers +inf.
  const TriangleBvh empty(verts, TriangleMatrix(0, 3));
  CHECK(std::isinf(empty.Query(Eigen::Vector3d::Zero()).distance_squared));
}

TEST_CASE("surface_distance: symmetric RMS equals brute force and is symmetric", "[metrics]") {
  // Different topologies (9x7 against 12x10 grids) so nothing relies on the
  // shared-topology seed, then a shared topology with noise.
  const Animation a = WavyGrid(9, 7, 1, 0.01, 1);
  const Animation b = WavyGrid(12, 10, 1, 0.03, 2);
  const double step = 0.04;
  auto ab = ComputeSurfaceDistance(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step);
  auto ba = ComputeSurfaceDistance(b.frame(0), b.triangles(), a.frame(0), a.triangles(), step);
  REQUIRE(ab.ok());
  REQUIRE(ba.ok());
  const double oracle = OracleSymmetricRms(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step);
  CHECK(ab->rms > 0.005);
  CHECK(ab->rms == Approx(oracle).epsilon(1e-12));
  CHECK(ab->rms == ba->rms);
  CHECK(ab->a_to_b.num_samples == ba->b_to_a.num_samples);
  CHECK(ab->a_to_b.num_samples == static_cast<int64_t>(CountSurfaceSamples(a.frame(0), a.triangles(), step)));
  CHECK(ab->a_to_b.max >= std::sqrt(ab->a_to_b.sum_squared / ab->a_to_b.num_samples));

  const Animation c = famc::testing::AddNoise(a, 0.02, 5);
  auto ac = ComputeSurfaceDistance(a.frame(0), a.triangles(), c.frame(0), c.triangles(), step);
  REQUIRE(ac.ok());
  CHECK(ac->rms ==
        Approx(OracleSymmetricRms(a.frame(0), a.triangles(), c.frame(0), c.triangles(), step)).epsilon(1e-12));
}

TEST_CASE("surface_distance: bad step or missing triangles are errors", "[metrics]") {
  const Animation a = WavyGrid(4, 4, 1, 0, 1);
  auto r = ComputeSurfaceDistance(a.frame(0), a.triangles(), a.frame(0), a.triangles(), 0.0);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("step") != std::string::npos);
  r = ComputeSurfaceDistance(a.frame(0), a.triangles(), a.frame(0), TriangleMatrix(0, 3), 0.1);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("mesh B has no triangles") != std::string::npos);
  r = ComputeSurfaceDistance(a.frame(0), a.triangles(), a.frame(0), a.triangles(), 1e-6);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().message().find("limit") != std::string::npos);
}

TEST_CASE("surface_distance: shared-topology path is exact across a fold", "[metrics]") {
  // Two sheets 0.002 apart in one mesh (a fold: the sheets are far apart in
  // the connectivity but close in space), decoded with noise larger than the
  // gap, so many nearest points lie on the other sheet, not on a neighbour.
  const Animation sheet = WavyGrid(7, 6, 1, 0.0, 3);
  const int v = sheet.num_vertices(), t = sheet.num_triangles();
  Animation a(1, 2 * v);
  for (int i = 0; i < v; ++i) {
    a.vertex(0, i) = sheet.vertex(0, i);
    a.vertex(0, v + i) = sheet.vertex(0, i) + Eigen::Vector3d(0, 0, 0.002);
  }
  TriangleMatrix tris(2 * t, 3);
  tris.topRows(t) = sheet.triangles();
  tris.bottomRows(t) = sheet.triangles().array() + v;
  a.set_triangles(tris);
  const Animation b = famc::testing::AddNoise(a, 0.006, 17);
  const double step = 0.05;
  auto d = ComputeSurfaceDistance(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step);
  REQUIRE(d.ok());
  int64_t n = 0;
  const double oracle_ab =
      famc::testing::OracleOneSidedSumSquared(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step, &n);
  CHECK(n == d->a_to_b.num_samples);
  CHECK(d->a_to_b.sum_squared == Approx(oracle_ab).epsilon(1e-12));
  CHECK(d->rms ==
        Approx(OracleSymmetricRms(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step)).epsilon(1e-12));
  // The general (per-sample BVH query) path gives the same sum.
  const TriangleBvh bvh_b(b.frame(0), b.triangles());
  const OneSidedSurfaceDistance general =
      SampledDistanceToSurface(a.frame(0), a.triangles(), b.frame(0), bvh_b, step, false);
  CHECK(general.sum_squared == Approx(oracle_ab).epsilon(1e-12));
}

TEST_CASE("surface_distance: large triangles (split into 4 regions) equal brute force", "[metrics]") {
  // 4x4 grid, edges 0.33..0.47 at step 0.02: n = 17..24 per triangle, so the
  // shared-topology path splits every triangle into its 4 corner/centre regions.
  const Animation a = WavyGrid(4, 4, 1, 0.02, 31);
  const Animation b = famc::testing::AddNoise(a, 0.03, 32);
  const double step = 0.02;
  auto d = ComputeSurfaceDistance(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step);
  REQUIRE(d.ok());
  CHECK(d->a_to_b.num_samples > 18 * 17 * 17);
  CHECK(d->rms ==
        Approx(OracleSymmetricRms(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step)).epsilon(1e-12));
}

TEST_CASE("surface_distance: grid box query equals brute force and the BVH", "[metrics]") {
  const Animation mesh = WavyGrid(15, 11, 1, 0.05, 21);
  const auto verts = mesh.frame(0);
  const TriangleMatrix& tris = mesh.triangles();
  const TriangleGrid grid(verts, tris);
  const TriangleBvh bvh(verts, tris);
  REQUIRE(grid.num_triangles() == tris.rows());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.3, 1.3), r(0, 0.2);
  int nonempty = 0;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d lo(u(rng), u(rng), 0.2 * u(rng)), hi = lo;
    hi += Eigen::Vector3d(r(rng), r(rng), r(rng)) * (i % 3 == 0 ? 0.0 : 1.0);  // points too
    const double radius = (i % 5 == 0) ? 0.0 : r(rng);
    std::vector<int32_t> brute;
    for (int t = 0; t < tris.rows(); ++t) {
      if (bvh.BoxDistanceSquaredToTriangleBox(t, lo, hi) <= radius * radius) brute.push_back(t);
    }
    std::vector<int32_t> from_grid, from_bvh;
    grid.CollectNearBox(lo, hi, radius, &from_grid);
    bvh.CollectNearBox(lo, hi, radius, &from_bvh);
    std::sort(from_grid.begin(), from_grid.end());
    std::sort(from_bvh.begin(), from_bvh.end());
    REQUIRE(std::adjacent_find(from_grid.begin(), from_grid.end()) == from_grid.end());  // once each
    REQUIRE(from_grid == brute);
    REQUIRE(from_bvh == brute);
    nonempty += !brute.empty();
  }
  CHECK(nonempty > 500);
  // An empty mesh finds nothing.
  const TriangleGrid empty(verts, TriangleMatrix(0, 3));
  std::vector<int32_t> none;
  empty.CollectNearBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1.0, &none);
  CHECK(none.empty());
}

TEST_CASE("surface_distance: shared-topology one-sided sums equal brute force", "[metrics]") {
  // Large noise relative to the triangles (many candidates per triangle),
  // both directions, through the public one-sided entry point.
  const Animation a = WavyGrid(6, 6, 1, 0.04, 41);
  const Animation b = famc::testing::AddNoise(a, 0.05, 42);
  const double step = 0.07;
  for (int dir = 0; dir < 2; ++dir) {
    const Animation& from = dir == 0 ? a : b;
    const Animation& to = dir == 0 ? b : a;
    const TriangleBvh bvh_to(to.frame(0), to.triangles());
    const OneSidedSurfaceDistance d =
        SampledDistanceToSurface(from.frame(0), from.triangles(), to.frame(0), bvh_to, step, true);
    int64_t n = 0;
    const double oracle =
        famc::testing::OracleOneSidedSumSquared(from.frame(0), from.triangles(), to.frame(0), to.triangles(), step, &n);
    CHECK(d.num_samples == n);
    CHECK(d.sum_squared > 0);
    CHECK(d.sum_squared == Approx(oracle).epsilon(1e-12));
  }
}

TEST_CASE("surface_distance: shared topology with zero-area triangles equals brute force", "[metrics]") {
  // Collapse some vertices onto others so that triangles become segments or
  // points, in one frame only and in both (the search treats such triangles
  // as their edges, seen from either side).
  const Animation a0 = WavyGrid(5, 5, 1, 0.01, 51);
  Animation a = a0;
  Animation b = famc::testing::AddNoise(a0, 0.03, 52);
  for (int v : {6, 12}) a.vertex(0, v) = a.vertex(0, v + 1);
  for (int v : {7, 18}) b.vertex(0, v) = b.vertex(0, v - 5);
  const double step = 0.1;
  const Animation* others[] = {&a0, &b};
  for (const Animation* other : others) {
    auto d = ComputeSurfaceDistance(a.frame(0), a.triangles(), other->frame(0), a.triangles(), step);
    REQUIRE(d.ok());
    int64_t n = 0;
    const double ab =
        famc::testing::OracleOneSidedSumSquared(a.frame(0), a.triangles(), other->frame(0), a.triangles(), step, &n);
    CHECK(d->a_to_b.num_samples == n);
    CHECK(d->a_to_b.sum_squared == Approx(ab).epsilon(1e-12));
    CHECK(d->rms ==
          Approx(OracleSymmetricRms(a.frame(0), a.triangles(), other->frame(0), a.triangles(), step)).epsilon(1e-12));
  }
}

TEST_CASE("surface_distance: shared-topology result does not depend on the triangle order", "[metrics]") {
  // The search reorders the triangles internally (spatial order) and adds
  // the per-triangle sums in input order: a permuted triangle list gives the
  // same sums up to rounding, and the same list gives bit-identical sums.
  const Animation a = WavyGrid(9, 8, 1, 0.02, 61);
  const Animation b = famc::testing::AddNoise(a, 0.015, 62);
  const double step = 0.03;
  TriangleMatrix reversed = a.triangles().colwise().reverse();
  auto d1 = ComputeSurfaceDistance(a.frame(0), a.triangles(), b.frame(0), a.triangles(), step);
  auto d2 = ComputeSurfaceDistance(a.frame(0), reversed, b.frame(0), reversed, step);
  auto d3 = ComputeSurfaceDistance(a.frame(0), a.triangles(), b.frame(0), a.triangles(), step);
  REQUIRE(d1.ok());
  REQUIRE(d2.ok());
  REQUIRE(d3.ok());
  CHECK(d1->a_to_b.num_samples == d2->a_to_b.num_samples);
  CHECK(d1->rms == Approx(d2->rms).epsilon(1e-13));
  CHECK(d1->a_to_b.max == Approx(d2->a_to_b.max).epsilon(1e-13));
  CHECK(d1->rms == d3->rms);
  CHECK(d1->a_to_b.sum_squared == d3->a_to_b.sum_squared);
}

TEST_CASE("surface_distance: per-frame distances are bit-identical with 1 and 2 threads", "[metrics]") {
  // Frames are independent and each is computed in one fixed order, so the
  // thread count (and which thread gets which frame) cannot change a bit.
  const Animation a = WavyGrid(7, 6, 4, 0.01, 71);
  const Animation b = famc::testing::AddNoise(a, 0.01, 72);
  const double step = 0.06;
  auto run = [&](int threads) {
    std::vector<double> rms(a.num_frames(), -1.0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int f = 0; f < a.num_frames(); ++f) {
      auto d = ComputeSurfaceDistance(a.frame(f), a.triangles(), b.frame(f), b.triangles(), step);
      if (d.ok()) rms[f] = d->rms;
    }
    return rms;
  };
  const std::vector<double> one = run(1), two = run(2);
  for (int f = 0; f < a.num_frames(); ++f) {
    CHECK(one[f] > 0);
    CHECK(one[f] == two[f]);
  }
  CHECK(one[0] ==
        Approx(OracleSymmetricRms(a.frame(0), a.triangles(), b.frame(0), b.triangles(), step)).epsilon(1e-12));
}

namespace {
// Every figure of x and y is the same double.
void CheckSameBits(const SurfaceDistance& x, const SurfaceDistance& y) {
  CHECK(x.a_to_b.sum_squared == y.a_to_b.sum_squared);
  CHECK(x.b_to_a.sum_squared == y.b_to_a.sum_squared);
  CHECK(x.a_to_b.max == y.a_to_b.max);
  CHECK(x.b_to_a.max == y.b_to_a.max);
  CHECK(x.a_to_b.num_samples == y.a_to_b.num_samples);
  CHECK(x.b_to_a.num_samples == y.b_to_a.num_samples);
  CHECK(x.rms == y.rms);
}
}  // namespace

TEST_CASE("surface_distance: the AVX2, AVX-512 and baseline kernels give the same bits", "[metrics]") {
  // Every build of the shared-topology kernels does the same operations per
  // lane, so every figure is bit-identical; checked on meshes with many
  // candidates per triangle, with zero-area triangles, and against brute
  // force. Where a kernel is missing, asking for it is an error, never a
  // silent fallback.
  using internal::SurfaceKernel;
  const Animation a = WavyGrid(9, 8, 1, 0.02, 81);
  Animation b = famc::testing::AddNoise(a, 0.03, 82);
  for (int v : {10, 31}) b.vertex(0, v) = b.vertex(0, v + 1);
  const double step = 0.03;
  auto run = [&](SurfaceKernel kernel) {
    return internal::ComputeSurfaceDistanceWith(kernel, a.frame(0), a.triangles(), b.frame(0), a.triangles(), step);
  };
  auto base = run(SurfaceKernel::kBaseline);
  REQUIRE(base.ok());
  CHECK(base->rms ==
        Approx(OracleSymmetricRms(a.frame(0), a.triangles(), b.frame(0), a.triangles(), step)).epsilon(1e-12));
  auto automatic = run(SurfaceKernel::kAuto);
  REQUIRE(automatic.ok());
  CheckSameBits(*automatic, *base);
  for (SurfaceKernel kernel : {SurfaceKernel::kAvx2, SurfaceKernel::kAvx512}) {
    if (!internal::SurfaceKernelAvailable(kernel)) {
      WARN("this CPU or build lacks kernel " << static_cast<int>(kernel) << ": only its refusal is checked");
      CHECK(run(kernel).status().code() == StatusCode::kUnimplemented);
      continue;
    }
    auto wide = run(kernel);
    REQUIRE(wide.ok());
    CheckSameBits(*wide, *base);
  }
}

TEST_CASE("surface_distance: the AVX2, AVX-512 and baseline kernels agree on Chicken frame 0", "[metrics]") {
  // Real data, noise like a mid-rate coder's (the benchmark's pair): many
  // runs take the own-inside fast path, the rest the candidate search.
  const std::string path = FAMC_DATA_DIR "/chicken/1.obj";
  auto anim = ReadAnimation(path);
  if (!anim.ok()) FAIL("cannot read " << path << " (run scripts/fetch-data.sh): " << anim.status().ToString());
  const Animation noisy = famc::testing::AddNoise(*anim, 1e-3 * anim->Diagonal0(), 91);
  const double step = 0.005 * anim->Diagonal0();
  using internal::SurfaceKernel;
  auto run = [&](SurfaceKernel kernel) {
    return internal::ComputeSurfaceDistanceWith(kernel, anim->frame(0), anim->triangles(), noisy.frame(0),
                                                anim->triangles(), step);
  };
  auto base = run(SurfaceKernel::kBaseline);
  REQUIRE(base.ok());
  CHECK(base->a_to_b.num_samples > 200000);
  CHECK(base->rms > 0);
  for (SurfaceKernel kernel : {SurfaceKernel::kAvx2, SurfaceKernel::kAvx512}) {
    if (!internal::SurfaceKernelAvailable(kernel)) {
      WARN("this CPU or build lacks kernel " << static_cast<int>(kernel));
      continue;
    }
    auto wide = run(kernel);
    REQUIRE(wide.ok());
    CheckSameBits(*wide, *base);
  }
}
