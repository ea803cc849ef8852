#include "codec/mesh/animation.h"

#include <cfloat>
#include <cmath>
#include <cstdio>

namespace famc {

Animation::Animation(int num_frames, int num_vertices)
    : positions_(PositionMatrix::Zero(num_frames, 3 * static_cast<Eigen::Index>(num_vertices))) {}

Animation::Animation(PositionMatrix positions, TriangleMatrix triangles, AnimationMetadata metadata)
    : positions_(std::move(positions)), triangles_(std::move(triangles)), metadata_(std::move(metadata)) {}

BoundingBox Animation::FrameBoundingBox(int f) const {
  BoundingBox box;
  const auto fr = frame(f);
  box.min = fr.colwise().minCoeff().transpose();
  box.max = fr.colwise().maxCoeff().transpose();
  return box;
}

BoundingBox Animation::BoundingBoxAllFrames() const {
  BoundingBox box = FrameBoundingBox(0);
  for (int f = 1; f < num_frames(); ++f) {
    const BoundingBox b = FrameBoundingBox(f);
    box.min = box.min.cwiseMin(b.min);
    box.max = box.max.cwiseMax(b.max);
  }
  return box;
}

Status Animation::Validate(const std::string& what) const {
  if (num_frames() <= 0) return InvalidArgumentError(what + ": no frames");
  if (positions_.cols() % 3 != 0 || num_vertices() <= 0) return InvalidArgumentError(what + ": no vertices");
  for (int f = 0; f < num_frames(); ++f) {
    const double* row = positions_.data() + Offset(f, 0);
    for (Eigen::Index i = 0; i < positions_.cols(); ++i) {
      if (!std::isfinite(row[i])) {
        return InvalidArgumentError(what + ": frame " + std::to_string(f) + ", vertex " + std::to_string(i / 3) +
                                    ": coordinate is not finite");
      }
    }
  }
  const int v = num_vertices();
  for (int t = 0; t < num_triangles(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t idx = triangles_(t, c);
      if (idx < 0 || idx >= v) {
        return InvalidArgumentError(what + ": triangle " + std::to_string(t) + ": vertex index " + std::to_string(idx) +
                                    " out of range [0, " + std::to_string(v) + ")");
      }
    }
  }
  return Status::Ok();
}

Status Animation::CheckFloat32Range(const std::string& what) const {
  for (int f = 0; f < num_frames(); ++f) {
    const double* row = positions_.data() + Offset(f, 0);
    for (Eigen::Index i = 0; i < positions_.cols(); ++i) {
      // A double beyond FLT_MAX would silently become inf as a float32.
      if (std::fabs(row[i]) > static_cast<double>(FLT_MAX)) {
        char value[32];
        std::snprintf(value, sizeof(value), "%.9g", row[i]);
        return InvalidArgumentError(what + ": frame " + std::to_string(f) + ", vertex " + std::to_string(i / 3) +
                                    ": coordinate " + value + " does not fit in float32 (|x| <= 3.40282347e+38)");
      }
    }
  }
  return Status::Ok();
}

}  // namespace famc
