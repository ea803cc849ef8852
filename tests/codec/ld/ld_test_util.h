// Meshes and animations made in code, and real-data loaders, for the `ld`
// tests (test-only header).
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/io/obj_sequence.h"
#include "codec/mesh/animation.h"
#include "codec/signal/signal_block.h"

namespace famc {
namespace ld_test {

struct TestMesh {
  std::vector<std::array<double, 3>> vertices;
  TriangleMatrix triangles;
};

inline TriangleMatrix ToMatrix(const std::vector<std::array<int32_t, 3>>& t) {
  TriangleMatrix m(static_cast<Eigen::Index>(t.size()), 3);
  for (size_t i = 0; i < t.size(); ++i)
    for (int c = 0; c < 3; ++c) m(static_cast<Eigen::Index>(i), c) = t[i][static_cast<size_t>(c)];
  return m;
}

// Icosahedron subdivided `levels` times (4-to-1, midpoints on the unit
// sphere): 10·4^levels + 2 vertices, closed, manifold, outward oriented.
inline TestMesh Icosphere(int levels) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> v = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                          {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](std::array<double, 3> p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{p[0] / n, p[1] / n, p[2] / n};
  };
  for (auto& p : v) p = normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int32_t, int32_t>, int32_t> mid;
    auto midpoint = [&](int32_t a, int32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto& pa = v[static_cast<size_t>(a)];
      const auto& pb = v[static_cast<size_t>(b)];
      v.push_back(normalize({pa[0] + pb[0], pa[1] + pb[1], pa[2] + pb[2]}));
      const int32_t id = static_cast<int32_t>(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<int32_t, 3>> nf;
    for (const auto& t : f) {
      const int32_t a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      nf.push_back({t[0], a, c});
      nf.push_back({t[1], b, a});
      nf.push_back({t[2], c, b});
      nf.push_back({a, b, c});
    }
    f = std::move(nf);
  }
  return {v, ToMatrix(f)};
}

// n x n vertex grid in the plane z = 0, two triangles per cell: open, with a
// boundary.
inline TestMesh Grid(int n) {
  TestMesh m;
  std::vector<std::array<int32_t, 3>> f;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.vertices.push_back({static_cast<double>(x), static_cast<double>(y), 0.0});
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      f.push_back({a, b, d});
      f.push_back({a, d, c});
    }
  m.triangles = ToMatrix(f);
  return m;
}

// N frames of a smooth deformation of `mesh` (a travelling wave, a rotation
// about z and a drift), N x 3V.
inline SignalBlock Animate(const TestMesh& mesh, int frames) {
  const int v = static_cast<int>(mesh.vertices.size());
  SignalBlock s(frames, 3 * v);
  for (int t = 0; t < frames; ++t) {
    const double a = 0.15 * t, c = std::cos(a), sn = std::sin(a);
    for (int i = 0; i < v; ++i) {
      const auto& p = mesh.vertices[static_cast<size_t>(i)];
      const double w = 1.0 + 0.1 * std::sin(3.0 * p[0] + 0.4 * t) * std::cos(2.0 * p[1]);
      const double x = w * p[0], y = w * p[1], z = w * p[2];
      s(t, 3 * i + 0) = c * x - sn * y + 0.05 * t;
      s(t, 3 * i + 1) = sn * x + c * y;
      s(t, 3 * i + 2) = z + 0.02 * t * t;
    }
  }
  return s;
}

// Frames first..first+count-1 (1-based file numbers) of an OBJ folder as an
// N x 3V block, and the triangles of the first.
inline void ReadObjFrames(const std::string& folder, int first, int count, SignalBlock* block,
                          TriangleMatrix* triangles) {
  for (int k = 0; k < count; ++k) {
    const std::string path = folder + "/" + std::to_string(first + k) + ".obj";
    auto mesh = ReadObjFile(path);
    if (!mesh.ok()) FAIL("cannot read " << path << " (run scripts/fetch-data.sh): " << mesh.status().ToString());
    if (k == 0) {
      *triangles = mesh->ToTriangleMatrix();
      block->resize(count, static_cast<Eigen::Index>(mesh->positions.size()));
    }
    REQUIRE(static_cast<Eigen::Index>(mesh->positions.size()) == block->cols());
    for (size_t c = 0; c < mesh->positions.size(); ++c) (*block)(k, static_cast<Eigen::Index>(c)) = mesh->positions[c];
  }
}

}  // namespace ld_test
}  // namespace famc
