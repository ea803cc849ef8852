// Larger versions of an animation for measuring how costs grow with the
// number of vertices V and of frames F separately (issue 22; configs/scale.json
// names them through the sequence keys "subdivide" and "stretch").
//
//  - SubdivideAnimation: each level splits every triangle into four at its
//    edge midpoints (the midpoint of edge (i, j) is one new vertex shared by
//    both triangles of the edge, at (p_i + p_j) / 2 in every frame), so V
//    grows about 4x per level and the motion stays that of the original
//    surface. Vertices keep their ids; new ones follow in order of first use
//    by the triangles. Triangle (a, b, c) becomes (a, ab, ca), (ab, b, bc),
//    (ca, bc, c), (ab, bc, ca), in place of the original, in order.
//  - StretchAnimation: (F - 1) x factor + 1 frames, frame g at time
//    g / factor of the original, linearly interpolated between its two
//    neighbouring frames (every original frame is kept exactly).
//
// Both refuse a result above kMaxStreamVertexFrames (animation.h) or with more
// than INT32_MAX vertices, naming the sizes, before allocating.
#pragma once

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

inline constexpr int kMaxSubdivideLevels = 6;
inline constexpr int kMaxStretchFactor = 64;

// Vertices of SubdivideAnimation's result for a mesh of num_vertices over
// `triangles` (levels in [0, kMaxSubdivideLevels]), without building it:
// exact, unless a triangle repeats a corner or another triangle's corners
// (then an upper bound); saturates once above INT32_MAX.
int64_t SubdividedVertexCount(int num_vertices, const TriangleMatrix& triangles, int levels);
// levels in [0, kMaxSubdivideLevels]; 0 returns a copy. Needs triangles when levels > 0.
StatusOr<Animation> SubdivideAnimation(const Animation& animation, int levels);
// factor in [1, kMaxStretchFactor]; 1 returns a copy.
StatusOr<Animation> StretchAnimation(const Animation& animation, int factor);
// Subdivided `levels` times, then stretched `factor` times (the order of the
// sequence keys and of `famcbench convert`); the input itself when both are
// no-ops. Errors are those of the two functions above.
StatusOr<Animation> RefineAnimation(Animation animation, int levels, int factor);

}  // namespace famc
