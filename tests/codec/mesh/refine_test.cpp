// SubdivideAnimation and StretchAnimation (refine.h): sizes, the midpoint
// and interpolation rules, shared edges, and the limits.
#include "codec/mesh/refine.h"

#include <set>

#include <catch2/catch.hpp>

namespace famc {
namespace {

// Two triangles sharing edge (1, 2), two frames; frame 1 = frame 0 + (f, 2f, 3f) per vertex id.
Animation Quad() {
  PositionMatrix p(2, 12);
  const double xy[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
  for (int v = 0; v < 4; ++v)
    for (int r = 0; r < 3; ++r) {
      p(0, 3 * v + r) = xy[v][r];
      p(1, 3 * v + r) = xy[v][r] + (r + 1) * v;
    }
  TriangleMatrix t(2, 3);
  t << 0, 1, 2, 2, 1, 3;
  return Animation(p, t);
}

TEST_CASE("subdivision shares the midpoints of shared edges and moves them with their ends", "[mesh][refine]") {
  const Animation in = Quad();
  auto one = SubdivideAnimation(in, 1);
  REQUIRE(one.ok());
  // 4 corners + 5 edges; 8 triangles.
  REQUIRE(one->num_vertices() == 9);
  REQUIRE(one->num_triangles() == 8);
  REQUIRE(one->num_frames() == 2);
  // Corners keep their ids and positions.
  for (int f = 0; f < 2; ++f)
    for (int v = 0; v < 4; ++v) REQUIRE(one->vertex(f, v) == in.vertex(f, v));
  // First triangle (0, 1, 2) -> (0, m01, m20): m01 is vertex 4, m12 is 5, m20 is 6.
  REQUIRE(one->triangles().row(0) == Eigen::RowVector3i(0, 4, 6));
  REQUIRE(one->triangles().row(3) == Eigen::RowVector3i(4, 5, 6));
  for (int f = 0; f < 2; ++f) {
    REQUIRE(one->vertex(f, 4) == 0.5 * (in.vertex(f, 0) + in.vertex(f, 1)));
    REQUIRE(one->vertex(f, 5) == 0.5 * (in.vertex(f, 1) + in.vertex(f, 2)));
  }
  // The second triangle (2, 1, 3) reuses m12 (5) for its edge (2, 1).
  REQUIRE(one->triangles().row(4) == Eigen::RowVector3i(2, 5, 8));
  auto two = SubdivideAnimation(in, 2);
  REQUIRE(two.ok());
  REQUIRE(two->num_triangles() == 32);
  REQUIRE(two->num_vertices() == 25);  // a 2-triangle patch: (2^2 + 1)^2 grid points
  REQUIRE(two->Validate("two levels").ok());
}

TEST_CASE("stretching interpolates between frames and keeps every original frame", "[mesh][refine]") {
  const Animation in = Quad();
  auto s = StretchAnimation(in, 4);
  REQUIRE(s.ok());
  REQUIRE(s->num_frames() == 5);
  REQUIRE(s->num_vertices() == 4);
  REQUIRE(s->frame(0) == in.frame(0));
  REQUIRE(s->frame(4) == in.frame(1));
  REQUIRE(s->vertex(1, 3).isApprox(0.75 * in.vertex(0, 3) + 0.25 * in.vertex(1, 3)));
  REQUIRE(s->vertex(2, 2) == 0.5 * in.vertex(0, 2) + 0.5 * in.vertex(1, 2));
  auto same = StretchAnimation(in, 1);
  REQUIRE(same.ok());
  REQUIRE(same->positions() == in.positions());
}

TEST_CASE("refinement refuses bad factors and results above the stream limit", "[mesh][refine]") {
  const Animation in = Quad();
  REQUIRE(SubdivideAnimation(in, -1).status().message().find("outside [0, 6]") != std::string::npos);
  REQUIRE(SubdivideAnimation(in, 7).status().code() == StatusCode::kInvalidArgument);
  REQUIRE(StretchAnimation(in, 0).status().code() == StatusCode::kInvalidArgument);
  REQUIRE(StretchAnimation(in, 65).status().code() == StatusCode::kInvalidArgument);
  Animation no_triangles(PositionMatrix::Zero(2, 12), TriangleMatrix(0, 3));
  REQUIRE(SubdivideAnimation(no_triangles, 1).status().message().find("no triangles") != std::string::npos);
  // 70,000 frames of the quad subdivided 6 times (65^2 = 4,225 vertices):
  // above 2^28 positions, refused before building anything.
  Animation long_one(PositionMatrix::Zero(70000, 12), Quad().triangles());
  const auto big = SubdivideAnimation(long_one, 6);
  REQUIRE(big.status().message().find("4225 vertices x 70000 frames is above the limit") != std::string::npos);
  // 60,000 frames (253.5 M positions) are within it: the size is counted
  // from the distinct edges, not bounded by three new vertices a triangle
  // (8,194 vertices, which refused this).
  REQUIRE(SubdividedVertexCount(4, Quad().triangles(), 6) * 60000 <= kMaxStreamVertexFrames);
}

TEST_CASE("the subdivided vertex count is the count subdivision builds", "[mesh][refine]") {
  // The quad (an open patch), a closed tetrahedron and a mesh with a
  // degenerate triangle and a repeated one (where the count is an upper bound).
  TriangleMatrix tetra(4, 3);
  tetra << 0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0;
  TriangleMatrix odd(3, 3);
  odd << 0, 1, 2, 0, 0, 3, 2, 1, 0;
  const struct {
    const char* name;
    TriangleMatrix triangles;
    bool exact;
  } meshes[] = {{"quad", Quad().triangles(), true}, {"tetrahedron", tetra, true}, {"odd", odd, false}};
  for (const auto& m : meshes) {
    const Animation in(PositionMatrix::Random(2, 12), m.triangles);
    for (int levels = 0; levels <= 3; ++levels) {
      CAPTURE(m.name, levels);
      const auto built = SubdivideAnimation(in, levels);
      REQUIRE(built.ok());
      const int64_t counted = SubdividedVertexCount(4, m.triangles, levels);
      if (m.exact) {
        REQUIRE(counted == built->num_vertices());
      } else {
        REQUIRE(counted >= built->num_vertices());
      }
    }
  }
  REQUIRE(SubdividedVertexCount(4, tetra, 1) == 10);  // 4 corners + 6 edges
}

}  // namespace
}  // namespace famc
