// Hostile streams (issue 19, docs/hostile_input.md "Decoding limits"):
// small files whose header or payload claims a huge decoded size. Every one
// is made here from a valid stream of a registered coder, patched and
// serialized again with fresh CRCs (corruption.h PatchStream), and must end
// in a clear Status that starts with the stream's name, within 5 s and with
// the test process's peak memory under 500 MB: never a crash, a bad_alloc or
// a huge allocation. Each case names the finding it pins down.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <sys/resource.h>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/core/byte_io.h"
#include "codec/keyframe/connectivity_coder.h"
#include "codec/pipeline/pipeline.h"
#include "tests/codec/pipeline/pipeline_test_util.h"
#include "tests/conformance/conformance_registry.h"
#include "tests/conformance/corruption.h"
#include "tests/conformance/test_clip.h"

namespace famc {
namespace {

constexpr const char* kName = "hostile.famc";
constexpr int64_t k2p28 = int64_t{1} << 28;

// Peak resident memory of this process so far (each test case runs in a
// process of its own under ctest).
uint64_t PeakRssBytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;
}

// Runs `decode`, which must fail cleanly: a Status of `code` whose message
// starts with the stream's name, within 5 s and 500 MB.
void ExpectCleanRefusal(const std::function<Status()>& decode, StatusCode code) {
  const auto start = std::chrono::steady_clock::now();
  const Status s = decode();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(s.ToString());
  CHECK_FALSE(s.ok());
  CHECK(s.code() == code);
  CHECK(s.message().rfind(std::string(kName) + ": ", 0) == 0);
  CHECK(seconds < 5.0);
  CHECK(PeakRssBytes() < uint64_t{500} << 20);
}

Status DecodeStatus(const std::vector<uint8_t>& bytes, const DecodeInputs& inputs = {}) {
  return Decode(bytes, kName, testing::ConformanceRegistry(), inputs).status();
}

// The coder's own decoder, with no decoding limit in front of it.
Status CoderDecodeStatus(const Coder& coder, const std::vector<uint8_t>& bytes) {
  auto parsed = ParseStream(bytes, kName);
  if (!parsed.ok()) return parsed.status();
  return coder.Decode(*parsed).status();
}

DecodeInputs AtTheCeiling() {
  DecodeInputs in;
  in.limits.max_vertex_frames = kMaxStreamVertexFrames;
  return in;
}

const Animation& Clip() {
  static const Animation clip = testing::ConformanceClip();
  return clip;
}

std::vector<uint8_t> ClipStream(const Coder& coder) {
  auto enc = Encode(Clip(), coder);
  REQUIRE(enc.ok());
  return enc->bytes;
}

// A one-frame stream: the chunks of frames 1..F-1 dropped, V and T patched,
// and T written into the connectivity payload too (its leading varint, in
// every coder's but none's raw triangles), so that the two agree.
std::vector<uint8_t> OneFrame(const std::vector<uint8_t>& bytes, int64_t v, int64_t t) {
  return testing::PatchStream(bytes, [&](StreamHeader& h, std::vector<Chunk>& chunks) {
    h.num_vertices = static_cast<int32_t>(v);
    h.num_frames = 1;
    h.num_triangles = static_cast<int32_t>(t);
    std::erase_if(chunks,
                  [](const Chunk& c) { return c.type == ChunkType::kResidual || c.type == ChunkType::kRawPositions; });
    for (Chunk& c : chunks) {
      if (c.type != ChunkType::kConnectivity || h.coder_name == "none") continue;
      ByteReader r(c.payload, "connectivity");
      uint64_t count = 0;
      REQUIRE(r.GetVarint(&count).ok());
      ByteWriter w;
      w.PutVarint(static_cast<uint64_t>(t));
      w.PutBytes(std::span<const uint8_t>(c.payload).subspan(r.position()));
      c.payload = w.Take();
    }
  });
}

// A zstd frame of `size` copies of `value` made of RLE blocks (4 bytes per
// 128 KiB: zstd's densest form), with its content size in the header.
std::vector<uint8_t> ZstdRleFrame(uint64_t size, uint8_t value) {
  ByteWriter w;
  w.PutU32LE(0xFD2FB528u);  // magic
  w.PutU8(0xE0);            // 8-byte content size, single segment, no checksum
  w.PutU64LE(size);
  constexpr uint64_t kBlock = 128 * 1024;
  uint64_t left = size;
  do {
    const uint64_t n = std::min(left, kBlock);
    left -= n;
    const uint32_t header = (left == 0 ? 1u : 0u) | (1u << 1) | static_cast<uint32_t>(n << 3);
    for (int i = 0; i < 3; ++i) w.PutU8(static_cast<uint8_t>(header >> (8 * i)));
    w.PutU8(value);
  } while (left > 0);
  return w.Take();
}

}  // namespace

