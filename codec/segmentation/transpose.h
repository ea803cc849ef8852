// In-place transposition of a matrix of 3-vectors (the two layouts of an
// animation's positions: frame-major F x V, as Animation holds them, and
// vertex-major V x F, as the segmentation reads trajectories), so that the
// segmentation never holds two copies of the positions (docs/scaling.md,
// "Memory").
#pragma once

#include <cstdint>

namespace famc {

// data holds rows x cols elements of 3 doubles, row-major; afterwards it
// holds the transpose, cols x rows, row-major. Every element moves
// whole (no arithmetic: the same doubles). Cycle-following: each element is
// read and written once, plus one bit per element of bookkeeping.
void TransposeVectorsInPlace(double* data, int64_t rows, int64_t cols);

}  // namespace famc
