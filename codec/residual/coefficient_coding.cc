#include "codec/residual/coefficient_coding.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/binarization.h"
#include "codec/residual/lifting_transform.h"

namespace famc {
namespace {

// Classes of the neighbourhood magnitude m = |(r-1, c)| + |(r, c-3)|: 0 for
// m = 0, else bit_width(m) capped, so big neighbours select contexts and a
// UEG order suited to big values.
constexpr int kNeighbourhoods = 8;

// |v| - 1 = q·2^b + r: q (typically 0..3) through 16 context-coded unary
// bins, an Exp-Golomb-0 escape beyond, r in b bypass bits. With b from the
// class's mean magnitude the contexts see the shape of the distribution at
// every rate, where a fixed unary cut-off would saturate at high rates.
UegConfig ConfigFor(int b) {
  UegConfig c;
  c.k = 0;
  c.cutoff = 16;
  c.prefix_contexts = 16;
  c.rice_bits = static_cast<uint32_t>(b);
  return c;
}

// Neighbourhood class of value (r, c) from the coded neighbours (r-1, c) (same
// band only), (r, c-3) (previous vertex) and (r, c-1) (previous coordinate of
// the same vertex).
template <class Block>
int Neighbourhood(const Block& b, const CoefficientBands& bands, Eigen::Index r, Eigen::Index c) {
  uint64_t m = 0;
  if (r > 0 && bands.band_of_row[static_cast<size_t>(r - 1)] == bands.band_of_row[static_cast<size_t>(r)])
    m += static_cast<uint64_t>(std::abs(int64_t{b(r - 1, c)}));
  if (c >= 3) m += static_cast<uint64_t>(std::abs(int64_t{b(r, c - 3)}));
  if (!bands.parent_of_row.empty()) {
    const int parent = bands.parent_of_row[static_cast<size_t>(r)];
    if (parent >= 0) m += static_cast<uint64_t>(std::abs(int64_t{b(parent, c)}));
  }
  // The other coordinates of the same vertex, when already coded.
  if (c % 3 != 0) m += static_cast<uint64_t>(std::abs(int64_t{b(r, c - 1)}));
  return std::min(kNeighbourhoods - 1, static_cast<int>(std::bit_width(m)));
}

}  // namespace

CoefficientBands DctBands(int n) {
  CoefficientBands b;
  b.band_of_row.resize(static_cast<size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) {
    b.band_of_row[static_cast<size_t>(k)] = static_cast<int>(std::bit_width(static_cast<unsigned>(k)));
    b.num_bands = std::max(b.num_bands, b.band_of_row[static_cast<size_t>(k)] + 1);
  }
  return b;
}

CoefficientBands LiftingBands(int n) {
  CoefficientBands b;
  b.band_of_row.resize(static_cast<size_t>(std::max(n, 0)));
  if (n < 1) return b;
  b.parent_of_row.assign(static_cast<size_t>(n), -1);
  const std::vector<LiftingSubband> subbands = LiftingSubbands(n);
  for (size_t i = 0; i < subbands.size(); ++i) {
    const LiftingSubband& s = subbands[i];
    for (int r = s.offset; r < s.offset + s.length; ++r) b.band_of_row[static_cast<size_t>(r)] = s.level;
    b.num_bands = std::max(b.num_bands, s.level + 1);
    if (i == 0) continue;  // the low band has no parent
    // Row order A_J, H_J, ..., H_1: the coarser band is the previous one.
    const LiftingSubband& coarser = subbands[i - 1];
    // H_J and A_J have the same time grid; H_j has twice H_{j+1}'s.
    for (int k = 0; k < s.length; ++k) {
      const int at = coarser.level == 0 ? k : k / 2;
      b.parent_of_row[static_cast<size_t>(s.offset + k)] = coarser.offset + std::min(at, coarser.length - 1);
    }
  }
  return b;
}

std::vector<uint8_t> EncodeCoefficients(const IntSignalBlock& block, const CoefficientBands& bands) {
  const int classes = bands.num_bands * 3 * kNeighbourhoods;
  // The order k of each class: a UEG-k suffix is cheapest when 2^k is near
  // the typical magnitude of the values that reach it.
  std::vector<double> sum(static_cast<size_t>(classes), 0.0);
  std::vector<double> count(static_cast<size_t>(classes), 0.0);
  for (Eigen::Index r = 0; r < block.rows(); ++r) {
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (Eigen::Index c = 0; c < block.cols(); ++c) {
      const int32_t v = block(r, c);
      if (v == 0) continue;
      const size_t cls = static_cast<size_t>((band * 3 + c % 3) * kNeighbourhoods + Neighbourhood(block, bands, r, c));
      sum[cls] += std::abs(static_cast<double>(v)) - 1.0;
      count[cls] += 1.0;
    }
  }
  std::vector<uint8_t> out;
  std::vector<UegConfig> configs;
  for (int i = 0; i < classes; ++i) {
    const double mean = count[static_cast<size_t>(i)] > 0 ? sum[static_cast<size_t>(i)] / count[static_cast<size_t>(i)] : 0.0;
    int k = mean > 2.0 ? static_cast<int>(std::floor(std::log2(mean))) - 1 : 0;
    k = std::clamp(k, 0, kMaxCoefficientOrder);
    out.push_back(static_cast<uint8_t>(k));
    configs.push_back(ConfigFor(k));
  }
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  ArithmeticEncoder enc(static_cast<size_t>(block.size() / 4 + 16));
  for (Eigen::Index r = 0; r < block.rows(); ++r) {
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (Eigen::Index c = 0; c < block.cols(); ++c) {
      const size_t cls = static_cast<size_t>((band * 3 + static_cast<int>(c % 3)) * kNeighbourhoods +
                                             Neighbourhood(block, bands, r, c));
      EncodeSigned(enc, ctx[cls], configs[cls], block(r, c));
    }
  }
  const std::vector<uint8_t> coded = enc.Finish();
  ByteWriter w;
  w.PutBytes(out);
  // The coded length, so a cut or padded payload is always detected (an
  // arithmetic stream's last bytes are not always needed to decode it).
  w.PutU32LE(static_cast<uint32_t>(coded.size()));
  w.PutBytes(coded);
  return w.Take();
}

Status DecodeCoefficients(std::span<const uint8_t> bytes, const CoefficientBands& bands,
                          const std::string& name, IntSignalBlock* out) {
  const int classes = bands.num_bands * 3 * kNeighbourhoods;
  if (bytes.size() < static_cast<size_t>(classes) + 4)
    return CorruptStreamError(name + ": coefficient payload has " + std::to_string(bytes.size()) +
                              " bytes, fewer than its " + std::to_string(classes) +
                              " order bytes and length");
  ByteReader reader(bytes, name);
  std::span<const uint8_t> splits, coded;
  uint32_t coded_size = 0;
  RETURN_IF_ERROR(reader.GetSpan(static_cast<size_t>(classes), &splits));
  RETURN_IF_ERROR(reader.GetU32LE(&coded_size));
  if (coded_size != reader.remaining())
    return CorruptStreamError(name + ": coefficient payload announces " + std::to_string(coded_size) +
                              " coded bytes, " + std::to_string(reader.remaining()) +
                              " follow (truncated or padded)");
  RETURN_IF_ERROR(reader.GetSpan(reader.remaining(), &coded));
  if (static_cast<size_t>(out->rows()) != bands.band_of_row.size())
    return InternalError(name + ": coefficient block has the wrong number of rows");
  std::vector<UegConfig> configs;
  for (int i = 0; i < classes; ++i) {
    const uint8_t split = splits[static_cast<size_t>(i)];
    if (split > kMaxCoefficientOrder)
      return CorruptStreamError(name + ": byte " + std::to_string(i) + ": Rice split " +
                                std::to_string(split) + " above " + std::to_string(kMaxCoefficientOrder));
    configs.push_back(ConfigFor(split));
  }
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  ArithmeticDecoder dec(coded, name);
  IntSignalBlock& b = *out;
  for (Eigen::Index r = 0; r < b.rows(); ++r) {
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      const size_t cls = static_cast<size_t>((band * 3 + static_cast<int>(c % 3)) * kNeighbourhoods +
                                             Neighbourhood(b, bands, r, c));
      b(r, c) = DecodeSigned(dec, ctx[cls], configs[cls]);
    }
    // A hostile stream can claim anything; stop early once it has run out
    // (bounded work either way, but this keeps fuzz loops fast).
    if (dec.overrun()) break;
  }
  return dec.Finish();
}

}  // namespace famc
