#include "codec/segmentation/transpose.h"

#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

namespace famc {
namespace {

TEST_CASE("transpose: in place equals the copy, and back gives the original", "[segmentation]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int shapes[][2] = {{1, 1},   {1, 5},    {5, 1},    {2, 3},      {3, 2},      {7, 13},   {13, 7},
                           {64, 64}, {200, 31}, {3, 1000}, {200, 1500}, {1500, 200}, {17, 4099}};
  for (const auto& shape : shapes) {
    const int rows = shape[0], cols = shape[1];
    INFO(rows << " x " << cols);
    std::vector<double> a(static_cast<size_t>(rows) * cols * 3);
    for (double& x : a) x = u(rng);
    a[0] = -0.0;  // moved whole: even the sign of a zero stays
    std::vector<double> expected(a.size());
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        for (int k = 0; k < 3; ++k) expected[(static_cast<size_t>(c) * rows + r) * 3 + k] = a[(r * cols + c) * 3 + k];
    std::vector<double> b = a;
    TransposeVectorsInPlace(b.data(), rows, cols);
    CHECK(b == expected);
    CHECK(std::signbit(b[0]));
    TransposeVectorsInPlace(b.data(), cols, rows);
    CHECK(b == a);
  }
}

}  // namespace
}  // namespace famc
