#include "codec/baselines/quant_zstd_shared.h"

#include <algorithm>

#include <zstd.h>

#include "codec/baselines/baseline_stream.h"

namespace famc {
namespace {

// Index of value (r, v, c) inside the plane of axis c for a given order.
size_t PlaneIndex(PlaneOrder order, int r, int v, int rows, int vertices) {
  return order == PlaneOrder::kFrameMajor ? static_cast<size_t>(r) * vertices + v : static_cast<size_t>(v) * rows + r;
}

std::vector<uint8_t> Planes(std::span<const uint32_t> values, int rows, int vertices, int width, PlaneOrder order) {
  const size_t n = static_cast<size_t>(rows) * vertices;
  std::vector<uint8_t> raw(3 * width * n);
  for (int r = 0; r < rows; ++r)
    for (int v = 0; v < vertices; ++v)
      for (int c = 0; c < 3; ++c) {
        const uint32_t x = values[(static_cast<size_t>(r) * vertices + v) * 3 + c];
        const size_t at = PlaneIndex(order, r, v, rows, vertices);
        for (int b = 0; b < width; ++b)
          raw[(static_cast<size_t>(c) * width + b) * n + at] = static_cast<uint8_t>(x >> (8 * b));
      }
  return raw;
}

std::vector<uint8_t> Compress(std::span<const uint8_t> raw, int level) {
  std::vector<uint8_t> out(ZSTD_compressBound(raw.size()));
  const size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), level);
  // The bound makes ZSTD_compress infallible for a valid level (Validate()).
  out.resize(ZSTD_isError(n) ? 0 : n);
  return out;
}

}  // namespace

Status QuantZstdOptions::Validate() const {
  RETURN_IF_ERROR(CheckBaselineRange("quant-zstd", "q", q, kQuantZstdMinBits, kQuantZstdMaxBits));
  return CheckBaselineRange("quant-zstd", "level", level, kQuantZstdMinLevel, kQuantZstdMaxLevel);
}

std::vector<uint8_t> EncodePlaneBlock(std::span<const uint32_t> values, int rows, int vertices, int level) {
  const uint32_t largest = values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  int width = 1;
  while (width < 4 && (largest >> (8 * width)) != 0) ++width;
  std::vector<uint8_t> best;
  for (PlaneOrder order : {PlaneOrder::kFrameMajor, PlaneOrder::kVertexMajor}) {
    std::vector<uint8_t> block = {static_cast<uint8_t>(order), static_cast<uint8_t>(width)};
    const std::vector<uint8_t> z = Compress(Planes(values, rows, vertices, width, order), level);
    block.insert(block.end(), z.begin(), z.end());
    if (best.empty() || block.size() < best.size()) best = std::move(block);
    if (rows == 1) break;  // one row: both orders are the same bytes
  }
  return best;
}

StatusOr<std::vector<uint32_t>> DecodePlaneBlock(std::span<const uint8_t> bytes, int rows, int vertices, uint32_t limit,
                                                 const std::string& where) {
  if (bytes.size() < 2)
    return CorruptStreamError(where + ": plane block of " + std::to_string(bytes.size()) + " bytes, needs at least 2");
  const uint8_t order_byte = bytes[0], width = bytes[1];
  if (order_byte > 1)
    return CorruptStreamError(where + ": at byte 0: unknown value order " + std::to_string(order_byte));
  if (width < 1 || width > 4)
    return CorruptStreamError(where + ": at byte 1: value width " + std::to_string(width) + " outside [1, 4]");
  const PlaneOrder order = static_cast<PlaneOrder>(order_byte);
  const std::span<const uint8_t> frame = bytes.subspan(2);
  const size_t n = static_cast<size_t>(rows) * vertices;
  const uint64_t expected = uint64_t{3} * width * n;
  // zstd expands at most 32768-fold (a 4-byte RLE block holds 128 KiB): a
  // larger declared size can only come from a hostile header.
  const unsigned long long declared = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR || declared == ZSTD_CONTENTSIZE_UNKNOWN || declared != expected ||
      expected > 32768ull * frame.size() + 64)
    return CorruptStreamError(where + ": at byte 2: zstd frame does not declare the expected " +
                              std::to_string(expected) + " bytes (" + std::to_string(rows) + " rows x " +
                              std::to_string(vertices) + " vertices x 3 x " + std::to_string(width) + ")");
  if (ZSTD_findFrameCompressedSize(frame.data(), frame.size()) != frame.size())
    return CorruptStreamError(where + ": at byte 2: the zstd frame does not fill the chunk's " +
                              std::to_string(frame.size()) + " bytes");
  std::vector<uint8_t> raw(expected);
  const size_t got = ZSTD_decompress(raw.data(), raw.size(), frame.data(), frame.size());
  if (ZSTD_isError(got) || got != expected)
    return CorruptStreamError(where + ": zstd: " +
                              (ZSTD_isError(got)
                                   ? std::string(ZSTD_getErrorName(got))
                                   : std::to_string(got) + " bytes instead of " + std::to_string(expected)));
  std::vector<uint32_t> values(3 * n);
  for (int r = 0; r < rows; ++r)
    for (int v = 0; v < vertices; ++v)
      for (int c = 0; c < 3; ++c) {
        const size_t at = PlaneIndex(order, r, v, rows, vertices);
        uint32_t x = 0;
        for (int b = 0; b < width; ++b)
          x |= static_cast<uint32_t>(raw[(static_cast<size_t>(c) * width + b) * n + at]) << (8 * b);
        if (x >= limit)
          return CorruptStreamError(where + ": row " + std::to_string(r) + ", vertex " + std::to_string(v) + ", axis " +
                                    std::to_string(c) + ": value " + std::to_string(x) + " outside [0, " +
                                    std::to_string(limit) + ")");
        values[(static_cast<size_t>(r) * vertices + v) * 3 + c] = x;
      }
  return values;
}

}  // namespace famc
