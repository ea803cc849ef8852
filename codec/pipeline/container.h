// The famc bitstream container (DESIGN.md §9): a self-describing header and a
// list of typed, length-prefixed, CRC-protected chunks. Coders never touch the
// framing: an encoder hands over a list of Chunk, a decoder reads the
// ParsedChunk views back (coder.h).
//
// Byte layout, all integers little-endian:
//
//   offset  size  field
//   0       4     magic "FAMC"                              (stream_ids.h)
//   4       2     u16 format version (kFormatVersion)
//   6       4     u32 header body length H (at most kMaxHeaderBody)
//   10      H     header body:
//                   u32 V (vertices), u32 F (frames), u32 T (triangles),
//                   f64 fps (frames per second),
//                   u8  coder id (CoderId),
//                   string coder name,
//                   varint P, then P x (string key, string value): the coder's
//                     parameters, so the stream describes its configuration,
//                   varint C (number of chunks that follow)
//   10+H    4     u32 CRC32 of bytes [0, 10+H)
//   then C chunks, each:
//           1     u8 chunk type (ChunkType)
//           4     u32 payload length L
//           L     payload
//           4     u32 CRC32 of the type byte, the length and the payload
//   The stream ends right after the last chunk: trailing bytes are an error.
//
// ("string" is ByteWriter::PutString: a varint length, then the bytes.)
//
// Every field is checked before it is used: magic, version, each length
// against the bytes left, both kinds of CRC, known chunk types, V, F >= 1 and
// V, F, T <= INT32_MAX, finite fps in (0, kMaxFps = 1e6]. Nothing is allocated from a count the
// parser has not bounded by the bytes actually present, so hostile input gives
// a kCorruptStream / kUnsupportedVersion Status naming the byte offset and the
// chunk (index and type), never a crash or a huge allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/stream_ids.h"

namespace famc {

// Upper bound of the header body length H, in bytes (a header holds a few
// counts and a coder's parameter list: 64 KiB is far more than needed).
inline constexpr uint32_t kMaxHeaderBody = 1u << 16;
// Bytes of framing around each chunk payload: type (1) + length (4) + CRC (4).
inline constexpr size_t kChunkFramingBytes = 9;

// One recorded coder parameter: CoderParamValue (core/params.h).

// The header fields (format version, magic, counts of chunks and the CRC are
// written and checked by the container itself).
struct StreamHeader {
  uint16_t format_version = kFormatVersion;   // as read from the stream
  int32_t num_vertices = 0;                   // V, >= 1
  int32_t num_frames = 0;                     // F, >= 1
  int32_t num_triangles = 0;                  // T, >= 0
  double fps = 25.0;                          // frames per second, finite, in (0, kMaxFps]
  CoderId coder_id = CoderId::kNone;          // which coder wrote the chunks
  std::string coder_name;                     // registry name of that coder
  std::vector<CoderParamValue> coder_params;  // every parameter of the coder
};

// A chunk as an encoder produces it.
struct Chunk {
  ChunkType type = ChunkType::kCoderData;
  std::vector<uint8_t> payload;
};

// A chunk as the parser found it: a view into the parsed bytes (which must
// outlive it) plus where it was, for error messages.
struct ParsedChunk {
  ChunkType type = ChunkType::kCoderData;
  size_t index = 0;   // position in the chunk list, 0-based
  size_t offset = 0;  // byte offset of the chunk's type byte in the stream
  std::span<const uint8_t> payload;
};

struct ParsedStream {
  std::string name;  // file name used in every error message
  StreamHeader header;
  size_t header_bytes = 0;  // 10 + H + 4
  size_t total_bytes = 0;   // size of the whole stream
  std::vector<ParsedChunk> chunks;

  // "<name>: chunk 2 (raw_positions) at byte 1234" for coder error messages.
  std::string Where(const ParsedChunk& chunk) const;
};

// Serializes the header and the chunks. Fails (kInvalidArgument) on a header
// field outside its documented range or a payload longer than UINT32_MAX.
StatusOr<std::vector<uint8_t>> SerializeStream(const StreamHeader& header, const std::vector<Chunk>& chunks);

// Parses and checks a whole stream (see the layout above). `bytes` must
// outlive the result (chunk payloads are views into it). `name` (usually the
// file name) prefixes every error.
StatusOr<ParsedStream> ParseStream(std::span<const uint8_t> bytes, const std::string& name);

// Rewrites, in place, the CRC of the header and of every whole chunk after
// it so that each matches its bytes, whatever those bytes are: for tools
// that change a stream on purpose and want the change to reach the parsers
// behind the CRCs (the fuzz harness, fuzz/payload_fuzz.cc). Reads the
// framing only (header length, then type + length of each chunk); a tail too
// short for the next CRC is left as it is. Never fails.
void RefreshStreamCrcs(std::span<uint8_t> stream);

// Bytes per rate category (stream_ids.h ChunkRateCategory documents the
// mapping); the categories sum to stream.total_bytes.
StreamBytes CountStreamBytes(const ParsedStream& stream);

// Coder-side helpers for checking the chunk set a decoder expects.
//
// Fails with kCorruptStream if the stream holds a chunk whose type is not in
// `allowed`, or more than one chunk of any type (naming the chunk).
Status CheckChunkTypes(const ParsedStream& stream, std::span<const ChunkType> allowed);
// The unique chunk of `type`, or nullptr when absent and !required. Fails if
// it is required and absent, or if there are several.
StatusOr<const ParsedChunk*> FindChunk(const ParsedStream& stream, ChunkType type, bool required);

}  // namespace famc
