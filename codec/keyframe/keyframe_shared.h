// What the key-frame (frame 0) encoder and decoder must agree on
// (DESIGN.md §4.7): the quantization grid and the traversal that decides, for
// every vertex, which already-coded vertices predict it.
//
// Frame 0 is quantized on an isotropic grid: q = round((x - origin) / step)
// per axis, origin = frame 0's bbox minimum, step = largest bbox extent /
// (2^quant_bits - 1), so every coordinate lands in [0, 2^quant_bits) and the
// peak error per coordinate is step / 2. The reconstruction origin + q * step
// is computed by one function on both sides, so it is bit-identical.
//
// Prediction runs in the integer domain along a breadth-first traversal of
// the triangles across edges (one traversal per connected component):
//   - the vertex opposite the edge shared with the BFS parent triangle is
//     predicted by the parallelogram rule q_a + q_b - q_c (Touma–Gotsman),
//     where (a, b) is the shared edge and c the parent's third vertex;
//   - any other new vertex by the nearest coded vertex of its triangle
//     (delta), or, for the first vertex of a component or a vertex in no
//     triangle, by the previously coded vertex;
//   - the very first vertex by the grid centre 2^(quant_bits-1).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// V x 3 positions of one frame, row v = vertex v.
using FramePositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct KeyframeOptions {
  int quant_bits = 14;  // bits per coordinate of frame 0, in [4, 24]
  Status Validate() const;
};

// The quantization grid of one frame (sent in the stream).
struct KeyframeGrid {
  int quant_bits = 14;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // input units
  double step = 1.0;                                 // input units, > 0
  // origin + q * step, per axis.
  Eigen::Vector3d Reconstruct(const Eigen::Vector3i& q) const;
};

// How vertex `vertex` is predicted; -1 means "absent".
//   a, b, c >= 0: parallelogram q_a + q_b - q_c
//   a >= 0, b = c = -1: delta from q_a
//   a = b = c = -1: grid centre
struct PredictionStep {
  int32_t vertex;
  int32_t a = -1, b = -1, c = -1;
  // Context class of the residual: 0 parallelogram, 1 delta, 2 centre.
  int Kind() const { return c >= 0 ? 0 : (a >= 0 ? 1 : 2); }
};

// The coding order of all `num_vertices` vertices (each exactly once) with
// their predictors. Depends only on the triangles, so the decoder rebuilds it.
// Precondition: triangles are valid for num_vertices (checked by the caller).
std::vector<PredictionStep> PlanKeyframeTraversal(const TriangleMatrix& triangles, int num_vertices);

}  // namespace famc
