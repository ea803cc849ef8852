// Spatial prediction of coefficient blocks from earlier mesh neighbours
// (coefficient_coding.h): lossless, pays off on spatially smooth blocks,
// survives extreme values, and a bad weight byte is a corrupt stream.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/mesh/adjacency.h"
#include "codec/residual/lift_opt_decoder.h"
#include "codec/residual/lift_opt_encoder.h"
#include "codec/signal/coefficient_coding.h"

namespace famc {
namespace {

// A w x h grid of vertices, two triangles per cell.
CsrAdjacency GridAdjacency(int w, int h) {
  TriangleMatrix t((w - 1) * (h - 1) * 2, 3);
  int k = 0;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const int a = y * w + x, b = a + 1, c = a + w, d = c + 1;
      t.row(k++) << a, b, d;
      t.row(k++) << a, d, c;
    }
  auto adj = BuildVertexAdjacency(t, w * h);
  REQUIRE(adj.ok());
  return *adj;
}

// N x 3V levels that vary slowly over the grid (plus a little noise): what a
// cluster's affine quantization noise leaves in the residual coefficients.
IntSignalBlock SmoothBlock(int rows, int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-1, 1);
  IntSignalBlock q(rows, 3 * w * h);
  for (int r = 0; r < rows; ++r)
    for (int v = 0; v < w * h; ++v)
      for (int j = 0; j < 3; ++j) {
        const int x = v % w, y = v / w;
        q(r, 3 * v + j) = ((r * 13 + j * 7) % 41 - 20) * (x + y + 10) / 10 + noise(rng);
      }
  return q;
}

TEST_CASE("spatial prediction: lossless round trip for every band layout", "[residual]") {
  const CsrAdjacency adj = GridAdjacency(9, 7);
  const IntSignalBlock q = SmoothBlock(40, 9, 7, 1);
  for (const CoefficientBands& bands : {DctBands(40), LiftingBands(40)}) {
    const std::vector<uint8_t> bytes = EncodeCoefficients(q, bands, &adj);
    IntSignalBlock out(40, q.cols());
    REQUIRE(DecodeCoefficients(bytes, bands, out.cols(), "coeff", &out, &adj).ok());
    CHECK(out == q);
  }
}

TEST_CASE("spatial prediction: a spatially smooth block costs fewer bytes", "[residual]") {
  const CsrAdjacency adj = GridAdjacency(20, 20);
  const IntSignalBlock q = SmoothBlock(32, 20, 20, 2);
  const CoefficientBands bands = DctBands(32);
  const size_t plain = EncodeCoefficients(q, bands).size();
  const size_t predicted = EncodeCoefficients(q, bands, &adj).size();
  CHECK(predicted < 0.8 * static_cast<double>(plain));
}

TEST_CASE("spatial prediction: extreme values never overflow", "[residual]") {
  const CsrAdjacency adj = GridAdjacency(3, 3);
  IntSignalBlock q(8, 27);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 27; ++c) q(r, c) = c % 2 ? INT32_MAX - (r % 3) : INT32_MIN + (r % 3);
  const CoefficientBands bands = LiftingBands(8);
  const std::vector<uint8_t> bytes = EncodeCoefficients(q, bands, &adj);
  IntSignalBlock out(8, 27);
  REQUIRE(DecodeCoefficients(bytes, bands, out.cols(), "coeff", &out, &adj).ok());
  CHECK(out == q);
}

TEST_CASE("spatial prediction: a weight byte above 4 is a corrupt stream naming the byte", "[residual]") {
  const CsrAdjacency adj = GridAdjacency(4, 4);
  const IntSignalBlock q = SmoothBlock(10, 4, 4, 3);
  const CoefficientBands bands = DctBands(10);
  std::vector<uint8_t> bytes = EncodeCoefficients(q, bands, &adj);
  bytes[1] = 9;
  IntSignalBlock out(10, q.cols());
  const Status s = DecodeCoefficients(bytes, bands, out.cols(), "coeff", &out, &adj);
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kCorruptStream);
  CHECK_THAT(s.message(), Catch::Contains("coeff") && Catch::Contains("byte 1") && Catch::Contains("spatial weight"));
}

