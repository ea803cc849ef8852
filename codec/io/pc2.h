// PC2 point caches (DESIGN.md §3), read and written.
//
// Layout, little-endian:
//   char[12] "POINTCACHE2\0", int32 version (= 1), int32 numPoints P,
//   float32 startFrame, float32 sampleRate, int32 numSamples S,     (32 bytes)
//   then S x P x 3 float32, sample-major (sample s = x0 y0 z0 x1 ...).
// The file size must be exactly 32 + 12·P·S.
//
// Metadata: startFrame -> AnimationMetadata::start_frame. sampleRate is the
// number of frames per sample (not frames per second), so it does not give an
// fps: metadata.fps stays at its default (25, the FAMC convention). A PC2 has
// no connectivity: the animation has no triangles (see ReadOptions::mesh_path
// in animation_io.h for a companion OBJ).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

inline constexpr int kPc2HeaderBytes = 32;

// Decodes PC2 bytes. `name` (the file name) starts every error message.
// Checks: magic, version 1, P > 0, S > 0, file size == 32 + 12·P·S (computed
// without overflow, before anything is allocated: a hostile header fails
// fast), finite coordinates (the error names the sample and vertex).
StatusOr<Animation> ParsePc2(std::span<const uint8_t> bytes, const std::string& name);

// Reads a .pc2 file (ParsePc2 on its bytes; metadata.source = path).
StatusOr<Animation> ReadPc2(const std::string& path);

// Encodes as PC2 float32: startFrame = metadata.start_frame, sampleRate = 1.
// Fails (naming `name`, frame and vertex) on a coordinate outside float32's
// range. Positions are rounded to float32: a PC2 round trip is exact only
// for float32-representable input.
StatusOr<std::vector<uint8_t>> EncodePc2(const Animation& animation, const std::string& name);

// EncodePc2, then an atomic write (nothing at `path` on failure).
Status WritePc2(const Animation& animation, const std::string& path);

}  // namespace famc
