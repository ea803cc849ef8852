// Animation: an animated triangle mesh with constant connectivity
// (DESIGN.md §2). Every stage of the pipeline reads and writes this type.
//
// Memory layout (the one layout of the project; use the accessors rather than
// re-deriving index arithmetic):
//
//   positions  F x 3V, row-major, double.
//              Row f is frame f laid out as x0 y0 z0 x1 y1 z1 ... x{V-1} y{V-1} z{V-1}.
//              So a frame is one contiguous block of 3V doubles and a vertex is
//              3 contiguous doubles inside it.
//   triangles  T x 3, row-major, 0-based vertex indices, the same for every
//              frame. May be empty (point caches without connectivity); stages
//              that need triangles say so with a clear error.
//
// Frame 0 is the reference frame of the skinning model (paper eq. 1, chi_1^v).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "codec/core/status.h"

namespace famc {

// F x 3V, row f = frame f as x0 y0 z0 x1 y1 z1 ...
using PositionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// T x 3, 0-based vertex indices.
using TriangleMatrix = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

// The highest frame rate anything accepts, Hz: every fps (RateOptions, sweep
// configs, the rate a reader derives from frame times) is in (0, kMaxFps].
inline constexpr double kMaxFps = 1e6;

// The most vertex positions (V·F) any coder encodes or decodes: the ceiling
// of every stream format (3·V·F position indices stay far inside the int
// ranges coders use). Decoders refuse a header above it before they allocate;
// the pipeline's decoding limit (codec/pipeline/coder.h DecodeLimits,
// docs/hostile_input.md) is lower by default and may be raised up to it.
inline constexpr int64_t kMaxStreamVertexFrames = int64_t{1} << 28;

// Optional facts about where an animation came from.
struct AnimationMetadata {
  std::string source;      // file or folder it was read from ("" if made in code)
  double fps = 25.0;       // frames per second used for kbps figures, (0, kMaxFps]
  double start_frame = 0;  // first frame number in the source (PC2 startFrame)
};

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double Diagonal() const { return (max - min).norm(); }
};

class Animation {
 public:
  Animation() = default;
  // Zero positions for `num_frames` x `num_vertices`, no triangles.
  Animation(int num_frames, int num_vertices);
  Animation(PositionMatrix positions, TriangleMatrix triangles, AnimationMetadata metadata = {});

  int num_frames() const { return static_cast<int>(positions_.rows()); }
  int num_vertices() const { return static_cast<int>(positions_.cols() / 3); }
  int num_triangles() const { return static_cast<int>(triangles_.rows()); }
  bool has_triangles() const { return triangles_.rows() > 0; }

  // Vertex v of frame f, as a 3-vector view into the position matrix.
  Eigen::Map<const Eigen::Vector3d> vertex(int f, int v) const {
    return Eigen::Map<const Eigen::Vector3d>(positions_.data() + Offset(f, v));
  }
  Eigen::Map<Eigen::Vector3d> vertex(int f, int v) {
    return Eigen::Map<Eigen::Vector3d>(positions_.data() + Offset(f, v));
  }

  // Frame f as a V x 3 row-major view (row v = vertex v).
  using FrameMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;
  using ConstFrameMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;
  ConstFrameMap frame(int f) const { return ConstFrameMap(positions_.data() + Offset(f, 0), num_vertices(), 3); }
  FrameMap frame(int f) { return FrameMap(positions_.data() + Offset(f, 0), num_vertices(), 3); }

  const PositionMatrix& positions() const { return positions_; }
  PositionMatrix& mutable_positions() { return positions_; }
  const TriangleMatrix& triangles() const { return triangles_; }
  void set_triangles(TriangleMatrix t) { triangles_ = std::move(t); }
  const AnimationMetadata& metadata() const { return metadata_; }
  AnimationMetadata& mutable_metadata() { return metadata_; }

  // Bounding box of frame `f` (default frame 0; DESIGN.md §7 uses frame 0's
  // diagonal as the scale of every relative figure). Precondition: V > 0.
  BoundingBox FrameBoundingBox(int f = 0) const;
  // Bounding box over all frames.
  BoundingBox BoundingBoxAllFrames() const;
  // Diagonal of frame 0's bounding box.
  double Diagonal0() const { return FrameBoundingBox(0).Diagonal(); }

  // Checks the invariants every reader guarantees: F > 0, V > 0, finite
  // positions, triangle indices in [0, V). `what` names the animation in the
  // message (usually the file name).
  Status Validate(const std::string& what) const;

  // Checks that every coordinate fits in a float32 (|x| <= FLT_MAX): what
  // PC2 and MDD store, and what every coder's stream can represent (the
  // encoders refuse anything beyond, pipeline.h). kInvalidArgument naming
  // `what`, the frame and the vertex.
  Status CheckFloat32Range(const std::string& what) const;

 private:
  std::ptrdiff_t Offset(int f, int v) const {
    return static_cast<std::ptrdiff_t>(f) * positions_.cols() + 3 * static_cast<std::ptrdiff_t>(v);
  }

  PositionMatrix positions_;
  TriangleMatrix triangles_;
  AnimationMetadata metadata_;
};

}  // namespace famc
