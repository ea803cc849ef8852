#include "codec/mesh/animation.h"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using namespace famc;

TEST_CASE("animation: layout is F x 3V with frame-major rows", "[mesh]") {
  Animation a(2, 3);
  a.vertex(1, 2) = Eigen::Vector3d(7, 8, 9);
  CHECK(a.positions()(1, 6) == 7);
  CHECK(a.positions()(1, 8) == 9);
  CHECK(a.frame(1)(2, 1) == 8);
  CHECK(a.num_frames() == 2);
  CHECK(a.num_vertices() == 3);
}

TEST_CASE("animation: bounding box and diagonal of frame 0", "[mesh]") {
  Animation a(2, 2);
  a.vertex(0, 0) = Eigen::Vector3d(0, 0, 0);
  a.vertex(0, 1) = Eigen::Vector3d(1, 2, 2);
  a.vertex(1, 1) = Eigen::Vector3d(10, 0, 0);
  CHECK(a.Diagonal0() == Approx(3.0));
  CHECK(a.BoundingBoxAllFrames().max.x() == 10);
}

TEST_CASE("animation: validate names the bad frame and triangle", "[mesh]") {
  Animation a(3, 3);
  TriangleMatrix t(1, 3);
  t << 0, 1, 2;
  a.set_triangles(t);
  CHECK(a.Validate("x").ok());
  a.vertex(2, 1).y() = std::numeric_limits<double>::quiet_NaN();
  const Status s = a.Validate("x.pc2");
  REQUIRE_FALSE(s.ok());
  CHECK(s.message() == "x.pc2: frame 2, vertex 1: coordinate is not finite");
  a.vertex(2, 1).y() = 0;
  t << 0, 1, 3;
  a.set_triangles(t);
  CHECK(a.Validate("x").message().find("triangle 0") != std::string::npos);
}
