#include "codec/residual/coefficient_coding.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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


// Neighbourhood class of value (r, c) from the coded neighbours (r-1, c) (same
// band only), (r, c-3) (previous vertex) and (r, c-1) (previous coordinate of
// the same vertex).
template <class Block>
int Neighbourhood(const Block& b, const CoefficientBands& bands, Eigen::Index r, Eigen::Index c,
                  const CsrAdjacency* earlier) {
  uint64_t m = 0;
  if (r > 0 && bands.band_of_row[static_cast<size_t>(r - 1)] == bands.band_of_row[static_cast<size_t>(r)])
    m += static_cast<uint64_t>(std::abs(int64_t{b(r - 1, c)}));
  const int v = static_cast<int>(c / 3);
  if (earlier && earlier->degree(v) > 0) {
    // The mesh neighbours coded before v: their mean magnitude.
    uint64_t s = 0;
    for (int32_t u : earlier->of(v)) s += static_cast<uint64_t>(std::abs(int64_t{b(r, 3 * u + c % 3)}));
    m += (s + static_cast<uint64_t>(earlier->degree(v)) / 2) / static_cast<uint64_t>(earlier->degree(v));
  } else if (c >= 3) {
    m += static_cast<uint64_t>(std::abs(int64_t{b(r, c - 3)}));
  }
  if (!bands.parent_of_row.empty()) {
    const int parent = bands.parent_of_row[static_cast<size_t>(r)];
    if (parent >= 0) m += static_cast<uint64_t>(std::abs(int64_t{b(parent, c)}));
  }
  // The other coordinates of the same vertex, when already coded.
  if (c % 3 != 0) m += static_cast<uint64_t>(std::abs(int64_t{b(r, c - 1)}));
  return std::min(kNeighbourhoods - 1, static_cast<int>(std::bit_width(m)));
}

// Spatial prediction (coefficient_coding.h): weights k/4, k in [0, kMaxWeight].
constexpr int kMaxWeight = 4;

// v's neighbours u < v, the ones decoded before it (CSR, vertex order).
CsrAdjacency EarlierNeighbours(const CsrAdjacency& a) {
  CsrAdjacency e;
  e.offsets.assign(a.offsets.size(), 0);
  for (int v = 0; v < a.size(); ++v) {
    for (int32_t u : a.of(v))
      if (u < v) e.neighbours.push_back(u);
    e.offsets[static_cast<size_t>(v) + 1] = static_cast<int32_t>(e.neighbours.size());
  }
  return e;
}

