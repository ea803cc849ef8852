// Small synthetic animations for the pipeline tests.
#pragma once

#include <cmath>

#include "codec/mesh/animation.h"

namespace famc::testing {

// A V-vertex strip of triangles moving over F frames; coordinates are not
// exactly representable in float32, so the none coder's rounding shows.
inline Animation MakeTestAnimation(int num_frames, int num_vertices) {
  Animation a(num_frames, num_vertices);
  for (int f = 0; f < num_frames; ++f)
    for (int v = 0; v < num_vertices; ++v)
      a.vertex(f, v) =
          Eigen::Vector3d(0.1 * v + 0.01 * f, std::sin(0.3 * v + 0.2 * f), 1.0 / 3.0 + 0.05 * (v % 2) - 0.07 * f);
  TriangleMatrix t(num_vertices - 2, 3);
  for (int i = 0; i + 2 < num_vertices; ++i) t.row(i) << i, i + 1, i + 2;
  a.set_triangles(t);
  a.mutable_metadata().fps = 30.0;
  return a;
}

}  // namespace famc::testing
