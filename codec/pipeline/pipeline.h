// The encode/decode pipeline (DESIGN.md §1, §9): Animation -> coder chunks
// -> famc container bytes, and back from the bytes alone.
//
// Rate figures come from these bytes (DESIGN.md §1: "every rate number is
// the size of bytes that the decoder actually reads"): EncodedStream and
// StreamInfo both count them with CountStreamBytes (container.h), so the
// encoder side and `famcbench info` can never disagree.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/registry.h"

namespace famc {

struct EncodedStream {
  std::vector<uint8_t> bytes;     // the whole .famc stream
  Animation reconstruction;       // what Decode(bytes) returns, bit for bit; empty unless EncodeInputs::reconstruction
  StreamBytes stream_bytes;       // bytes per rate category; sums to bytes.size()
  std::string descriptor;         // the coder's full descriptor (Coder::Descriptor)
  std::vector<StageTime> stages;  // the encoder's stage timings (EncoderOutput)
};

// One chunk as `info` lists it.
struct ChunkInfo {
  size_t index = 0;  // position in the stream, 0-based
  ChunkType type = ChunkType::kCoderData;
  size_t offset = 0;         // byte offset of the chunk's type byte
  size_t payload_bytes = 0;  // payload length (framing excluded)
};

struct StreamInfo {
  StreamHeader header;
  std::string descriptor;   // rebuilt from the header's coder name + params
  size_t total_bytes = 0;   // whole stream
  size_t header_bytes = 0;  // container header incl. its CRC
  std::vector<ChunkInfo> chunks;
  StreamBytes stream_bytes;  // per rate category
};

// Encodes `animation` (validated first, Animation::Validate and
// CheckFloat32Range: non-finite or beyond-float32 input is kInvalidArgument
// naming the frame and vertex; errors name metadata().source or "animation")
// with a configured coder. The header records V, F, T,
// metadata().fps and the coder's id, name and every parameter.
// `inputs` (coder.h) may give a motion partition (checked against V).
StatusOr<EncodedStream> Encode(const Animation& animation, const Coder& coder, const EncodeInputs& inputs = {});
// The same bytes from an animation the caller gives up (EncodeInputs::
// consumable): a coder may reuse its storage, which saves a copy of the
// animation at the encoder's peak memory (`famcbench encode`). The
// animation is left in an unspecified state.
StatusOr<EncodedStream> Encode(Animation&& animation, const Coder& coder, const EncodeInputs& inputs = {});

// Decodes a stream from its bytes alone. `name_for_errors` (usually the file
// name) starts every error message. The header's V·F and T are checked
// against inputs.limits (coder.h DecodeLimits) before the coder runs. The
// coder is found by the header's coder id in `registry` and configured from
// the recorded parameters. The result's metadata: source = name_for_errors,
// fps from the header. Checks that the coder's output agrees with the
// header's V, F, T. inputs.partial asks for a partial decode of a scalable
// stream (coder.h DecodeInputs).
StatusOr<Animation> Decode(std::span<const uint8_t> bytes, const std::string& name_for_errors,
                           const CoderRegistry& registry = CoderRegistry::Builtin(), const DecodeInputs& inputs = {});

// Parses the container only (no decoding): header, descriptor, chunk list,
// bytes per category. Fails like ParseStream, and if the header names no
// known coder.
StatusOr<StreamInfo> InspectStream(std::span<const uint8_t> bytes, const std::string& name_for_errors,
                                   const CoderRegistry& registry = CoderRegistry::Builtin());

}  // namespace famc