// k·sum / (4·n), rounded to nearest, halves away from zero (exact integers).
int64_t Prediction(int64_t sum, int n, int k) {
  const int64_t num = sum * k, den = int64_t{4} * n;
  return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

// Sum of column 3u + j of `row` over the earlier neighbours u of v.
template <class Row>
int64_t NeighbourSum(const Row& row, const CsrAdjacency& earlier, int v, int j) {
  int64_t s = 0;
  for (int32_t u : earlier.of(v)) s += row[3 * static_cast<size_t>(u) + static_cast<size_t>(j)];
  return s;
}

// Visits every (row r, vertex v with earlier neighbours, coordinate j) in
// coding order and calls f(r, band, j, i = 3v + j, sum of column 3u + j of
// row r over v's earlier neighbours u, their count), reading `block` as it
// stands when f runs: an in-place inverse sees the neighbours it has
// already restored. f returns false to stop; then so does this.
template <class Block, class F>
bool ForEachPrediction(Block& block, const CoefficientBands& bands, const CsrAdjacency& earlier, F&& f) {
  for (Eigen::Index r = 0; r < block.rows(); ++r) {
    const int32_t* row = block.row(r).data();
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (int v = 0; v < earlier.size(); ++v) {
      const int n = earlier.degree(v);
      if (n == 0) continue;
      for (int j = 0; j < 3; ++j)
        if (!f(r, band, j, 3 * static_cast<Eigen::Index>(v) + j, NeighbourSum(row, earlier, v, j), n)) return false;
    }
  }
  return true;
}

// Chooses the weight of every (band, coordinate) and returns the block of
// differences, with the weights.
IntSignalBlock PredictSpatially(const IntSignalBlock& block, const CoefficientBands& bands,
                                const CsrAdjacency& earlier, std::vector<uint8_t>* weights) {
  const int groups = bands.num_bands * 3;
  // cost[g][k]: Σ bit_width(|difference|); overflow[g][k]: a difference leaves int32.
  std::vector<uint64_t> cost(static_cast<size_t>(groups) * (kMaxWeight + 1), 0);
  std::vector<char> overflow(cost.size(), 0);
  ForEachPrediction(block, bands, earlier, [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
    const int64_t x = block(r, i);
    const size_t g = static_cast<size_t>(band * 3 + j) * (kMaxWeight + 1);
    for (int k = 0; k <= kMaxWeight; ++k) {
      const int64_t d = x - Prediction(sum, n, k);
      if (d < INT32_MIN || d > INT32_MAX) overflow[g + static_cast<size_t>(k)] = 1;
      cost[g + static_cast<size_t>(k)] += static_cast<uint64_t>(std::bit_width(static_cast<uint64_t>(d < 0 ? -d : d)));
    }
    return true;
  });
  weights->assign(static_cast<size_t>(groups), 0);
  for (int g = 0; g < groups; ++g) {
    const size_t base = static_cast<size_t>(g) * (kMaxWeight + 1);
    int best = 0;
    for (int k = 1; k <= kMaxWeight; ++k)
      if (!overflow[base + static_cast<size_t>(k)] && cost[base + static_cast<size_t>(k)] < cost[base + static_cast<size_t>(best)]) best = k;
    (*weights)[static_cast<size_t>(g)] = static_cast<uint8_t>(best);
  }
  IntSignalBlock out = block;
  ForEachPrediction(block, bands, earlier, [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
    const int k = (*weights)[static_cast<size_t>(band * 3 + j)];
    out(r, i) = static_cast<int32_t>(block(r, i) - Prediction(sum, n, k));
    return true;
  });
  return out;
}

// The decoder's inverse, in vertex order (earlier neighbours are final).
Status UndoSpatialPrediction(const CoefficientBands& bands, const CsrAdjacency& earlier,
                             std::span<const uint8_t> weights, const std::string& name, IntSignalBlock* block) {
  Status status = Status::Ok();
  ForEachPrediction(*block, bands, earlier, [&](Eigen::Index r, int band, int j, Eigen::Index i, int64_t sum, int n) {
    const int64_t x = int64_t{(*block)(r, i)} + Prediction(sum, n, weights[static_cast<size_t>(band * 3 + j)]);
    if (x < INT32_MIN || x > INT32_MAX) {
      status = CorruptStreamError(name + ": row " + std::to_string(r) + ", signal " + std::to_string(i) +
                                  ": spatially predicted value outside int32");
      return false;
    }
    (*block)(r, i) = static_cast<int32_t>(x);
    return true;
  });
  return status;
}

}  // namespace

// |v| - 1 = q·2^b + r: q (typically 0..3) through 16 context-coded unary
// bins, an Exp-Golomb-0 escape beyond, r in b bypass bits. With b from the
// class's mean magnitude the contexts see the shape of the distribution at
// every rate, where a fixed unary cut-off would saturate at high rates.
UegConfig RiceLevelConfig(int b) {
  UegConfig c;
  c.k = 0;
  c.cutoff = 16;
  c.prefix_contexts = 16;
  c.rice_bits = static_cast<uint32_t>(b);
  return c;
}

int RiceSplitForMean(double mean, int max_split) {
  const int k = mean > 2.0 ? static_cast<int>(std::floor(std::log2(mean))) - 1 : 0;
  return std::clamp(k, 0, max_split);
}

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

