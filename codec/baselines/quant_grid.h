// The uniform quantization grid of the `quant-zstd` and `o3dgc` baselines
// (quant_zstd_shared.h, o3dgc_shared.h): ONE grid spanning the bounding box
// of the whole sequence (all frames), 2^q levels per axis, so a decoded
// coordinate is min_c + k·step_c with step_c = (max_c − min_c)/(2^q − 1) and
// the error per coordinate is at most step_c / 2. At equal q the two coders
// decode the same positions and compare on bytes alone. The box travels in
// the stream as 6 x f64 (WriteGridBox / ReadGridBox); q is a container header
// parameter.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "codec/core/byte_io.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// The uniform grid of one stream: box of the whole sequence, 2^bits levels
// per axis. Encoder and decoder dequantize with the same function, so the
// encoder's reconstruction is the decoder's output bit for bit.
struct QuantGrid {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // box corner, same unit as positions
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  int bits = 10;  // q

  int64_t MaxIndex() const { return (int64_t{1} << bits) - 1; }
  // Grid spacing along axis c (0 for a flat axis).
  double Step(int c) const { return (max[c] - min[c]) / static_cast<double>(MaxIndex()); }
  double Dequantize(int c, int64_t k) const { return min[c] + static_cast<double>(k) * Step(c); }
  // Nearest grid index of coordinate x along axis c, clamped to [0, MaxIndex()]
  // (0 on a flat axis).
  int64_t Quantize(int c, double x) const {
    const double step = Step(c);
    return step > 0 ? std::clamp<int64_t>(std::llround((x - min[c]) / step), 0, MaxIndex()) : 0;
  }
};

// The grid of a whole sequence: its bounding box at `bits` levels per axis.
// kInvalidArgument "<coder>: the sequence's bounding box along axis c is not
// finite" when an extent overflows.
StatusOr<QuantGrid> SequenceGrid(const Animation& animation, int bits, const std::string& coder);
// Every coordinate's grid index, k[(f·V + v)·3 + c] (the Animation's layout),
// into `indices`; returns the reconstruction (grid values, the input's
// triangles and metadata): exactly what the decoders rebuild from the indices.
Animation QuantizeToGrid(const Animation& animation, const QuantGrid& grid, std::vector<int64_t>* indices);
// The grid's box as 6 x f64 LE: min_x min_y min_z max_x max_y max_z.
void WriteGridBox(const QuantGrid& grid, ByteWriter* writer);
// Reads WriteGridBox's 48 bytes into a grid of `bits` levels; kCorruptStream
// (through `reader`, so the message names its chunk and byte) unless every
// axis is a finite interval with a finite step.
StatusOr<QuantGrid> ReadGridBox(ByteReader* reader, int bits);

}  // namespace famc
