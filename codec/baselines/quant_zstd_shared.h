// The `quant-zstd` baseline (issue 6): what a pragmatic engineer does first.
//
// Positions are quantized to `q` bits per axis on ONE uniform grid spanning
// the bounding box of the whole sequence (all frames; QuantGrid of
// quant_grid.h, shared with o3dgc), so a decoded coordinate is
// min_c + k·step_c with step_c = (max_c − min_c)/(2^q − 1) and the error per
// coordinate is at most step_c / 2. Frame 0's grid indices are
// differenced along the vertex order; frames 1..F−1 are per-vertex temporal
// differences k_t(v) − k_{t−1}(v). Both are zig-zag mapped and compressed
// with libzstd (ZSTD_compress at `level`).
//
// Byte layout chosen by measurement (whole sequences, level 19, FAMC-rate
// bpvf of the residual chunk):
//                                      Chicken q=10   Cow q=8
//   interleaved x y z, u16 values          5.64        8.04
//   planar per axis, u16 values            4.91        6.79
//   planar, byte planes, frame-major       4.48        6.43
//   planar, byte planes, vertex-major      4.31        7.44
// Byte planes (all low bytes of an axis, then all next bytes) always win;
// which value order wins depends on the sequence (a walking chicken has long
// smooth trajectories, the cow's frames are alike), so the encoder tries both
// orders and keeps the smaller (one byte in the stream says which).
// Second-order differences were worse on both (Chicken 4.51, Cow 6.99).
//
// Chunks (rate categories in brackets, stream_ids.h):
//   kConnectivity [frame0]  codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]  6 x f64: the grid box min_x min_y min_z max_x
//                           max_y max_z (quant_grid.h WriteGridBox; side
//                           info every frame needs, sent once here), then a
//                           plane block of 1 row:
//                           zigzag(k_0(v) − k_0(v−1)), k_0(−1) = 0
//   kResidual     [residual] a plane block of F−1 rows:
//                           zigzag(k_t(v) − k_{t−1}(v)), t = 1..F−1
//                           (absent when F = 1)
// A plane block of R rows of V vertices:
//   u8 order (0 = frame-major: row, then vertex; 1 = vertex-major: vertex,
//   then row), u8 width w (bytes per value, 1..4, the fewest that hold the
//   largest value), then one zstd frame of 3·w·R·V bytes: for axis x, y, z,
//   for byte b = 0 (least significant) .. w−1, the byte b of every value in
//   `order`.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"

namespace famc {

inline constexpr int kQuantZstdMinBits = 1;
inline constexpr int kQuantZstdMaxBits = 24;
inline constexpr int kQuantZstdMinLevel = 1;
inline constexpr int kQuantZstdMaxLevel = 22;

struct QuantZstdOptions {
  int q = 10;      // grid bits per axis over the whole sequence's box, [1, 24]
  int level = 19;  // zstd compression level (ZSTD_compress), [1, 22]
  Status Validate() const;
};

// Value order inside a plane block (see the layout above).
enum class PlaneOrder : uint8_t { kFrameMajor = 0, kVertexMajor = 1 };

// Zig-zag map of a signed difference (0, −1, 1, −2, ... -> 0, 1, 2, 3, ...).
inline uint32_t ZigZag(int64_t d) { return static_cast<uint32_t>(d >= 0 ? 2 * d : -2 * d - 1); }
inline int64_t UnZigZag(uint32_t z) {
  return (z & 1u) ? -static_cast<int64_t>(z >> 1) - 1 : static_cast<int64_t>(z >> 1);
}

// Encodes values[(r·V + v)·3 + c] (R rows of V vertices, 3 axes) as a plane
// block, trying both orders and keeping the smaller.
std::vector<uint8_t> EncodePlaneBlock(std::span<const uint32_t> values, int rows, int vertices, int level);

// Decodes a plane block of `rows` x `vertices` x 3 values from `bytes`, all
// of which it must use. Every value must be below
// `limit`. Errors (kCorruptStream) start with `where`. The zstd frame's
// declared size is checked against 3·w·R·V before anything is allocated.
StatusOr<std::vector<uint32_t>> DecodePlaneBlock(std::span<const uint8_t> bytes, int rows, int vertices, uint32_t limit,
                                                 const std::string& where);

}  // namespace famc
