// Test helpers of the FAMC coder tests: a small multi-part animation and the
// first frames of a real sequence.
#pragma once

#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "bench/micro/synthetic_motion.h"
#include "codec/io/obj_sequence.h"
#include "codec/mesh/animation.h"
#include "codec/metrics/distortion.h"

namespace famc::testing {

// A tube of `parts` rigid (or affine) parts, 3 x 8 = 24 rings of 8 vertices.
inline Animation SmallPartsAnimation(int parts, int frames, bool affine, std::vector<int32_t>* labels = nullptr) {
  Tube tube;
  tube.around = 8;
  tube.along = 24;
  std::vector<int32_t> l;
  Animation a = PiecewiseAffineTube(tube, parts, frames, affine, &l);
  if (labels) *labels = l;
  return a;
}

// Frames 1..num_frames of an OBJ sequence folder named 1.obj, 2.obj, ...
// (FAIL with a clear message when the data is missing).
inline Animation ReadFirstFrames(const std::string& folder, int num_frames) {
  Animation out;
  for (int f = 0; f < num_frames; ++f) {
    const std::string path = folder + "/" + std::to_string(f + 1) + ".obj";
    auto mesh = ReadObjFile(path);
    if (!mesh.ok()) FAIL("cannot read " << path << " (run scripts/fetch-data.sh): " << mesh.status().message());
    const int v = static_cast<int>(mesh->positions.size() / 3);
    if (f == 0) {
      out = Animation(num_frames, v);
      out.set_triangles(mesh->ToTriangleMatrix());
    }
    REQUIRE(static_cast<int>(mesh->positions.size()) == 3 * out.num_vertices());
    for (int i = 0; i < 3 * v; ++i) out.mutable_positions()(f, i) = mesh->positions[static_cast<size_t>(i)];
  }
  return out;
}

// The distortion of `decoded` against `original` without the surface metric.
inline Distortion VertexDistortion(const Animation& original, const Animation& decoded) {
  DistortionOptions o;
  o.surface = false;
  auto d = ComputeDistortion(original, decoded, o);
  REQUIRE(d.ok());
  return *d;
}

}  // namespace famc::testing
