// `uniform-quant`: a coder registered from outside famcbench
// (docs/library.md, "Register a coder"). Every coordinate of every frame is
// quantized to q bits on one uniform grid over the bounding box of the whole
// sequence (codec/baselines/quant_grid.h: k = round((x − min_c) / step_c),
// step_c = (max_c − min_c) / (2^q − 1), error per coordinate at most
// step_c / 2) and written as it is, q bits per index: no prediction, no
// entropy coding. It is the reference a real coder must beat: its rate is
// 3·q bits per vertex and frame plus the header, whatever the motion.
//
// It uses the three chunks of the built-in baselines
// (codec/baselines/baseline_stream.h), so MakeBaselineCoder maps them to and
// from the container:
//   kConnectivity [frame0]    codec/keyframe/connectivity_coder.h
//   kFrame0       [frame0]    the grid box, 6 x f64 (WriteGridBox), then
//                             frame 0's 3·V indices
//   kResidual     [residual]  frames 1..F−1: 3·V·(F−1) indices (absent when F = 1)
// Indices are in the Animation's order (frame, vertex, axis), MSB first
// (codec/core/bit_io.h), the last byte padded with zero bits.
//
// Its stream id is CoderId::kUnregistered, shared by every coder registered
// outside famcbench and told apart by the coder name in the stream header:
// the container parses the stream, and a registry without `uniform-quant`
// (CoderRegistry::Builtin()) refuses to decode it.
#pragma once

#include <memory>

#include "codec/baselines/baseline_stream.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"

namespace custom_coder {

inline constexpr const char* kUniformQuantName = "uniform-quant";
inline constexpr int kUniformQuantMinBits = 1;
inline constexpr int kUniformQuantMaxBits = 24;

struct UniformQuantOptions {
  int q = 10;  // grid bits per axis over the whole sequence's box, [1, 24] (the parameter table's range)
  // No rule relates several fields; the table checks q's range.
  famc::Status Validate() const { return famc::Status::Ok(); }
};

// The encoder: chunks and the decoder-side reconstruction (exactly what
// DecodeUniformQuant returns). kInvalidArgument for a sequence whose box is
// not finite or beyond the stream's size limit.
famc::StatusOr<famc::BaselineEncoded> EncodeUniformQuant(const famc::Animation& animation,
                                                         const UniformQuantOptions& options);
// The decoder: every chunk's size is checked against V, F and q before the
// positions are allocated; errors are kCorruptStream naming the chunk.
famc::StatusOr<famc::Animation> DecodeUniformQuant(const famc::BaselineChunks& chunks,
                                                   const UniformQuantOptions& options);

// The registry's factory: a default-configured `uniform-quant` (q = 10)
// with its parameter table. Register it with
//   registry.Register(&custom_coder::MakeUniformQuantCoder)
std::unique_ptr<famc::Coder> MakeUniformQuantCoder();

}  // namespace custom_coder