TEST_CASE("hostile streams: a header above the decoding limit is refused before any coder runs", "[conformance]") {
  // The counts of the findings: connectivity V = 2^28, T = 2^31 - 1; V = 1,
  // F = 2^28 (every FAMC coder allocated its barycenters first); draco
  // V = 2^20, F = 256; kg-pca F = 4.2 M (V = 64, no components); quant-zstd
  // V = F = 16384.
  struct Counts {
    int64_t v, f, t;
  };
  const Counts kHostile[] = {{k2p28, 12, (int64_t{1} << 31) - 1},
                             {1, k2p28, 0},
                             {int64_t{1} << 20, 256, 372},
                             {64, 4194304, 372},
                             {16384, 16384, 0}};
  for (const std::string& name : testing::ConformanceRegistry().Names()) {
    const std::vector<uint8_t> valid = ClipStream(*testing::ConfiguredCoder(name));
    for (const Counts& c : kHostile) {
      INFO("coder " << name << ": V " << c.v << ", F " << c.f << ", T " << c.t);
      const std::vector<uint8_t> bytes = testing::PatchStream(valid, [&](StreamHeader& h, std::vector<Chunk>&) {
        h.num_vertices = static_cast<int32_t>(c.v);
        h.num_frames = static_cast<int32_t>(c.f);
        h.num_triangles = static_cast<int32_t>(c.t);
      });
      ExpectCleanRefusal([&] { return DecodeStatus(bytes); }, StatusCode::kInvalidArgument);
      const Status s = DecodeStatus(bytes);
      CHECK_THAT(s.message(),
                 Catch::Contains("above the decoding limit of 33554432") && Catch::Contains("--max-vertex-frames"));
    }
  }
}

TEST_CASE("hostile streams: every coder checks the connectivity's and frame 0's counts against their bytes",
          "[conformance]") {
  for (const std::string& name : testing::ConformanceRegistry().Names()) {
    const std::unique_ptr<Coder> coder = testing::ConfiguredCoder(name);
    const std::vector<uint8_t> valid = ClipStream(*coder);
    INFO("coder " << name);
    // V = 2^28, T = 2^31 - 1: the triangles once asked 24 GiB of every
    // coder. T is above any limit, so the coder's own check is reached only
    // without the pipeline in front of it.
    const std::vector<uint8_t> triangles = OneFrame(valid, k2p28, (int64_t{1} << 31) - 1);
    ExpectCleanRefusal([&] { return CoderDecodeStatus(*coder, triangles); }, StatusCode::kCorruptStream);
    ExpectCleanRefusal([&] { return DecodeStatus(triangles, AtTheCeiling()); }, StatusCode::kInvalidArgument);
    // V = 2^28 with the clip's triangles: frame 0's decoder (keyframe_shared
    // for the FAMC coders) once allocated for 2^28 vertices; the limit
    // raised to its ceiling lets the stream through to the coder.
    const std::vector<uint8_t> vertices = OneFrame(valid, k2p28, Clip().num_triangles());
    ExpectCleanRefusal([&] { return DecodeStatus(vertices, AtTheCeiling()); }, StatusCode::kCorruptStream);
  }
}

