#include "codec/ld/ld_layers.h"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/io/animation_io.h"
#include "famc_test_paths.h"
#include "tests/codec/ld/ld_test_util.h"

namespace famc {
namespace {

using ld_test::Grid;
using ld_test::Icosphere;
using ld_test::ToMatrix;

struct MeshFacts {
  bool degenerate = false;  // a triangle with a repeated index
  bool duplicate = false;   // two triangles on the same vertex set
  bool manifold = true;     // every edge in <= 2 triangles, each directed edge once
  bool closed = true;       // every edge in exactly 2 triangles
  int euler = 0;            // V_used - E + T
  std::set<int32_t> used;
};

MeshFacts Facts(const TriangleMatrix& t) {
  MeshFacts m;
  std::set<std::array<int32_t, 3>> sets;
  std::map<std::pair<int32_t, int32_t>, int> undirected, directed;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    std::array<int32_t, 3> s = {t(i, 0), t(i, 1), t(i, 2)};
    for (int32_t x : s) m.used.insert(x);
    if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2]) m.degenerate = true;
    for (int e = 0; e < 3; ++e) {
      const int32_t a = s[static_cast<size_t>(e)], b = s[static_cast<size_t>((e + 1) % 3)];
      ++directed[{a, b}];
      ++undirected[std::minmax(a, b)];
    }
    std::sort(s.begin(), s.end());
    if (!sets.insert(s).second) m.duplicate = true;
  }
  for (const auto& [e, n] : undirected) {
    if (n > 2) m.manifold = false;
    if (n != 2) m.closed = false;
  }
  for (const auto& [e, n] : directed)
    if (n > 1) m.manifold = false;
  m.euler = static_cast<int>(m.used.size()) - static_cast<int>(undirected.size()) + static_cast<int>(t.rows());
  return m;
}

// The checks every layering must pass (ld_layers.h "Properties").
void CheckLayers(const LdLayers& L, const TriangleMatrix& input, int num_vertices) {
  REQUIRE(static_cast<int>(L.layer_of_vertex.size()) == num_vertices);
  REQUIRE(static_cast<int>(L.layers.size()) == L.num_layers);
  REQUIRE(static_cast<int>(L.coarse_meshes.size()) == L.num_layers - 1);
  // Every vertex in exactly one layer, and in the layer layer_of_vertex says.
  std::vector<int> seen(static_cast<size_t>(num_vertices), 0);
  std::vector<int> position(static_cast<size_t>(num_vertices), -1);
  int pos = 0;
  for (int l = 0; l < L.num_layers; ++l)
    for (int32_t v : L.layers[static_cast<size_t>(l)].vertices) {
      REQUIRE(v >= 0);
      REQUIRE(v < num_vertices);
      ++seen[static_cast<size_t>(v)];
      CHECK(L.layer_of_vertex[static_cast<size_t>(v)] == l);
      position[static_cast<size_t>(v)] = pos++;
    }
  for (int v = 0; v < num_vertices; ++v) REQUIRE(seen[static_cast<size_t>(v)] == 1);
  // Every ring vertex is coded before its vertex, removed rings from coarser layers.
  for (int l = 0; l < L.num_layers; ++l) {
    const LdLayer& layer = L.layers[static_cast<size_t>(l)];
    REQUIRE(layer.ring_offsets.size() == layer.vertices.size() + 1);
    for (int i = 0; i < layer.size(); ++i) {
      if (l > 0) {
        CHECK(layer.ring_end(i) - layer.ring_begin(i) >= 3);
        CHECK(layer.ring_end(i) - layer.ring_begin(i) <= 6);
      }
      for (int k = layer.ring_begin(i); k < layer.ring_end(i); ++k) {
        const int32_t u = layer.ring[static_cast<size_t>(k)];
        if (l > 0) REQUIRE(L.layer_of_vertex[static_cast<size_t>(u)] < l);
        REQUIRE(position[static_cast<size_t>(u)] <
                position[static_cast<size_t>(layer.vertices[static_cast<size_t>(i)])]);
      }
    }
  }
  const MeshFacts in = Facts(input);
  for (int k = 0; k + 1 < L.num_layers; ++k) {
    INFO("mesh of layers 0.." << k);
    const MeshFacts m = Facts(L.coarse_meshes[static_cast<size_t>(k)]);
    if (!in.degenerate) CHECK_FALSE(m.degenerate);
    if (!in.duplicate) CHECK_FALSE(m.duplicate);
    if (in.manifold) CHECK(m.manifold);
    if (in.closed) CHECK(m.closed);
    if (in.manifold) CHECK(m.euler == in.euler);  // decimation keeps the topology
    for (int32_t v : m.used) CHECK(L.layer_of_vertex[static_cast<size_t>(v)] <= k);
    // Every vertex of layers 0..k the input used is still used (none is cut off).
    for (int32_t v : in.used)
      if (L.layer_of_vertex[static_cast<size_t>(v)] <= k) CHECK(m.used.count(v) == 1);
  }
}

TEST_CASE("ld layers: closed sphere decimates into valid manifold layers", "[ld]") {
  const auto mesh = Icosphere(3);  // 642 vertices, 1280 triangles
  const int n = static_cast<int>(mesh.vertices.size());
  auto layers = BuildLdLayers(mesh.triangles, n, 6);
  REQUIRE(layers.ok());
  CHECK(layers->num_layers == 6);
  CheckLayers(*layers, mesh.triangles, n);
  // The first round removes a large independent set (valence 6 everywhere):
  // at least a fifth of the vertices, and the base is much smaller than the input.
  CHECK(layers->layers.back().size() >= n / 5);
  CHECK(layers->layers[0].size() < n / 3);
}

