// Helpers shared by the libFuzzer targets of this folder (docs/fuzzing.md).
//
// A target must never crash, hang or allocate without bound on any input: a
// hostile input ends in a Status, which the target ignores. Findings are what
// the sanitizers, libFuzzer's -timeout and -rss_limit_mb/-malloc_limit_mb
// report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "codec/pipeline/coder.h"

namespace famc::fuzz {

// The decoding limit of the stream targets: 2^16 vertex-frames instead of the
// default 2^25 (codec/pipeline/coder.h DecodeLimits). The limit is what makes
// a header's V, F and T claims bounded where the format does not pay for them
// in bytes; at the default, an accepted stream may legitimately take longer
// than the 5-s timeout to decode under the sanitizers. The same code paths are
// fuzzed, with the limit the fuzzer can afford.
inline famc::DecodeInputs FuzzDecodeInputs() {
  famc::DecodeInputs inputs;
  inputs.limits.max_vertex_frames = int64_t{1} << 16;
  return inputs;
}

inline std::span<const uint8_t> Bytes(const uint8_t* data, size_t size) { return {data, size}; }
inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A private folder under /dev/shm (or $TMPDIR) for the targets whose parser
// reads files (OBJ sequences, partition files), removed at exit. Created on
// first use; aborts if it cannot be created (the harness is broken then).
const std::string& ScratchDir();

// Replaces the folder's content by `files` (name -> bytes).
void WriteScratchFile(const std::string& name, std::string_view bytes);
void ClearScratchDir();

}  // namespace famc::fuzz
