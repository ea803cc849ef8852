// The one corruption check every coder's decoder goes through: truncations
// of the whole stream (the container must refuse them), then truncations and
// byte flips inside each chunk payload with the container bypassed (so the
// chunk decoders themselves see them). No crash, no non-finite output; a
// truncated payload is an error naming the stream (kCorruptStream); most
// flips are caught (arithmetic-coded payloads can decode a flip into another
// valid stream).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"

namespace famc::testing {

// `bytes` (a valid stream) with `patch` applied to its header and to copies
// of its chunks, serialized again with fresh CRCs: only the decoders can
// then tell that something is wrong, as with a hand-made hostile file.
inline std::vector<uint8_t> PatchStream(const std::vector<uint8_t>& bytes,
                                        const std::function<void(StreamHeader&, std::vector<Chunk>&)>& patch) {
  auto parsed = ParseStream(bytes, "valid.famc");
  REQUIRE(parsed.ok());
  StreamHeader header = parsed->header;
  std::vector<Chunk> chunks;
  for (const ParsedChunk& c : parsed->chunks) chunks.push_back({c.type, {c.payload.begin(), c.payload.end()}});
  patch(header, chunks);
  auto out = SerializeStream(header, chunks);
  REQUIRE(out.ok());
  return std::move(out).value();
}

// `bytes`: a valid stream of `coder` (configured as its header says).
// flips_caught: the share of payload truncations and flips that must fail.
inline void ExpectCorruptionsRejected(const Coder& coder, const std::vector<uint8_t>& bytes,
                                      const CoderRegistry& registry, double flips_caught = 0.75) {
  for (size_t n = 0; n < bytes.size(); n += std::max<size_t>(7, bytes.size() / 64))
    REQUIRE_FALSE(Decode(std::span<const uint8_t>(bytes.data(), n), "cut.famc", registry).ok());
  auto parsed = ParseStream(bytes, "mem.famc");
  REQUIRE(parsed.ok());
  size_t trials = 0, errors = 0;
  for (size_t c = 0; c < parsed->chunks.size(); ++c) {
    INFO("chunk " << c);
    const std::vector<uint8_t> payload(parsed->chunks[c].payload.begin(), parsed->chunks[c].payload.end());
    ParsedStream s = *parsed;
    // Every byte of the first 6 (the payloads' fixed fields), then about 12
    // spread over the rest: cheap under ASan.
    const size_t stride = std::max<size_t>(1, payload.size() / 12);
    auto next = [&](size_t n) { return n < 6 ? n + 1 : n + stride; };
    for (size_t n = 0; n < payload.size(); n = next(n)) {
      s.chunks[c].payload = std::span<const uint8_t>(payload.data(), n);
      auto d = coder.Decode(s);
      ++trials;
      if (!d.ok()) {
        ++errors;
        CHECK(d.status().code() == StatusCode::kCorruptStream);
        CHECK(d.status().message().find("mem.famc") != std::string::npos);
      } else {
        CHECK(d->positions().allFinite());
      }
    }
    for (size_t i = 0; i < payload.size(); i = next(i)) {
      std::vector<uint8_t> bad = payload;
      bad[i] ^= 0x5A;
      s.chunks[c].payload = bad;
      auto d = coder.Decode(s);
      ++trials;
      if (!d.ok())
        ++errors;
      else
        CHECK(d->positions().allFinite());
    }
  }
  CHECK(static_cast<double>(errors) >= flips_caught * static_cast<double>(trials));
}

}  // namespace famc::testing