TEST_CASE("ld layers: open grid keeps its boundary and stays manifold", "[ld]") {
  const auto mesh = Grid(12);
  const int n = static_cast<int>(mesh.vertices.size());
  auto layers = BuildLdLayers(mesh.triangles, n, 6);
  REQUIRE(layers.ok());
  CHECK(layers->num_layers >= 3);
  CheckLayers(*layers, mesh.triangles, n);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x)
      if (x == 0 || y == 0 || x == 11 || y == 11) CHECK(layers->layer_of_vertex[static_cast<size_t>(y * 12 + x)] == 0);
}

TEST_CASE("ld layers: max_layers bounds the rounds, one layer is the whole mesh", "[ld]") {
  const auto mesh = Icosphere(2);
  const int n = static_cast<int>(mesh.vertices.size());
  for (int m : {1, 2, 4}) {
    auto layers = BuildLdLayers(mesh.triangles, n, m);
    REQUIRE(layers.ok());
    CHECK(layers->num_layers == m);
    CheckLayers(*layers, mesh.triangles, n);
  }
  // Deterministic: the decoder rebuilds exactly the encoder's layers.
  auto a = BuildLdLayers(mesh.triangles, n, 6), b = BuildLdLayers(mesh.triangles, n, 6);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->layer_of_vertex == b->layer_of_vertex);
  for (int l = 0; l < a->num_layers; ++l) {
    CHECK(a->layers[static_cast<size_t>(l)].vertices == b->layers[static_cast<size_t>(l)].vertices);
    CHECK(a->layers[static_cast<size_t>(l)].ring == b->layers[static_cast<size_t>(l)].ring);
  }
}

TEST_CASE("ld layers: odd connectivity never crashes and odd vertices stay", "[ld]") {
  // A tetrahedron: removing any vertex would duplicate a triangle.
  const TriangleMatrix tet = ToMatrix({{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}});
  auto t = BuildLdLayers(tet, 4, 6);
  REQUIRE(t.ok());
  CHECK(t->num_layers == 1);
  CheckLayers(*t, tet, 4);
  // An octahedron: exactly one round is possible before a tetrahedron-like remainder.
  const TriangleMatrix oct =
      ToMatrix({{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  auto o = BuildLdLayers(oct, 6, 6);
  REQUIRE(o.ok());
  CHECK(o->num_layers >= 2);
  CheckLayers(*o, oct, 6);
  // A sphere with a non-manifold fin (a third triangle on edge 0-11), a
  // degenerate triangle, a duplicate triangle and an isolated vertex.
  auto sphere = Icosphere(2);
  const int n = static_cast<int>(sphere.vertices.size());
  TriangleMatrix odd(sphere.triangles.rows() + 3, 3);
  odd.topRows(sphere.triangles.rows()) = sphere.triangles;
  odd.row(sphere.triangles.rows()) << 0, 11, n;                      // fin to the extra vertex n
  odd.row(sphere.triangles.rows() + 1) << 40, 40, 41;                // degenerate
  odd.row(sphere.triangles.rows() + 2) = sphere.triangles.row(100);  // duplicate
  auto l = BuildLdLayers(odd, n + 2, 6);                             // n + 1: isolated
  REQUIRE(l.ok());
  CheckLayers(*l, odd, n + 2);
  for (int v : {0, 11, n, n + 1, 40, 41}) CHECK(l->layer_of_vertex[static_cast<size_t>(v)] == 0);
  for (int c = 0; c < 3; ++c) CHECK(l->layer_of_vertex[static_cast<size_t>(sphere.triangles(100, c))] == 0);
  // No triangles at all: one base layer, empty rings.
  auto none = BuildLdLayers(TriangleMatrix(0, 3), 5, 6);
  REQUIRE(none.ok());
  CHECK(none->num_layers == 1);
  CHECK(none->layers[0].ring.empty());
}

TEST_CASE("ld layers: bad arguments are errors naming the triangle", "[ld]") {
  const TriangleMatrix t = ToMatrix({{0, 1, 7}});
  auto bad = BuildLdLayers(t, 3, 6);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.status().code() == StatusCode::kInvalidArgument);
  CHECK(bad.status().message().find("triangle 0") != std::string::npos);
  CHECK_FALSE(BuildLdLayers(t, 8, 0).ok());
  CHECK_FALSE(BuildLdLayers(t, 8, kMaxLdLayers + 1).ok());
  CHECK_FALSE(BuildLdLayers(t, 0, 6).ok());
}

TEST_CASE("ld layers: real meshes (faerie MD2, Chicken frame 0) give valid layers", "[ld]") {
  for (const std::string& path :
       {std::string(FAMC_DATA_DIR "/faerie/faerie.md2"), std::string(FAMC_DATA_DIR "/chicken/1.obj")}) {
    INFO(path);
    auto anim = ReadAnimation(path);
    if (!anim.ok()) FAIL("cannot read " << path << " (run scripts/fetch-data.sh): " << anim.status().ToString());
    const int n = anim->num_vertices();
    auto layers = BuildLdLayers(anim->triangles(), n, 6);
    REQUIRE(layers.ok());
    CHECK(layers->num_layers >= 3);
    CheckLayers(*layers, anim->triangles(), n);
    int removed = 0;
    for (int l = 1; l < layers->num_layers; ++l) removed += layers->layers[static_cast<size_t>(l)].size();
    CHECK(removed >= n / 4);
    WARN(path << ": " << n << " vertices, " << layers->num_layers << " layers, base " << layers->layers[0].size());
  }
}

}  // namespace
}  // namespace famc