TEST_CASE("hostile streams: 2^18 frames declared in a small stream are checked or decoded within the limit",
          "[conformance]") {
  // V = 16, F = 2^18 (4 M positions, under the default limit): a coder whose
  // payload pays for every frame refuses the stream from its size; one whose
  // frames may legitimately cost nothing (kg-pca without components, below)
  // decodes it, in bounded time and memory.
  const Animation small = testing::MakeTestAnimation(12, 16);
  for (const std::string& name : testing::ConformanceRegistry().Names()) {
    INFO("coder " << name);
    auto enc = Encode(small, *testing::ConfiguredCoder(name));
    INFO(enc.status().ToString());
    REQUIRE(enc.ok());
    const std::vector<uint8_t> bytes =
        testing::PatchStream(enc->bytes, [](StreamHeader& h, std::vector<Chunk>&) { h.num_frames = int32_t{1} << 18; });
    const auto start = std::chrono::steady_clock::now();
    auto dec = Decode(bytes, kName, testing::ConformanceRegistry());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!dec.ok()) {
      INFO(dec.status().ToString());
      CHECK(dec.status().code() == StatusCode::kCorruptStream);
      CHECK(dec.status().message().rfind(std::string(kName) + ": ", 0) == 0);
    } else {
      CHECK(dec->num_frames() == int32_t{1} << 18);
      CHECK(dec->positions().allFinite());
    }
    CHECK(seconds < 5.0);
    CHECK(PeakRssBytes() < uint64_t{500} << 20);
  }
}

TEST_CASE("hostile streams: kg-pca without components decodes 2^18 declared frames within the limit", "[conformance]") {
  // A still sequence leaves kg-pca no component at all: its frames cost no
  // byte, so a patched F is a valid stream, and only the decoding limit
  // bounds it (2^18 x 16 vertices: 100 MB of positions).
  Animation still = testing::MakeTestAnimation(12, 16);
  for (int f = 1; f < 12; ++f) still.mutable_positions().row(f) = still.positions().row(0);
  auto enc = Encode(still, *testing::ConfiguredCoder("kg-pca"));
  REQUIRE(enc.ok());
  const std::vector<uint8_t> bytes =
      testing::PatchStream(enc->bytes, [](StreamHeader& h, std::vector<Chunk>&) { h.num_frames = int32_t{1} << 18; });
  const auto start = std::chrono::steady_clock::now();
  auto dec = Decode(bytes, kName, testing::ConformanceRegistry());
  REQUIRE(dec.ok());
  CHECK(dec->num_frames() == int32_t{1} << 18);
  CHECK(dec->positions().row((1 << 18) - 1) == dec->positions().row(1));
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 5.0);
  CHECK(PeakRssBytes() < uint64_t{500} << 20);
  // Above the limit the same stream is refused from its header.
  const std::vector<uint8_t> bomb =
      testing::PatchStream(enc->bytes, [](StreamHeader& h, std::vector<Chunk>&) { h.num_frames = 4194304; });
  ExpectCleanRefusal([&] { return DecodeStatus(bomb); }, StatusCode::kInvalidArgument);
}

