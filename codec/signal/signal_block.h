// Blocks of signals along time, the shape every residual transform works on
// (DESIGN.md §5: residual trajectories, one signal per vertex coordinate).
//
// A block is N x C, row-major: row t = time t (a frame), column c = signal c.
// The project's residual matrix (F x 3V, row f = frame f as x0 y0 z0 x1 ...;
// codec/mesh/animation.h) is such a block, so no transposition is needed:
// signal 3v + j is coordinate j of vertex v. Transforms take a Ref whose rows
// are contiguous (inner stride 1) and may be a row range of a bigger matrix
// (`m.middleRows(f0, n)`, one segment of DESIGN.md §4.6).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace famc {

// N x C doubles, row t = time t.
using SignalBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using SignalBlockRef = Eigen::Ref<SignalBlock, 0, Eigen::OuterStride<>>;

// N x C integers (quantized residuals, lifting coefficients), row t = time t.
using IntSignalBlock = Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IntSignalBlockRef = Eigen::Ref<IntSignalBlock, 0, Eigen::OuterStride<>>;
// Read-only: a block, a Map over memory holding one (LevelsInPlace), or a row range.
using IntSignalBlockConstRef = Eigen::Ref<const IntSignalBlock, 0, Eigen::OuterStride<>>;

// A coded residual block: the payload of its chunk and, bit for bit, what
// the decoder rebuilds from it (closed loop, DESIGN.md §4.5).
struct ResidualEncoding {
  std::vector<uint8_t> bytes;  // the payload of the residual chunk
  SignalBlock reconstruction;  // N x 3V, exactly what the decoder returns
  // The quantizer step in the block's units, RMS over x, y, z (a coder with
  // one uniform step per component: dct, lift, ld); 0 when it has none.
  // motion=rdo takes its Lagrange multiplier from it (docs/motion.md).
  double step = 0;
};

}  // namespace famc