TEST_CASE("spatial prediction: every truncation of a payload is an error", "[residual]") {
  const CsrAdjacency adj = GridAdjacency(4, 3);
  const IntSignalBlock q = SmoothBlock(9, 4, 3, 4);
  const CoefficientBands bands = LiftingBands(9);
  const std::vector<uint8_t> bytes = EncodeCoefficients(q, bands, &adj);
  for (size_t n = 0; n < bytes.size(); ++n) {
    INFO("length " << n);
    IntSignalBlock out(9, q.cols());
    CHECK_FALSE(
        DecodeCoefficients(std::span<const uint8_t>(bytes.data(), n), bands, out.cols(), "cut", &out, &adj).ok());
  }
}

// Sparse +-1 levels whose sign is constant over vertical stripes of the grid
// (coherent) or random (incoherent), same significance map.
IntSignalBlock SparseSignBlock(int rows, int w, int h, bool coherent, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, 9), coin(0, 1);
  IntSignalBlock q(rows, 3 * w * h);
  for (int r = 0; r < rows; ++r)
    for (int v = 0; v < w * h; ++v)
      for (int j = 0; j < 3; ++j) {
        const bool nonzero = pick(rng) < 3;
        const int random_sign = coin(rng) ? 1 : -1;
        const int stripe_sign = ((v % w) / 4 + r + j) % 2 ? 1 : -1;
        q(r, 3 * v + j) = nonzero ? (coherent ? stripe_sign : random_sign) : 0;
      }
  return q;
}

TEST_CASE("coefficient coding: spatially coherent signs cost fewer bytes and round trip", "[residual]") {
  const int w = 24, h = 24, rows = 20;
  const CsrAdjacency adj = GridAdjacency(w, h);
  const CoefficientBands bands = DctBands(rows);
  const IntSignalBlock coherent = SparseSignBlock(rows, w, h, true, 6);
  const IntSignalBlock incoherent = SparseSignBlock(rows, w, h, false, 6);
  const std::vector<uint8_t> a = EncodeCoefficients(coherent, bands, &adj);
  const std::vector<uint8_t> b = EncodeCoefficients(incoherent, bands, &adj);
  // Same significance map and magnitudes: bypass signs would cost the same
  // in both (1 bit per non-zero level, ~1300 bytes); context-coded, the
  // coherent ones cost far less.
  CHECK(static_cast<double>(a.size()) < 0.95 * static_cast<double>(b.size()));
  for (const auto* q : {&coherent, &incoherent}) {
    IntSignalBlock out(rows, q->cols());
    REQUIRE(DecodeCoefficients(q == &coherent ? a : b, bands, out.cols(), "coeff", &out, &adj).ok());
    CHECK(out == *q);
  }
}

TEST_CASE("coefficient coding: sparse levels round trip with and without the adjacency", "[residual]") {
  const int w = 10, h = 8, rows = 33;
  const CsrAdjacency adj = GridAdjacency(w, h);
  const IntSignalBlock q = SparseSignBlock(rows, w, h, true, 7);
  for (const CoefficientBands& bands : {DctBands(rows), LiftingBands(rows)})
    for (const CsrAdjacency* spatial : {static_cast<const CsrAdjacency*>(nullptr), &adj}) {
      const std::vector<uint8_t> bytes = EncodeCoefficients(q, bands, spatial);
      IntSignalBlock out(rows, q.cols());
      REQUIRE(DecodeCoefficients(bytes, bands, out.cols(), "coeff", &out, spatial).ok());
      CHECK(out == q);
    }
}

TEST_CASE("coefficient coding: the weight trials give the same bytes on one thread as on two", "[residual]") {
  // EncodeCoefficients shares its trials between two threads when it has
  // them (and may code one the rule then never reads): the payload must not
  // depend on that.
  const int w = 40, h = 30, rows = 64;
  const CsrAdjacency adj = GridAdjacency(w, h);
  const int threads = omp_get_max_threads();
  for (const IntSignalBlock& q : {SmoothBlock(rows, w, h, 3), SparseSignBlock(rows, w, h, true, 8)})
    for (const CoefficientBands& bands : {DctBands(rows), LiftingBands(rows)}) {
      omp_set_num_threads(1);
      const std::vector<uint8_t> one = EncodeCoefficients(q, bands, &adj);
      omp_set_num_threads(2);
      const std::vector<uint8_t> two = EncodeCoefficients(q, bands, &adj);
      omp_set_num_threads(threads);
      CHECK(one == two);
      // The trials only ever shorten the bit-width choice's payload.
      CHECK(two.size() <= EncodeCoefficients(q, bands, &adj, /*try_weights=*/false).size());
      IntSignalBlock out(rows, q.cols());
      REQUIRE(DecodeCoefficients(two, bands, out.cols(), "coeff", &out, &adj).ok());
      CHECK(out == q);
    }
}