TEST_CASE("hostile streams: a Draco buffer's own point count is checked before libdraco runs", "[conformance]") {
  // A 3 KB stream whose frame-0 Draco buffer claimed 100 million points
  // spent 28 s and 2.7 GB inside libdraco; 2^31 - 1 asked 8 GiB.
  const std::unique_ptr<Coder> coder = testing::ConfiguredCoder("draco");
  const std::vector<uint8_t> valid = ClipStream(*coder);
  for (const uint32_t points : {100000000u, 2147483647u, 0u, 191u}) {
    for (const ChunkType where : {ChunkType::kFrame0, ChunkType::kResidual}) {
      INFO(points << " points in the " << ChunkTypeName(where) << " chunk");
      const std::vector<uint8_t> bytes = testing::PatchStream(valid, [&](StreamHeader&, std::vector<Chunk>& chunks) {
        for (Chunk& c : chunks) {
          if (c.type != where) continue;
          // The residual starts with frame 1's length (a varint of 1 or 2 bytes).
          const size_t at = where == ChunkType::kFrame0 ? 0 : (c.payload[0] & 0x80 ? 2 : 1);
          for (int i = 0; i < 4; ++i) c.payload[at + 11 + i] = static_cast<uint8_t>(points >> (8 * i));
        }
      });
      ExpectCleanRefusal([&] { return DecodeStatus(bytes); }, StatusCode::kCorruptStream);
      CHECK_THAT(DecodeStatus(bytes).message(), Catch::Contains("declares " + std::to_string(int32_t(points)) +
                                                                " points, the stream header 192 vertices"));
    }
  }
  // A buffer that is not the layout our encoder writes (another method, a
  // metadata flag, another attribute) is refused by name, not handed over.
  for (const size_t byte : {size_t{8}, size_t{9}, size_t{19}}) {
    INFO("byte " << byte);
    const std::vector<uint8_t> bytes = testing::PatchStream(valid, [&](StreamHeader&, std::vector<Chunk>& chunks) {
      for (Chunk& c : chunks)
        if (c.type == ChunkType::kFrame0) c.payload[byte] ^= 1;
    });
    ExpectCleanRefusal([&] { return DecodeStatus(bytes); }, StatusCode::kCorruptStream);
  }
}

TEST_CASE("hostile streams: 25 KB of zstd zeros declaring V = F = 16384 is refused by the decoding limit",
          "[conformance]") {
  // The finding (27 KB): 36 s and 3.9 GB, then exit 1. A static sequence is
  // a few zstd blocks of zeros (zstd expands up to 32768-fold), so only the
  // limit can stop it; at a size under the limit the same stream decodes.
  const std::unique_ptr<Coder> coder = testing::ConfiguredCoder("quant-zstd");
  const std::vector<uint8_t> valid = ClipStream(*coder);
  auto make = [&](int32_t v, int32_t f) {
    return testing::PatchStream(valid, [&](StreamHeader& h, std::vector<Chunk>& chunks) {
      h.num_vertices = v;
      h.num_frames = f;
      h.num_triangles = 0;
      for (Chunk& c : chunks) {
        if (c.type == ChunkType::kConnectivity) c.payload = EncodeConnectivity(TriangleMatrix(0, 3));
        if (c.type == ChunkType::kFrame0) {
          ByteWriter w;
          for (int i = 0; i < 6; ++i) w.PutF64LE(i < 3 ? 0.0 : 1.0);  // the grid box
          w.PutU8(0);                                                 // frame-major
          w.PutU8(1);                                                 // 1-byte values
          w.PutBytes(ZstdRleFrame(3 * static_cast<uint64_t>(v), 0));
          c.payload = w.Take();
        }
        if (c.type == ChunkType::kResidual) {
          ByteWriter w;
          w.PutU8(0);
          w.PutU8(1);
          w.PutBytes(ZstdRleFrame(3 * static_cast<uint64_t>(v) * static_cast<uint64_t>(f - 1), 0));
          c.payload = w.Take();
        }
      }
    });
  };
  const std::vector<uint8_t> bomb = make(16384, 16384);
  CHECK(bomb.size() < 26000);
  ExpectCleanRefusal([&] { return DecodeStatus(bomb); }, StatusCode::kInvalidArgument);
  auto still = Decode(make(1024, 1024), kName, testing::ConformanceRegistry());
  REQUIRE(still.ok());
  CHECK(still->positions().isZero());
}

}  // namespace famc
