// NearestInOtherComponent (component_links.h) against its brute-force scan:
// the same index for every point, ties included.
#include "codec/segmentation/component_links.h"

#include <random>
#include <vector>

#include <catch2/catch.hpp>

namespace famc {
namespace {

struct Cloud {
  std::vector<double> xyz;  // stride 4, like the segmentation's homogeneous rows
  std::vector<int32_t> comp;
  int count() const { return static_cast<int>(comp.size()); }
};

// `count` points; on an integer grid (many exact ties) or uniform; components
// either as spatial blobs (a mesh's pieces) or drawn at random (interleaved).
Cloud MakeCloud(int count, int components, bool grid, bool blobs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> cell(0, 6);
  std::uniform_int_distribution<int> pick(0, components - 1);
  Cloud c;
  for (int v = 0; v < count; ++v) {
    const int k = pick(rng);
    for (int a = 0; a < 3; ++a) {
      double x = grid ? cell(rng) : unit(rng);
      if (blobs) x = grid ? x + 10 * k : 0.3 * x + k * 0.25 * (a + 1);
      c.xyz.push_back(x);
    }
    c.xyz.push_back(1.0);
    c.comp.push_back(k);
  }
  return c;
}

TEST_CASE("nearest point in another component equals the brute-force scan", "[segmentation][links]") {
  for (const bool grid : {false, true}) {
    for (const bool blobs : {false, true}) {
      for (const int components : {1, 2, 7, 300}) {
        for (const int count : {1, 2, 17, 1000, 5000}) {
          const Cloud c = MakeCloud(count, components, grid, blobs, 1000u * components + count);
          const std::vector<int32_t> fast = NearestInOtherComponent(c.xyz.data(), c.count(), 4, c.comp);
          const std::vector<int32_t> slow =
              internal::NearestInOtherComponentBruteForce(c.xyz.data(), c.count(), 4, c.comp);
          INFO("grid " << grid << ", blobs " << blobs << ", " << components << " components, " << count << " points");
          REQUIRE(fast == slow);
        }
      }
    }
  }
}

TEST_CASE("one component has no links, and two coincident points link to each other", "[segmentation][links]") {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 1, 0, 0, 0};  // stride 3: (0,0,0) (1,0,0) (1,0,0) ...
  REQUIRE(NearestInOtherComponent(xyz.data(), 3, 3, {0, 0, 0}) == std::vector<int32_t>{-1, -1, -1});
  REQUIRE(NearestInOtherComponent(xyz.data(), 3, 3, {0, 1, 2}) == std::vector<int32_t>{1, 2, 1});
}

}  // namespace
}  // namespace famc