TEST_CASE("coefficient coding: the trials that stop early leave the rule's choice of the full trials", "[residual]") {
  // The rule over every trial coded in full (EncodeCoefficientTrial): B =
  // num_bands, then num_bands - 1, ... while the payload shortens, and B = 0
  // if shorter still. EncodeCoefficients stops a trial once its bytes reach
  // a payload it would have to beat; it must still pick this one.
  const int w = 30, h = 20, rows = 48;
  const CsrAdjacency adj = GridAdjacency(w, h);
  const int threads = omp_get_max_threads();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> wide(-40, 40);
  IntSignalBlock noise(rows, 3 * w * h);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = wide(rng);
  int b0_chosen = 0, b0_far_behind = 0, chain_past_first = 0;
  for (const IntSignalBlock& q :
       {SmoothBlock(rows, w, h, 3), SparseSignBlock(rows, w, h, true, 8), SparseSignBlock(rows, w, h, false, 9), noise})
    for (const CoefficientBands& bands : {DctBands(rows), LiftingBands(rows)}) {
      const int nb = bands.num_bands;
      std::vector<std::vector<uint8_t>> full;
      for (int b = 0; b <= nb; ++b) full.push_back(EncodeCoefficientTrial(q, bands, adj, b));
      int best = nb;
      for (int b = nb - 1; b >= 1 && full[b].size() < full[best].size(); --b) best = b;
      const std::vector<uint8_t>& rule = full[0].size() < full[best].size() ? full[0] : full[best];
      b0_chosen += &rule == &full[0];
      b0_far_behind += full[0].size() > full[best].size() * 5 / 4;
      chain_past_first += best < nb;
      for (const int t : {1, 2}) {
        omp_set_num_threads(t);
        const std::vector<uint8_t> coded = EncodeCoefficients(q, bands, &adj);
        omp_set_num_threads(threads);
        CHECK(coded == rule);
      }
    }
  // The blocks cover a B = 0 that wins, one that loses by far (it stops
  // early) and a walk past its first step.
  CHECK(b0_chosen > 0);
  CHECK(b0_far_behind > 0);
  CHECK(chain_past_first > 0);
}

TEST_CASE("spatial prediction: a block shared between two threads gives the same bytes as on one", "[residual]") {
  // From 2^20 values on, the choice of the weights and the predicted copy
  // are split by rows between two threads (an odd row count: unequal
  // parts); the bytes must not depend on it.
  const int w = 64, h = 48, rows = 129;
  const CsrAdjacency adj = GridAdjacency(w, h);
  const IntSignalBlock q = SmoothBlock(rows, w, h, 5);
  REQUIRE(q.size() >= (Eigen::Index{1} << 20));
  const int threads = omp_get_max_threads();
  for (const CoefficientBands& bands : {DctBands(rows), LiftingBands(rows)}) {
    omp_set_num_threads(1);
    const std::vector<uint8_t> one = EncodeCoefficients(q, bands, &adj, /*try_weights=*/false);
    omp_set_num_threads(2);
    const std::vector<uint8_t> two = EncodeCoefficients(q, bands, &adj, /*try_weights=*/false);
    omp_set_num_threads(threads);
    CHECK(one == two);
    IntSignalBlock out(rows, q.cols());
    REQUIRE(DecodeCoefficients(two, bands, out.cols(), "coeff", &out, &adj).ok());
    CHECK(out == q);
  }
}

