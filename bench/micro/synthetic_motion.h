// Synthetic animations for the motion-model micro-benchmarks and tests
// (segmentation, skinning, the FAMC coder): a closed tube along x whose
// vertices belong to parts that move with their own rigid or affine
// transforms, or blend two bones (linear blend skinning), and the score of a
// partition against the generating parts. Deterministic (fixed formulas, no
// random engine state shared). Header-only: no library links it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "codec/mesh/animation.h"

namespace famc::testing {

struct Tube {
  int around = 12;  // vertices per ring
  int along = 40;   // rings, x = 0 .. length
  double length = 4.0;
  double radius = 0.5;
  double offset_y = 0.0;  // shifts the tube, for meshes of several tubes
};

// Frame-0 positions (V x 3) and triangles of a tube; vertex = ring * around + i.
inline void MakeTube(const Tube& tube, std::vector<Eigen::Vector3d>* points, std::vector<Eigen::Vector3i>* triangles) {
  const int base = static_cast<int>(points->size());
  for (int r = 0; r < tube.along; ++r) {
    const double x = tube.length * r / (tube.along - 1);
    for (int i = 0; i < tube.around; ++i) {
      const double a = 2.0 * M_PI * i / tube.around;
      // A little waviness keeps every patch non-planar.
      const double rad = tube.radius * (1.0 + 0.1 * std::sin(3.0 * x + a));
      points->emplace_back(x, tube.offset_y + rad * std::cos(a), rad * std::sin(a));
    }
  }
  for (int r = 0; r + 1 < tube.along; ++r) {
    for (int i = 0; i < tube.around; ++i) {
      const int a = base + r * tube.around + i;
      const int b = base + r * tube.around + (i + 1) % tube.around;
      const int c = a + tube.around;
      const int d = b + tube.around;
      triangles->emplace_back(a, b, d);
      triangles->emplace_back(a, d, c);
    }
  }
}

// A per-part, per-frame transform: rotation about an axis through `pivot`,
// translation, and (if affine) a scale/shear that grows with time.
inline Eigen::Matrix<double, 3, 4> PartTransform(int part, int frame, bool affine, const Eigen::Vector3d& pivot) {
  const double s = 0.05 * frame;
  const Eigen::Vector3d axis =
      Eigen::Vector3d(std::sin(1.3 * part + 0.2), std::cos(0.7 * part), 0.5 + 0.3 * part).normalized();
  Eigen::Matrix3d l = Eigen::AngleAxisd((0.35 + 0.25 * part) * std::sin(s + part), axis).toRotationMatrix();
  if (affine) {
    Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
    shear(0, 1) = 0.1 * std::sin(0.5 * s + part);
    shear(2, 2) = 1.0 + 0.15 * std::sin(0.3 * s * (part + 1));
    l = l * shear;
  }
  const Eigen::Vector3d move(0.3 * s, 0.2 * std::sin(s * (part + 1)), 0.1 * part * s);
  Eigen::Matrix<double, 3, 4> a;
  a.leftCols<3>() = l;
  a.col(3) = pivot - l * pivot + move;
  return a;
}

inline Animation BuildAnimation(const std::vector<Eigen::Vector3d>& points,
                                const std::vector<Eigen::Vector3i>& triangles, int frames) {
  Animation anim(frames, static_cast<int>(points.size()));
  TriangleMatrix tri(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) tri.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
  anim.set_triangles(tri);
  return anim;
}

// An animation of `frames` frames over the triangles of `tube` (positions
// still to be set), its frame-0 positions in *points, and a 0 label per vertex.
inline Animation TubeAnimation(const Tube& tube, int frames, std::vector<Eigen::Vector3d>* points,
                               std::vector<int32_t>* labels) {
  std::vector<Eigen::Vector3i> triangles;
  MakeTube(tube, points, &triangles);
  labels->assign(points->size(), 0);
  return BuildAnimation(*points, triangles, frames);
}

// Parts of equal length along x moving with PartTransform: hard assignment.
// `labels` receives the generating part of every vertex.
inline Animation PiecewiseAffineTube(const Tube& tube, int parts, int frames, bool affine,
                                     std::vector<int32_t>* labels) {
  std::vector<Eigen::Vector3d> points;
  Animation anim = TubeAnimation(tube, frames, &points, labels);
  for (size_t v = 0; v < points.size(); ++v) {
    const int ring = static_cast<int>(v) / tube.around;
    (*labels)[v] = std::min(parts - 1, ring * parts / tube.along);
  }
  for (int t = 0; t < frames; ++t) {
    for (size_t v = 0; v < points.size(); ++v) {
      const int k = (*labels)[v];
      const Eigen::Vector3d pivot(tube.length * (k + 0.5) / parts, 0.0, 0.0);
      const auto a = PartTransform(k, t, affine, pivot);
      anim.vertex(t, static_cast<int>(v)) = a.leftCols<3>() * points[v] + a.col(3);
    }
  }
  return anim;
}

// Two bones meeting at the middle of the tube; weights ramp linearly from
// bone 0 to bone 1 over the middle `blend` fraction of the length (linear
// blend skinning). `labels`: the bone with the larger weight.
inline Animation BlendedTube(const Tube& tube, int frames, double blend, std::vector<int32_t>* labels) {
  std::vector<Eigen::Vector3d> points;
  Animation anim = TubeAnimation(tube, frames, &points, labels);
  const double mid = 0.5 * tube.length;
  const double half = 0.5 * blend * tube.length;
  for (int t = 0; t < frames; ++t) {
    const auto a0 = PartTransform(0, t, false, Eigen::Vector3d(mid, 0, 0));
    const auto a1 = PartTransform(3, t, false, Eigen::Vector3d(mid, 0, 0));
    for (size_t v = 0; v < points.size(); ++v) {
      const double w1 = std::clamp((points[v].x() - (mid - half)) / (2.0 * half), 0.0, 1.0);
      (*labels)[v] = w1 > 0.5 ? 1 : 0;
      const Eigen::Vector3d h0 = a0.leftCols<3>() * points[v] + a0.col(3);
      const Eigen::Vector3d h1 = a1.leftCols<3>() * points[v] + a1.col(3);
      anim.vertex(t, static_cast<int>(v)) = (1.0 - w1) * h0 + w1 * h1;
    }
  }
  return anim;
}

// Fraction of vertices grouped as generated, up to relabelling: clusters and
// parts are matched one-to-one greedily by the largest overlap.
inline double AgreementFraction(const std::vector<int32_t>& truth, const std::vector<int32_t>& found) {
  int nt = 0, nf = 0;
  for (size_t v = 0; v < truth.size(); ++v) {
    nt = std::max(nt, truth[v] + 1);
    nf = std::max(nf, found[v] + 1);
  }
  std::vector<std::vector<int>> overlap(static_cast<size_t>(nt), std::vector<int>(static_cast<size_t>(nf), 0));
  for (size_t v = 0; v < truth.size(); ++v) ++overlap[truth[v]][found[v]];
  std::vector<bool> used_t(static_cast<size_t>(nt), false), used_f(static_cast<size_t>(nf), false);
  int agree = 0;
  for (int step = 0; step < std::min(nt, nf); ++step) {
    int bt = -1, bf = -1, best = -1;
    for (int i = 0; i < nt; ++i) {
      for (int j = 0; j < nf; ++j) {
        if (!used_t[i] && !used_f[j] && overlap[i][j] > best) {
          best = overlap[i][j];
          bt = i;
          bf = j;
        }
      }
    }
    used_t[bt] = used_f[bf] = true;
    agree += best;
  }
  return static_cast<double>(agree) / static_cast<double>(truth.size());
}

}  // namespace famc::testing
