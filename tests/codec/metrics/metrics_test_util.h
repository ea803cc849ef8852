// Test-only helpers for the metrics tests: small synthetic meshes and the
// slow oracles (STYLE.md lesson 10) that the fast code is checked against.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "codec/mesh/animation.h"
#include "codec/metrics/surface_distance.h"
#include "codec/metrics/triangle_geometry.h"

namespace famc::testing {

// Point-to-triangle distance by a different route than the library: the
// barycentric coordinates of the plane projection from the 2x2 Gram system,
// then the three edges. Squared distance.
inline double OraclePointTriangleDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto segment = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    const Eigen::Vector3d d = y - x;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - x).dot(d) / l2, 0.0, 1.0) : 0.0;
    return (p - (x + t * d)).squaredNorm();
  };
  double best = std::min({segment(a, b), segment(b, c), segment(c, a)});
  const Eigen::Vector3d e1 = b - a, e2 = c - a, r = p - a;
  Eigen::Matrix2d g;
  g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const double det = g.determinant();
  if (det > 1e-20 * g(0, 0) * g(1, 1)) {
    const Eigen::Vector2d uv = g.inverse() * Eigen::Vector2d(r.dot(e1), r.dot(e2));
    if (uv[0] >= 0 && uv[1] >= 0 && uv[0] + uv[1] <= 1) {
      best = std::min(best, (r - uv[0] * e1 - uv[1] * e2).squaredNorm());
    }
  }
  return best;
}

// Brute force: every triangle of the target mesh for every sample (the
// sampling itself is the library's ForEachSurfaceSample: the oracle checks
// the nearest-point search, the sampling rule has its own tests).
inline double OracleOneSidedSumSquared(const ConstVertexMap& from_v, const TriangleMatrix& from_t,
                                       const ConstVertexMap& to_v, const TriangleMatrix& to_t, double step,
                                       int64_t* count) {
  double sum = 0;
  *count = 0;
  ForEachSurfaceSample(from_v, from_t, step, [&](const Eigen::Vector3d& s, int) {
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < to_t.rows(); ++t) {
      best = std::min(
          best, PointTriangleDistanceSquared(s, to_v.row(to_t(t, 0)).transpose(), to_v.row(to_t(t, 1)).transpose(),
                                             to_v.row(to_t(t, 2)).transpose()));
    }
    sum += best;
    ++*count;
  });
  return sum;
}

inline double OracleSymmetricRms(const ConstVertexMap& av, const TriangleMatrix& at, const ConstVertexMap& bv,
                                 const TriangleMatrix& bt, double step) {
  int64_t na = 0, nb = 0;
  const double sa = OracleOneSidedSumSquared(av, at, bv, bt, step, &na);
  const double sb = OracleOneSidedSumSquared(bv, bt, av, at, step, &nb);
  return std::sqrt((sa + sb) / static_cast<double>(na + nb));
}

// An nx x ny grid of vertices on [0,1]^2 (z = 0), two triangles per cell.
inline TriangleMatrix GridTriangles(int nx, int ny) {
  TriangleMatrix t(2 * (nx - 1) * (ny - 1), 3);
  int k = 0;
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int v = j * nx + i;
      t.row(k++) << v, v + 1, v + nx + 1;
      t.row(k++) << v, v + nx + 1, v + nx;
    }
  }
  return t;
}

// F frames of an nx x ny grid: frame f is the grid bent by a wave with phase
// f, plus uniform noise of amplitude `noise` on every coordinate.
inline Animation WavyGrid(int nx, int ny, int frames, double noise, uint32_t seed) {
  Animation anim(frames, nx * ny);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double x = double(i) / (nx - 1), y = double(j) / (ny - 1);
        anim.vertex(f, j * nx + i) =
            Eigen::Vector3d(x + u(rng), y + u(rng), 0.2 * std::sin(3 * x + 0.5 * f) * y + u(rng));
      }
    }
  }
  anim.set_triangles(GridTriangles(nx, ny));
  return anim;
}

// A copy of `a` with uniform noise of amplitude `noise` on every coordinate.
inline Animation AddNoise(const Animation& a, double noise, uint32_t seed) {
  Animation b = a;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  PositionMatrix& p = b.mutable_positions();
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] += u(rng);
  return b;
}

}  // namespace famc::testing
