// The plain-type boundary between the baseline coders and the pipeline.
//
// famc_pipeline links famc_baselines and registers the baselines
// (codec/pipeline/registry.cc), so a baseline cannot see the container's
// Chunk / ParsedStream types without a dependency cycle. Every baseline uses
// the same three chunks instead, handed over as plain byte vectors / spans:
//
//   kConnectivity  the triangle list (codec/keyframe/connectivity_coder.h)
//   kFrame0        everything frame 0 needs (rate category "frame0", so the
//                  FAMC-comparable rate leaves it out, DESIGN.md §4.7, §7)
//   kResidual      frames 1..F-1 (rate category "residual"); absent when F = 1
//
// The registry maps these to and from container chunks one to one.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// What a baseline encoder produces.
struct BaselineEncoded {
  std::vector<uint8_t> connectivity;  // payload of the kConnectivity chunk
  std::vector<uint8_t> frame0;        // payload of the kFrame0 chunk
  std::vector<uint8_t> residual;      // payload of the kResidual chunk (F > 1 only)
  Animation reconstruction;           // exactly what the decoder returns (coder.h)
};

// What a baseline decoder reads: the header's counts and the chunk payloads
// (views into the parsed stream), each with its "<file>: chunk i (type) at
// byte n" prefix for error messages; every error starts with `name` or one
// of these prefixes.
struct BaselineChunks {
  std::string name;                                         // the stream (file) name
  int num_vertices = 0;                                     // V from the header, >= 1
  int num_frames = 0;                                       // F from the header, >= 1
  int num_triangles = 0;                                    // T from the header, >= 0
  double fps = 25.0;                                        // frames per second from the header
  std::span<const uint8_t> connectivity, frame0, residual;  // residual empty when F = 1
  std::string where_connectivity, where_frame0, where_residual;
};

// The encoders' size check: V·F <= kMaxStreamVertexFrames (animation.h), else
// kInvalidArgument naming `coder` and both counts.
Status CheckBaselineSize(const Animation& animation, const std::string& coder);

// Checks V, F >= 1, T >= 0 and V·F <= kMaxStreamVertexFrames (kCorruptStream
// naming the stream and `coder`), then decodes the connectivity chunk.
// Shared first step of every baseline decoder.
StatusOr<TriangleMatrix> DecodeBaselineConnectivity(const BaselineChunks& chunks, const std::string& coder);

// OK when lo <= value <= hi, else kInvalidArgument
// "<coder>: <field> = <value> outside [lo, hi]": the check every baseline
// options struct's Validate() makes per field.
Status CheckBaselineRange(const std::string& coder, const std::string& field, int value, int lo, int hi);

}  // namespace famc
