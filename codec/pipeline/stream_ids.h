// Frozen identifiers of the famc bitstream (DESIGN.md §9, STYLE.md lesson 3).
//
// Every value below is WRITTEN INTO STREAMS. A stored id is never renumbered
// and never reused: add new values at the end, retire old ones by comment.
// Coder *names* (what users type, "none", "lift") live in the registry
// (registry.h); these ids are only the stream's spelling of them.
#pragma once

#include <cstdint>

#include "codec/metrics/rate.h"

namespace famc {

// The container layout version written after the magic. The parser reads
// exactly this version and rejects others with kUnsupportedVersion.
inline constexpr uint16_t kFormatVersion = 1;

// The four bytes every stream starts with.
inline constexpr uint8_t kStreamMagic[4] = {'F', 'A', 'M', 'C'};

// Which coder wrote the stream. Stored as one byte in the header.
enum class CoderId : uint8_t {
  kNone = 0,       // raw float32 positions (harness overhead, STYLE.md lesson 7)
  kDct = 1,        // FAMC DCT (DESIGN.md §5)
  kLift = 2,       // FAMC Lift
  kLd = 3,         // FAMC layered decomposition
  kPca = 4,        // PCA-FAMC (paper §3.1)
  kLiftOpt = 5,    // optimized lifting (paper §3.2)
  kQuantZstd = 6,  // baseline, quantized temporal differences + zstd
  kDraco = 7,      // baseline, Google Draco per frame
  kKgPca = 8,      // baseline, Karni & Gotsman 2004 trajectory PCA
  kO3dgc = 9,      // baseline, Open3DGC-style dynamic vector coding
  kExternal = 10,  // a command-line codec (external_coder.h): never in a .famc stream, its decoder refuses one
  // Reserved for coders registered outside the built-in registry (a test's
  // example coder, an experiment before it gets its own id): the container
  // parses it, the built-in registry decodes no stream that carries it.
  kUnregistered = 255,
};
// One past the largest assigned CoderId (for range checks only).
inline constexpr uint8_t kCoderIdEnd = 11;

// What a chunk's payload holds. Stored as one byte before every chunk.
enum class ChunkType : uint8_t {
  kConnectivity = 1,  // triangle list (T x 3 vertex indices)
  kFrame0 = 2,        // positions of frame 0 (the key frame, §4.7)
  kGlobalMotion = 3,  // per-frame barycenter trajectory (§4.1)
  kPartition = 4,     // cluster id per vertex (§4.2)
  kAffine = 5,        // per-cluster affine motion per frame (§4.3)
  kWeights = 6,       // skinning weights (§4.4)
  kResidual = 7,      // coded residual trajectories (§5)
  kRawPositions = 8,  // frames 1..F-1 as raw float32 (the none coder)
  kCoderData = 9,     // coder-private side information (steps, tables, ...)
};
// One past the largest assigned ChunkType; 0 is never a valid type.
inline constexpr uint8_t kChunkTypeEnd = 10;

// True for a byte that names an assigned ChunkType.
inline constexpr bool IsKnownChunkType(uint8_t v) { return v >= 1 && v < kChunkTypeEnd; }
inline constexpr bool IsKnownCoderId(uint8_t v) {
  return v < kCoderIdEnd || v == static_cast<uint8_t>(CoderId::kUnregistered);
}

// Short lowercase name ("connectivity", "frame0", ...) for messages and JSON.
const char* ChunkTypeName(ChunkType type);

// The rate category (DESIGN.md §7 bytes_by_chunk) a chunk's PAYLOAD counts in:
//   kConnectivity, kFrame0            -> kFrame0   (FAMC's stream carries
//                                       neither: the first mesh is sent by a
//                                       static mesh coder, §4.7)
//   kGlobalMotion                     -> kGlobalMotion
//   kPartition                        -> kPartition
//   kAffine                           -> kAffine
//   kWeights                          -> kWeights
//   kResidual, kRawPositions          -> kResidual
//   kCoderData                        -> kHeader
// The container's own bytes (magic, version, header fields and CRC, and each
// chunk's 9 framing bytes: type, length, CRC) count as kHeader. So the seven
// categories always sum to the stream's size in bytes.
RateCategory ChunkRateCategory(ChunkType type);

}  // namespace famc