std::vector<uint8_t> EncodeCoefficients(const IntSignalBlock& input, const CoefficientBands& bands,
                                        const CsrAdjacency* spatial) {
  std::vector<uint8_t> weights;
  IntSignalBlock predicted;
  const CsrAdjacency earlier_list = spatial ? EarlierNeighbours(*spatial) : CsrAdjacency{};
  const CsrAdjacency* earlier = spatial ? &earlier_list : nullptr;
  if (spatial) predicted = PredictSpatially(input, bands, earlier_list, &weights);
  const IntSignalBlock& block = spatial ? predicted : input;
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
      const size_t cls = static_cast<size_t>((band * 3 + c % 3) * kNeighbourhoods + Neighbourhood(block, bands, r, c, earlier));
      sum[cls] += std::abs(static_cast<double>(v)) - 1.0;
      count[cls] += 1.0;
    }
  }
  std::vector<uint8_t> out;
  std::vector<UegConfig> configs;
  for (int i = 0; i < classes; ++i) {
    const double mean = count[static_cast<size_t>(i)] > 0 ? sum[static_cast<size_t>(i)] / count[static_cast<size_t>(i)] : 0.0;
    const int k = RiceSplitForMean(mean, kMaxCoefficientOrder);
    out.push_back(static_cast<uint8_t>(k));
    configs.push_back(RiceLevelConfig(k));
  }
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  ArithmeticEncoder enc(static_cast<size_t>(block.size() / 4 + 16));
  for (Eigen::Index r = 0; r < block.rows(); ++r) {
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (Eigen::Index c = 0; c < block.cols(); ++c) {
      const size_t cls = static_cast<size_t>((band * 3 + static_cast<int>(c % 3)) * kNeighbourhoods +
                                             Neighbourhood(block, bands, r, c, earlier));
      EncodeSigned(enc, ctx[cls], configs[cls], block(r, c));
    }
  }
  const std::vector<uint8_t> coded = enc.Finish();
  ByteWriter w;
  w.PutBytes(weights);
  w.PutBytes(out);
  // The coded length, so a cut or padded payload is always detected (an
  // arithmetic stream's last bytes are not always needed to decode it).
  w.PutU32LE(static_cast<uint32_t>(coded.size()));
  w.PutBytes(coded);
  return w.Take();
}

Status DecodeCoefficients(std::span<const uint8_t> bytes, const CoefficientBands& bands,
                          const std::string& name, IntSignalBlock* out, const CsrAdjacency* spatial) {
  const int classes = bands.num_bands * 3 * kNeighbourhoods;
  const size_t weight_bytes = spatial ? static_cast<size_t>(bands.num_bands) * 3 : 0;
  if (bytes.size() < weight_bytes + static_cast<size_t>(classes) + 4)
    return CorruptStreamError(name + ": coefficient payload has " + std::to_string(bytes.size()) +
                              " bytes, fewer than its " + std::to_string(weight_bytes + classes) +
                              " weight and order bytes and length");
  ByteReader reader(bytes, name);
  std::span<const uint8_t> weights, splits, coded;
  RETURN_IF_ERROR(reader.GetSpan(weight_bytes, &weights));
  for (size_t i = 0; i < weights.size(); ++i)
    if (weights[i] > kMaxWeight)
      return CorruptStreamError(name + ": byte " + std::to_string(i) + ": spatial weight " +
                                std::to_string(weights[i]) + " above " + std::to_string(kMaxWeight));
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
      return CorruptStreamError(name + ": byte " + std::to_string(weight_bytes + i) + ": Rice split " +
                                std::to_string(split) + " above " + std::to_string(kMaxCoefficientOrder));
    configs.push_back(RiceLevelConfig(split));
  }
  if (spatial && 3 * spatial->size() != out->cols())
    return InternalError(name + ": adjacency does not match the block");
  const CsrAdjacency earlier_list = spatial ? EarlierNeighbours(*spatial) : CsrAdjacency{};
  const CsrAdjacency* earlier = spatial ? &earlier_list : nullptr;
  std::vector<ValueContexts> ctx(static_cast<size_t>(classes));
  ArithmeticDecoder dec(coded, name);
  IntSignalBlock& b = *out;
  for (Eigen::Index r = 0; r < b.rows(); ++r) {
    const int band = bands.band_of_row[static_cast<size_t>(r)];
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      const size_t cls = static_cast<size_t>((band * 3 + static_cast<int>(c % 3)) * kNeighbourhoods +
                                             Neighbourhood(b, bands, r, c, earlier));
      b(r, c) = DecodeSigned(dec, ctx[cls], configs[cls]);
    }
    // A hostile stream can claim anything; stop early once it has run out
    // (bounded work either way, but this keeps fuzz loops fast).
    if (dec.overrun()) break;
  }
  RETURN_IF_ERROR(dec.Finish());
  if (!spatial) return Status::Ok();
  return UndoSpatialPrediction(bands, earlier_list, weights, name, out);
}

}  // namespace famc
