#include "codec/mesh/adjacency.h"

#include <algorithm>
#include <random>
#include <set>

#include <catch2/catch.hpp>

using namespace famc;
using Catch::Matchers::Contains;

namespace {

std::vector<int32_t> Row(const CsrAdjacency& a, int i) {
  const auto s = a.of(i);
  return std::vector<int32_t>(s.begin(), s.end());
}

// Oracle: adjacency by brute force over all pairs.
std::vector<std::set<int32_t>> BruteVertex(const TriangleMatrix& t, int n) {
  std::vector<std::set<int32_t>> adj(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        if (t(i, a) != t(i, b)) adj[static_cast<size_t>(t(i, a))].insert(t(i, b));
      }
    }
  }
  return adj;
}

std::vector<std::set<int32_t>> BruteTriangle(const TriangleMatrix& t) {
  std::vector<std::set<int32_t>> adj(static_cast<size_t>(t.rows()));
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    for (Eigen::Index j = 0; j < t.rows(); ++j) {
      if (i == j) continue;
      int shared = 0;
      std::set<int32_t> vi = {t(i, 0), t(i, 1), t(i, 2)};
      for (int32_t v : std::set<int32_t>{t(j, 0), t(j, 1), t(j, 2)}) shared += vi.count(v) ? 1 : 0;
      if (shared >= 2) adj[static_cast<size_t>(i)].insert(static_cast<int32_t>(j));
    }
  }
  return adj;
}

}  // namespace

TEST_CASE("adjacency: vertex and triangle neighbours of a two-triangle quad", "[mesh]") {
  TriangleMatrix t(2, 3);
  t << 0, 1, 2,  //
      0, 2, 3;
  const auto v = BuildVertexAdjacency(t, 5);  // vertex 4 is isolated
  REQUIRE(v.ok());
  CHECK(v->size() == 5);
  CHECK(v->offsets.size() == 6);
  CHECK(Row(*v, 0) == std::vector<int32_t>{1, 2, 3});
  CHECK(Row(*v, 1) == std::vector<int32_t>{0, 2});
  CHECK(Row(*v, 2) == std::vector<int32_t>{0, 1, 3});
  CHECK(v->degree(4) == 0);
  CHECK(v->offsets.back() == static_cast<int32_t>(v->neighbours.size()));
  const auto tr = BuildTriangleAdjacency(t, 5);
  REQUIRE(tr.ok());
  CHECK(tr->size() == 2);
  CHECK(Row(*tr, 0) == std::vector<int32_t>{1});
  CHECK(Row(*tr, 1) == std::vector<int32_t>{0});
}

TEST_CASE("adjacency: non-manifold and degenerate triangles", "[mesh]") {
  TriangleMatrix t(4, 3);
  t << 0, 1, 2,  //
      1, 0, 3,   // shares edge 0-1 (opposite orientation)
      0, 1, 4,   // a third triangle on edge 0-1
      4, 4, 2;   // degenerate: only edge 4-2
  const auto tr = BuildTriangleAdjacency(t, 5);
  REQUIRE(tr.ok());
  CHECK(Row(*tr, 0) == std::vector<int32_t>{1, 2});
  CHECK(Row(*tr, 2) == std::vector<int32_t>{0, 1});
  CHECK(Row(*tr, 3).empty());
  const auto v = BuildVertexAdjacency(t, 5);
  REQUIRE(v.ok());
  CHECK(Row(*v, 4) == std::vector<int32_t>{0, 1, 2});  // never itself
}

TEST_CASE("adjacency: matches a brute-force oracle on a random mesh", "[mesh]") {
  std::mt19937 rng(3);
  const int n = 40;
  std::uniform_int_distribution<int32_t> pick(0, n - 1);
  TriangleMatrix t(120, 3);
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    for (int c = 0; c < 3; ++c) t(i, c) = pick(rng);
  }
  const auto v = BuildVertexAdjacency(t, n);
  const auto tr = BuildTriangleAdjacency(t, n);
  REQUIRE(v.ok());
  REQUIRE(tr.ok());
  const auto bv = BruteVertex(t, n);
  for (int i = 0; i < n; ++i) {
    CHECK(Row(*v, i) == std::vector<int32_t>(bv[static_cast<size_t>(i)].begin(), bv[static_cast<size_t>(i)].end()));
  }
  const auto bt = BruteTriangle(t);
  for (int i = 0; i < static_cast<int>(t.rows()); ++i) {
    CHECK(Row(*tr, i) == std::vector<int32_t>(bt[static_cast<size_t>(i)].begin(), bt[static_cast<size_t>(i)].end()));
  }
}

TEST_CASE("adjacency: indices out of range and V <= 0 are errors", "[mesh]") {
  TriangleMatrix t(2, 3);
  t << 0, 1, 2,  //
      0, 2, 7;
  const auto v = BuildVertexAdjacency(t, 3);
  REQUIRE_FALSE(v.ok());
  CHECK_THAT(v.status().message(), Contains("triangle 1") && Contains("7 out of range [0, 3)"));
  CHECK_FALSE(BuildTriangleAdjacency(t, 3).ok());
  CHECK_FALSE(BuildVertexAdjacency(TriangleMatrix(), 0).ok());
  const auto empty = BuildTriangleAdjacency(TriangleMatrix(), 4);
  REQUIRE(empty.ok());
  CHECK(empty->size() == 0);
  CHECK(empty->offsets == std::vector<int32_t>{0});
}
