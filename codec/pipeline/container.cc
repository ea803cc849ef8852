#include "codec/pipeline/container.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "codec/core/byte_io.h"
#include "codec/core/crc32.h"
#include "codec/mesh/animation.h"  // kMaxFps

namespace famc {
namespace {

constexpr size_t kPreambleBytes = 10;  // magic (4) + version (2) + H (4)
constexpr uint32_t kMaxCount = static_cast<uint32_t>(std::numeric_limits<int32_t>::max());
// Longest coder name / parameter key / value accepted, in bytes.
constexpr size_t kMaxTextBytes = 256;

Status CheckHeaderRanges(const StreamHeader& h) {
  if (h.num_vertices < 1) return InvalidArgumentError("stream header: V must be >= 1");
  if (h.num_frames < 1) return InvalidArgumentError("stream header: F must be >= 1");
  if (h.num_triangles < 0) return InvalidArgumentError("stream header: T must be >= 0");
  if (!std::isfinite(h.fps) || h.fps <= 0 || h.fps > kMaxFps)
    return InvalidArgumentError("stream header: fps " + std::to_string(h.fps) + " is outside (0, " +
                                std::to_string(kMaxFps) + "]");
  if (!IsKnownCoderId(static_cast<uint8_t>(h.coder_id))) return InvalidArgumentError("stream header: unknown coder id");
  if (h.coder_name.empty() || h.coder_name.size() > kMaxTextBytes)
    return InvalidArgumentError("stream header: coder name must have 1.." + std::to_string(kMaxTextBytes) + " bytes");
  for (const auto& p : h.coder_params) {
    if (p.key.empty() || p.key.size() > kMaxTextBytes || p.value.size() > kMaxTextBytes)
      return InvalidArgumentError("stream header: coder parameter '" + p.key + "': key or value length out of range");
  }
  return Status::Ok();
}

}  // namespace

std::string ParsedStream::Where(const ParsedChunk& chunk) const {
  return name + ": chunk " + std::to_string(chunk.index) + " (" + ChunkTypeName(chunk.type) + ") at byte " +
         std::to_string(chunk.offset);
}

StatusOr<std::vector<uint8_t>> SerializeStream(const StreamHeader& header, const std::vector<Chunk>& chunks) {
  RETURN_IF_ERROR(CheckHeaderRanges(header));
  ByteWriter body;
  body.PutU32LE(static_cast<uint32_t>(header.num_vertices));
  body.PutU32LE(static_cast<uint32_t>(header.num_frames));
  body.PutU32LE(static_cast<uint32_t>(header.num_triangles));
  body.PutF64LE(header.fps);
  body.PutU8(static_cast<uint8_t>(header.coder_id));
  body.PutString(header.coder_name);
  body.PutVarint(header.coder_params.size());
  for (const auto& p : header.coder_params) {
    body.PutString(p.key);
    body.PutString(p.value);
  }
  body.PutVarint(chunks.size());
  if (body.size() > kMaxHeaderBody) return InvalidArgumentError("stream header: too large");

  ByteWriter head;
  for (uint8_t m : kStreamMagic) head.PutU8(m);
  head.PutU16LE(kFormatVersion);
  head.PutU32LE(static_cast<uint32_t>(body.size()));
  head.PutBytes(body.bytes());
  head.PutU32LE(Crc32(head.bytes()));

  // Sized once up front: payloads can be tens of MB (none coder), and growing
  // the buffer chunk by chunk would copy them again.
  size_t total = head.size();
  for (const Chunk& c : chunks) total += kChunkFramingBytes + c.payload.size();
  std::vector<uint8_t> out;
  out.reserve(total);
  out.insert(out.end(), head.bytes().begin(), head.bytes().end());
  auto put_u32 = [&out](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  for (size_t i = 0; i < chunks.size(); ++i) {
    const Chunk& c = chunks[i];
    if (!IsKnownChunkType(static_cast<uint8_t>(c.type)))
      return InvalidArgumentError("chunk " + std::to_string(i) + ": unknown chunk type");
    if (c.payload.size() > std::numeric_limits<uint32_t>::max())
      return InvalidArgumentError("chunk " + std::to_string(i) + " (" + ChunkTypeName(c.type) +
                                  "): payload longer than 4 GiB");
    const size_t start = out.size();
    out.push_back(static_cast<uint8_t>(c.type));
    put_u32(static_cast<uint32_t>(c.payload.size()));
    out.insert(out.end(), c.payload.begin(), c.payload.end());
    put_u32(Crc32(std::span<const uint8_t>(out.data() + start, out.size() - start)));
  }
  return out;
}

StatusOr<ParsedStream> ParseStream(std::span<const uint8_t> bytes, const std::string& name) {
  ParsedStream s;
  s.name = name;
  s.total_bytes = bytes.size();
  ByteReader r(bytes, name);

  // Magic first, so that a non-famc file says so rather than "bad CRC".
  std::span<const uint8_t> magic;
  if (bytes.size() < sizeof(kStreamMagic) || std::memcmp(bytes.data(), kStreamMagic, sizeof(kStreamMagic)) != 0) {
    return CorruptStreamError(name + ": at byte 0: bad magic (not a famc stream)");
  }
  RETURN_IF_ERROR(r.GetSpan(sizeof(kStreamMagic), &magic));
  uint16_t version;
  RETURN_IF_ERROR(r.GetU16LE(&version));
  if (version != kFormatVersion) {
    return UnsupportedVersionError(name + ": at byte 4: format version " + std::to_string(version) +
                                   " (this build reads version " + std::to_string(kFormatVersion) + ")");
  }
  s.header.format_version = version;
  uint32_t body_len;
  RETURN_IF_ERROR(r.GetU32LE(&body_len));
  if (body_len > kMaxHeaderBody)
    return r.Error("header length " + std::to_string(body_len) + " exceeds " + std::to_string(kMaxHeaderBody));
  std::span<const uint8_t> body;
  RETURN_IF_ERROR(r.GetSpan(body_len, &body));
  uint32_t stored_crc;
  RETURN_IF_ERROR(r.GetU32LE(&stored_crc));
  if (Crc32(bytes.first(kPreambleBytes + body_len)) != stored_crc)
    return CorruptStreamError(name + ": at byte " + std::to_string(kPreambleBytes + body_len) +
                              ": header CRC mismatch");
  s.header_bytes = r.position();

  // The header body, read through its own bounded reader.
  ByteReader h(body, name + ": header");
  StreamHeader& hd = s.header;
  uint32_t v, f, t;
  RETURN_IF_ERROR(h.GetU32LE(&v));
  RETURN_IF_ERROR(h.GetU32LE(&f));
  RETURN_IF_ERROR(h.GetU32LE(&t));
  if (v < 1 || v > kMaxCount) return h.Error("vertex count " + std::to_string(v) + " out of range");
  if (f < 1 || f > kMaxCount) return h.Error("frame count " + std::to_string(f) + " out of range");
  if (t > kMaxCount) return h.Error("triangle count " + std::to_string(t) + " out of range");
  hd.num_vertices = static_cast<int32_t>(v);
  hd.num_frames = static_cast<int32_t>(f);
  hd.num_triangles = static_cast<int32_t>(t);
  RETURN_IF_ERROR(h.GetF64LE(&hd.fps));
  if (!std::isfinite(hd.fps) || hd.fps <= 0 || hd.fps > kMaxFps)
    return h.Error("fps " + std::to_string(hd.fps) + " is outside (0, 1e6] (kMaxFps)");
  uint8_t coder;
  RETURN_IF_ERROR(h.GetU8(&coder));
  if (!IsKnownCoderId(coder)) return h.Error("unknown coder id " + std::to_string(coder));
  hd.coder_id = static_cast<CoderId>(coder);
  RETURN_IF_ERROR(h.GetString(&hd.coder_name, kMaxTextBytes));
  uint64_t num_params;
  RETURN_IF_ERROR(h.GetVarint(&num_params));
  // Each parameter takes at least 2 bytes (two length varints).
  if (num_params > h.remaining() / 2)
    return h.Error("parameter count " + std::to_string(num_params) + " exceeds the header");
  for (uint64_t i = 0; i < num_params; ++i) {
    CoderParamValue p;
    RETURN_IF_ERROR(h.GetString(&p.key, kMaxTextBytes));
    RETURN_IF_ERROR(h.GetString(&p.value, kMaxTextBytes));
    if (p.key.empty()) return h.Error("empty coder parameter key");
    hd.coder_params.push_back(std::move(p));
  }
  uint64_t num_chunks;
  RETURN_IF_ERROR(h.GetVarint(&num_chunks));
  if (!h.AtEnd()) return h.Error(std::to_string(h.remaining()) + " unread header bytes");
  if (num_chunks > r.remaining() / kChunkFramingBytes)
    return r.Error("chunk count " + std::to_string(num_chunks) + " does not fit in the " +
                   std::to_string(r.remaining()) + " bytes left");

  s.chunks.reserve(static_cast<size_t>(num_chunks));
  for (uint64_t i = 0; i < num_chunks; ++i) {
    const size_t start = r.position();
    const std::string where = "chunk " + std::to_string(i);
    uint8_t type;
    uint32_t len;
    if (!r.GetU8(&type).ok() || !r.GetU32LE(&len).ok()) return r.Error(where + ": truncated chunk framing");
    if (len > r.remaining() || r.remaining() - len < 4)
      return CorruptStreamError(name + ": at byte " + std::to_string(start) + ": " + where + ": payload length " +
                                std::to_string(len) + " exceeds the " + std::to_string(r.remaining()) + " bytes left");
    ParsedChunk c;
    c.index = static_cast<size_t>(i);
    c.offset = start;
    RETURN_IF_ERROR(r.GetSpan(len, &c.payload));
    uint32_t crc;
    RETURN_IF_ERROR(r.GetU32LE(&crc));
    // CRC before the type check: a flipped type byte reads as corruption.
    if (Crc32(bytes.subspan(start, 5 + static_cast<size_t>(len))) != crc)
      return CorruptStreamError(
          name + ": at byte " + std::to_string(start) + ": " + where + " (" +
          (IsKnownChunkType(type) ? ChunkTypeName(static_cast<ChunkType>(type)) : "type " + std::to_string(type)) +
          "): CRC mismatch");
    if (!IsKnownChunkType(type))
      return CorruptStreamError(name + ": at byte " + std::to_string(start) + ": " + where + ": unknown chunk type " +
                                std::to_string(type));
    c.type = static_cast<ChunkType>(type);
    s.chunks.push_back(c);
  }
  if (!r.AtEnd()) return r.Error(std::to_string(r.remaining()) + " trailing bytes after the last chunk");
  return s;
}

StreamBytes CountStreamBytes(const ParsedStream& stream) {
  StreamBytes b;
  auto add = [&](RateCategory c, uint64_t n) { b.by_category[static_cast<size_t>(c)] += n; };
  add(RateCategory::kHeader, stream.header_bytes);
  for (const ParsedChunk& c : stream.chunks) {
    add(RateCategory::kHeader, kChunkFramingBytes);
    add(ChunkRateCategory(c.type), c.payload.size());
  }
  return b;
}

Status CheckChunkTypes(const ParsedStream& stream, std::span<const ChunkType> allowed) {
  bool seen[kChunkTypeEnd] = {};
  for (const ParsedChunk& c : stream.chunks) {
    bool ok = false;
    for (ChunkType a : allowed) ok = ok || a == c.type;
    if (!ok)
      return CorruptStreamError(stream.Where(c) + ": chunk type not used by coder '" + stream.header.coder_name + "'");
    const auto t = static_cast<uint8_t>(c.type);
    if (seen[t]) return CorruptStreamError(stream.Where(c) + ": duplicate chunk");
    seen[t] = true;
  }
  return Status::Ok();
}

StatusOr<const ParsedChunk*> FindChunk(const ParsedStream& stream, ChunkType type, bool required) {
  const ParsedChunk* found = nullptr;
  for (const ParsedChunk& c : stream.chunks) {
    if (c.type != type) continue;
    if (found) return CorruptStreamError(stream.Where(c) + ": duplicate chunk");
    found = &c;
  }
  if (!found && required) return CorruptStreamError(stream.name + ": missing " + ChunkTypeName(type) + " chunk");
  return found;
}

void RefreshStreamCrcs(std::span<uint8_t> stream) {
  auto u32_at = [&](size_t at) {
    uint32_t v = 0;
    ByteReader r(std::span<const uint8_t>(stream).subspan(at, 4), "");
    r.GetU32LE(&v).IgnoreError();  // callers check that 4 bytes are there
    return v;
  };
  auto put_crc = [&](size_t at, std::span<const uint8_t> covered) {
    ByteWriter w;
    w.PutU32LE(Crc32(covered));
    std::memcpy(stream.data() + at, w.bytes().data(), 4);
  };
  if (stream.size() < kPreambleBytes) return;
  uint64_t at = kPreambleBytes + uint64_t{u32_at(kPreambleBytes - 4)};
  if (at + 4 > stream.size()) return;
  put_crc(at, stream.first(at));
  at += 4;
  while (at + 5 <= stream.size()) {  // type (1) + length (4) + payload + CRC (4)
    const uint64_t end = at + 5 + uint64_t{u32_at(at + 1)};
    if (end + 4 > stream.size()) return;
    put_crc(end, stream.subspan(at, end - at));
    at = end + 4;
  }
}

}  // namespace famc