TEST_CASE("coefficient coding: coding in place gives the bytes of coding a copy", "[residual]") {
  // EncodeCoefficientsInPlace predicts in the block's own storage, each row
  // in reverse vertex order; the bytes must be those of EncodeCoefficients
  // without trials, and the block must hold the differences afterwards (a
  // large block too: its rows are split between two threads).
  const int threads = omp_get_max_threads();
  struct Shape {
    int w, h, rows;
  };
  for (const Shape shape : {Shape{9, 7, 40}, Shape{64, 48, 129}}) {
    const CsrAdjacency adj = GridAdjacency(shape.w, shape.h);
    const IntSignalBlock smooth = SmoothBlock(shape.rows, shape.w, shape.h, 6);
    const bool large = shape.rows > 100;  // the threaded shape: the smooth block, with the adjacency
    std::vector<IntSignalBlock> blocks = {smooth};
    if (!large) blocks.push_back(SparseSignBlock(shape.rows, shape.w, shape.h, true, 9));
    std::vector<const CsrAdjacency*> adjacencies = {&adj};
    if (!large) adjacencies.push_back(nullptr);
    for (const IntSignalBlock& q : blocks)
      for (const CoefficientBands& bands : {DctBands(shape.rows), LiftingBands(shape.rows)})
        for (const CsrAdjacency* spatial : adjacencies)
          for (const int t : {1, 2}) {
            INFO("grid " << shape.w << " x " << shape.h << ", " << shape.rows << " rows, adjacency "
                         << (spatial != nullptr) << ", threads " << t);
            omp_set_num_threads(t);
            const std::vector<uint8_t> copy = EncodeCoefficients(q, bands, spatial, /*try_weights=*/false);
            IntSignalBlock block = q;
            const std::vector<uint8_t> in_place = EncodeCoefficientsInPlace(&block, bands, spatial);
            omp_set_num_threads(threads);
            CHECK(in_place == copy);
            // Without the adjacency nothing is predicted; the smooth block's
            // prediction pays, so its block holds differences.
            if (spatial == nullptr) CHECK(block == q);
            if (spatial != nullptr && q == smooth) CHECK(block != q);
            IntSignalBlock out;
            REQUIRE(DecodeCoefficients(in_place, bands, q.cols(), "coeff", &out, spatial).ok());
            CHECK(out == q);
          }
  }
}

TEST_CASE("coefficient coding: the predicted copy in the caller's scratch gives the same bytes", "[residual]") {
  // EncodeCoefficients' scratch (LevelsInPlace::spare in lift and dct):
  // room for the block gives the bytes of a fresh copy, and the block is
  // not written; too little room is not used (a fresh copy, the same
  // bytes).
  const int w = 9, h = 7, rows = 40;
  const CsrAdjacency adj = GridAdjacency(w, h);
  for (const IntSignalBlock& q : {SmoothBlock(rows, w, h, 6), SparseSignBlock(rows, w, h, true, 9)})
    for (const CoefficientBands& bands : {DctBands(rows), LiftingBands(rows)})
      for (const bool trials : {true, false}) {
        INFO("trials " << trials);
        const std::vector<uint8_t> fresh = EncodeCoefficients(q, bands, &adj, trials);
        std::vector<int32_t> room(static_cast<size_t>(q.size()), 77);
        CHECK(EncodeCoefficients(q, bands, &adj, trials, room) == fresh);
        CHECK(std::any_of(room.begin(), room.end(), [](int32_t x) { return x != 77; }));  // it was used
        std::vector<int32_t> little(static_cast<size_t>(q.size()) - 1, 77);
        CHECK(EncodeCoefficients(q, bands, &adj, trials, little) == fresh);
        CHECK(std::all_of(little.begin(), little.end(), [](int32_t x) { return x == 77; }));
      }
}

TEST_CASE("spatial prediction: lift-opt with the adjacency round trips and meets its budget", "[residual]") {
  const int w = 30, h = 30, rows = 40;
  const CsrAdjacency adj = GridAdjacency(w, h);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.2);
  SignalBlock residual(rows, 3 * w * h);
  for (int t = 0; t < rows; ++t)
    for (int v = 0; v < w * h; ++v)
      for (int j = 0; j < 3; ++j)
        residual(t, 3 * v + j) = std::sin(0.3 * t + j) * (1.0 + 0.05 * (v % w + v / w)) + noise(rng);
  for (int64_t budget : {8000, 20000}) {
    INFO("budget " << budget);
    LiftOptParams p;
    p.budget_bytes = budget;
    p.spatial = &adj;
    auto enc = EncodeLiftOptResidual(residual, p);
    REQUIRE(enc.ok());
    CHECK(std::abs(static_cast<double>(enc->bytes.size()) - budget) <= 0.02 * budget);
    auto dec = DecodeLiftOptResidual(enc->bytes, rows, 3 * w * h, "lo", &adj);
    REQUIRE(dec.ok());
    CHECK(*dec == enc->reconstruction);
    // Without the adjacency the same bytes do not decode to the same block.
    auto plain = DecodeLiftOptResidual(enc->bytes, rows, 3 * w * h, "lo");
    CHECK((!plain.ok() || *plain != enc->reconstruction));
  }
}

}  // namespace
}  // namespace famc
