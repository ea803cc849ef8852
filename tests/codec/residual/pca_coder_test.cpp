// The `pca` residual coder (paper §3.1): known-rank residuals, RD
// monotonicity, rate control against real coded sizes (synthetic and a
// Chicken proxy), bit-exact decoding, thread-count independence, and hostile
// payloads.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/entropy/arithmetic_encoder.h"
#include "codec/io/obj_sequence.h"
#include "codec/residual/pca_decoder.h"
#include "codec/residual/pca_encoder.h"
#include "codec/residual/pca_shared.h"
#include "codec/residual/rate_target.h"
#include "codec/signal/coefficient_coding.h"
#include "famc_test_paths.h"

namespace famc {
namespace {

// Vertex-index blocks: vertex v in cluster v * k / V.
std::vector<int32_t> BlockPartition(int vertices, int clusters) {
  std::vector<int32_t> p(static_cast<size_t>(vertices));
  for (int v = 0; v < vertices; ++v) p[static_cast<size_t>(v)] = static_cast<int32_t>(int64_t{v} * clusters / vertices);
  return p;
}

// Cluster k (of a BlockPartition) has exactly rank[k]: a sum of rank[k]
// random outer products with decaying weights.
SignalBlock KnownRank(int n, int vertices, const std::vector<int>& rank, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<int32_t> part = BlockPartition(vertices, static_cast<int>(rank.size()));
  SignalBlock r = SignalBlock::Zero(n, 3 * vertices);
  for (size_t k = 0; k < rank.size(); ++k)
    for (int i = 0; i < rank[k]; ++i) {
      Eigen::VectorXd t(n), s(3 * vertices);
      for (int f = 0; f < n; ++f) t(f) = g(rng);
      for (int c = 0; c < 3 * vertices; ++c)
        s(c) = part[static_cast<size_t>(c / 3)] == static_cast<int32_t>(k) ? g(rng) : 0.0;
      r += std::pow(0.5, i) * t * s.transpose();
    }
  return r;
}

// Skinning-residual-like: smooth, spatially correlated motion of a few modes
// per cluster plus small noise (units ~ mm).
SignalBlock Realistic(int n, int vertices, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  SignalBlock r(n, 3 * vertices);
  for (int f = 0; f < n; ++f)
    for (int c = 0; c < 3 * vertices; ++c) {
      const int v = c / 3;
      r(f, c) = 0.5 * std::sin(0.11 * f + 0.05 * v + c % 3) + 0.2 * std::sin(0.37 * f * (1 + c % 3) + 0.3 * v) +
                0.05 * std::cos(1.3 * f + 0.9 * v) + 0.01 * g(rng);
    }
  return r;
}

struct Coded {
  ResidualEncoding enc;
  PcaEncodeInfo info;
};

// Checks decode == reconstruction bit for bit.
void CheckDecodes(const Coded& c, const std::vector<int32_t>& part, int clusters) {
  const SignalBlock& rec = c.enc.reconstruction;
  auto dec =
      DecodePcaResidual(c.enc.bytes, static_cast<int>(rec.rows()), static_cast<int>(rec.cols()), part, clusters, "pca");
  REQUIRE(dec.ok());
  REQUIRE(*dec == rec);
}

// One Encode of `encoder` at `budget`, checked to decode to its reconstruction.
Coded EncodeWith(PcaResidualEncoder& encoder, const std::vector<int32_t>& part, int clusters, int64_t budget) {
  PcaParams p;
  p.budget_bytes = budget;
  Coded c;
  auto enc = encoder.Encode(p, &c.info);
  REQUIRE(enc.ok());
  c.enc = std::move(*enc);
  CheckDecodes(c, part, clusters);
  return c;
}

Coded EncodeAndCheck(const SignalBlock& r, const std::vector<int32_t>& part, int clusters, int64_t budget) {
  PcaParams p;
  p.budget_bytes = budget;
  Coded c;
  auto enc = EncodePcaResidual(r, part, clusters, p, &c.info);
  REQUIRE(enc.ok());
  c.enc = std::move(*enc);
  CheckDecodes(c, part, clusters);
  return c;
}

// Five or more budgets through one PcaResidualEncoder: payload within 2 % of
// each, error decreasing, decode == reconstruction. With `check_fresh` the
// first budget is also coded by EncodePcaResidual (a fresh encoder, no
// memoised tables), which must give the same bytes.
void CheckLadder(const SignalBlock& r, const std::vector<int32_t>& part, int clusters,
                 const std::vector<int64_t>& budgets, bool check_fresh) {
  auto encoder = PcaResidualEncoder::Create(r, part, clusters);
  REQUIRE(encoder.ok());
  double last_err = 1e300;
  for (const int64_t b : budgets) {
    const Coded c = EncodeWith(*encoder, part, clusters, b);
    if (check_fresh && b == budgets.back()) CHECK(EncodeAndCheck(r, part, clusters, b).enc.bytes == c.enc.bytes);
    const double size = static_cast<double>(c.enc.bytes.size());
    const double err = (c.enc.reconstruction - r).squaredNorm();
    INFO("budget " << b << ": " << size << " bytes, " << c.info.coding_passes << " passes, error " << err
                   << ", relative " << std::sqrt(err / r.squaredNorm()));
    CHECK(std::abs(size - static_cast<double>(b)) <= 0.02 * static_cast<double>(b));
    CHECK(err < last_err);
    last_err = err;
  }
}

TEST_CASE("pca coder: a residual of known rank per cluster is coded with that rank at near-zero error", "[residual]") {
  const std::vector<int> rank = {2, 3, 1, 4};
  const SignalBlock r = KnownRank(40, 40, rank, 5);
  const std::vector<int32_t> part = BlockPartition(40, 4);
  // More bytes than the finest steps need: the budget allows everything.
  const Coded c = EncodeAndCheck(r, part, 4, 100000);
  CHECK(c.info.components == rank);
  CHECK((c.enc.reconstruction - r).norm() <= 1e-5 * r.norm());
  // A moderate budget still finds the rank (a component more would only
  // code numerical noise) at a small error.
  const Coded m = EncodeAndCheck(r, part, 4, 1500);
  CHECK(m.enc.bytes.size() <= 1530);
  for (size_t k = 0; k < rank.size(); ++k) CHECK(m.info.components[k] <= rank[k]);
  CHECK((m.enc.reconstruction - r).norm() <= 0.05 * r.norm());
}

TEST_CASE("pca coder: payload within 2 % of the budget and a higher budget never gives a higher error", "[residual]") {
  const SignalBlock r = Realistic(60, 200, 9);
  CheckLadder(r, BlockPartition(200, 5), 5, {700, 1400, 2800, 5600, 11200, 22400}, true);
}

TEST_CASE("pca coder: Chicken proxy (first 100 frames, minus the vertex means) within 2 % of five budgets",
          "[residual][data]") {
  const std::string folder = FAMC_DATA_DIR "/chicken";
  INFO("data folder " << folder << " (run scripts/fetch-data.sh)");
  REQUIRE(std::filesystem::is_directory(folder));
  auto files = ListObjSequence(folder);
  REQUIRE(files.ok());
  REQUIRE(files->size() >= 100);
  files->resize(100);
  auto anim = ReadObjFrames(*files, folder);
  REQUIRE(anim.ok());
  SignalBlock r = anim->positions();
  r.rowwise() -= r.colwise().mean();
  const int v = anim->num_vertices();
  CheckLadder(r, BlockPartition(v, 30), 30, {6000, 12000, 24000, 48000, 96000}, false);
}

TEST_CASE("pca coder: bytes do not depend on the thread count", "[residual]") {
  const SignalBlock r = Realistic(30, 120, 3);
  const std::vector<int32_t> part = BlockPartition(120, 6);
  PcaParams p;
  p.budget_bytes = 3000;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = EncodePcaResidual(r, part, 6, p);
  omp_set_num_threads(std::max(2, threads));
  auto many = EncodePcaResidual(r, part, 6, p);
  omp_set_num_threads(threads);
  REQUIRE(one.ok());
  REQUIRE(many.ok());
  CHECK(one->bytes == many->bytes);
  CHECK(one->reconstruction == many->reconstruction);
}

TEST_CASE("pca coder: the reconstruction of a cluster is the ordered sum of its components in every column",
          "[residual]") {
  // 700 columns (three tiles of the column loop), 9 rows, 5 components with
  // some zero coefficients: every value must be the sum over i = 0, 1, ...
  // of coef_i(t)·eigen_i(c), bit for bit, written to its own column only.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> level(-40, 40);
  const int rows = 9, cols = 2200;
  std::vector<int> columns;
  for (int c = 5; c < cols && columns.size() < 700; c += 3) columns.push_back(c);
  REQUIRE(columns.size() == 700);
  PcaClusterCode code;
  for (int i = 0; i < 5; ++i) {
    PcaComponentCode comp;
    comp.eigen_step = -40 + 3 * i;
    comp.coef_step = 11 - 5 * i;
    for (size_t c = 0; c < columns.size(); ++c) comp.eigen_levels.push_back(level(rng));
    for (int t = 0; t < rows; ++t) comp.coef_levels.push_back(t % 4 == i % 4 ? 0 : level(rng));
    code.components.push_back(std::move(comp));
  }
  SignalBlock out = SignalBlock::Constant(rows, cols, -7.0);
  CHECK(ReconstructPcaCluster(code, columns, &out));
  SignalBlock expected = SignalBlock::Constant(rows, cols, -7.0);
  for (int t = 0; t < rows; ++t)
    for (size_t c = 0; c < columns.size(); ++c) {
      double sum = 0;
      for (const PcaComponentCode& comp : code.components) {
        const double a = PcaQuantizer(comp.coef_step).DequantizeValue(comp.coef_levels[static_cast<size_t>(t)]);
        if (a != 0.0) sum += a * PcaQuantizer(comp.eigen_step).DequantizeValue(comp.eigen_levels[c]);
      }
      expected(t, columns[c]) = sum;
    }
  CHECK((out.array() == expected.array()).all());
  // No component: zeros in the cluster's columns.
  SignalBlock empty = SignalBlock::Constant(rows, cols, -7.0);
  CHECK(ReconstructPcaCluster(PcaClusterCode{}, columns, &empty));
  CHECK(empty(3, columns[350]) == 0.0);
  CHECK(empty(3, 4) == -7.0);
}

TEST_CASE("pca coder: a consumed residual and no reconstruction give the same bytes and measured error", "[residual]") {
  const SignalBlock r = Realistic(30, 120, 4);
  const std::vector<int32_t> part = BlockPartition(120, 6);
  PcaParams p;
  p.budget_bytes = 3000;
  auto kept = PcaResidualEncoder::Create(r, part, 6);
  REQUIRE(kept.ok());
  double with_reconstruction = -1;
  p.squared_error = &with_reconstruction;
  auto full = kept->Encode(p);
  REQUIRE(full.ok());
  CHECK(full->reconstruction.rows() == r.rows());
  // The measured error has the bits of the rate control's sum over the block.
  const double expected = (full->reconstruction - r).squaredNorm();
  CHECK(expected > 0);
  CHECK(with_reconstruction == expected);
  CHECK(RangeAndError(r, full->reconstruction).second == std::sqrt(expected / static_cast<double>(r.size())));
  SignalBlock consumed = r;
  auto taken = PcaResidualEncoder::Create(std::move(consumed), part, 6);
  REQUIRE(taken.ok());
  CHECK(consumed.size() == 0);  // freed once the clusters have their columns
  CHECK(taken->side_info_bytes() == PcaResidualEncoder::SideInfoBytes(6));
  // No reconstruction, the decompositions released: the same bytes and sum.
  double bare_error = -1;
  p.squared_error = &bare_error;
  p.reconstruction = false;
  p.release = true;
  auto bare = taken->Encode(p);
  REQUIRE(bare.ok());
  CHECK(bare->bytes == full->bytes);
  CHECK(bare->step == full->step);
  CHECK(bare->reconstruction.size() == 0);
  CHECK(bare_error == expected);
  // A released encoder codes no more.
  auto again = taken->Encode(p);
  REQUIRE_FALSE(again.ok());
  CHECK_THAT(again.status().message(), Catch::Contains("released"));
}

TEST_CASE("pca coder: bad parameters, budgets below the side information and bad partitions are errors", "[residual]") {
  const SignalBlock r = Realistic(10, 12, 1);
  const std::vector<int32_t> part = BlockPartition(12, 3);
  PcaParams p;
  CHECK(EncodePcaResidual(r, part, 3, p).status().code() == StatusCode::kInvalidArgument);  // budget 0
  p.budget_bytes = 3;
  auto low = EncodePcaResidual(r, part, 3, p);
  REQUIRE_FALSE(low.ok());
  CHECK(low.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(low.status().message(), Catch::Contains("pca residual: budget 3 bytes below the") &&
                                         Catch::Contains("bytes its side information needs"));
  p.budget_bytes = 500;
  std::vector<int32_t> bad = part;
  bad[4] = 3;
  CHECK_FALSE(EncodePcaResidual(r, bad, 3, p).ok());
  CHECK_FALSE(EncodePcaResidual(r, std::vector<int32_t>(12, 0), 2, p).ok());  // cluster 1 empty
  CHECK_FALSE(EncodePcaResidual(r, std::vector<int32_t>(11, 0), 1, p).ok());  // wrong vertex count
  SignalBlock nan = r;
  nan(2, 5) = NAN;
  CHECK_FALSE(EncodePcaResidual(nan, part, 3, p).ok());
  p.tolerance = 0;
  CHECK_FALSE(EncodePcaResidual(r, part, 3, p).ok());
}

// A payload of the 12 x 48 block of 2 clusters `part` cut short, padded and
// with every single byte flipped: kCorruptStream (naming the payload) or a
// finite block, never a crash; some flip is caught.
void CheckCorruptionsRejected(const std::vector<uint8_t>& b, const std::vector<int32_t>& part) {
  REQUIRE(b.size() > 50);
  for (size_t n = 0; n < b.size(); ++n) {
    auto d = DecodePcaResidual(std::span<const uint8_t>(b.data(), n), 12, 48, part, 2, "cut");
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
    CHECK_THAT(d.status().message(), Catch::StartsWith("cut"));
  }
  std::vector<uint8_t> padded = b;
  padded.push_back(0);
  CHECK(DecodePcaResidual(padded, 12, 48, part, 2, "pad").status().code() == StatusCode::kCorruptStream);
  int errors = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    std::vector<uint8_t> bad = b;
    bad[i] ^= 0x5A;
    auto d = DecodePcaResidual(bad, 12, 48, part, 2, "flip");
    if (!d.ok()) {
      ++errors;
      CHECK(d.status().code() == StatusCode::kCorruptStream);
    } else {
      CHECK(d->allFinite());
    }
  }
  CHECK(errors > 0);
}

TEST_CASE("pca coder: truncated, padded or corrupt payloads are kCorruptStream, never crashes", "[residual]") {
  const SignalBlock r = Realistic(12, 16, 2);
  const std::vector<int32_t> part = BlockPartition(16, 2);
  const Coded c = EncodeAndCheck(r, part, 2, 400);
  CheckCorruptionsRejected(c.enc.bytes, part);
  // The wrong frame count or partition for the payload is detected as well.
  CHECK_FALSE(DecodePcaResidual(c.enc.bytes, 11, 48, part, 2, "rows").ok());
}

TEST_CASE("pca coder: a component count above min(3V_k, N) is rejected naming the cluster", "[residual]") {
  // A hand-made stream (layout of pca_shared.h): cluster 0 claims 7
  // components, but it has 2 vertices (6 dimensions) and 10 frames.
  ArithmeticEncoder enc;
  PcaContexts ctx;
  EncodeUeg(enc, ctx.count, PcaSideConfig(), 7);
  const std::vector<uint8_t> coded = enc.Finish();
  std::vector<uint8_t> payload = {kPcaFormatVersion, static_cast<uint8_t>(coded.size()), 0, 0, 0};
  payload.insert(payload.end(), coded.begin(), coded.end());
  const std::vector<int32_t> part = {0, 0, 1};
  auto d = DecodePcaResidual(payload, 10, 9, part, 2, "count");
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(d.status().message(), Catch::Contains("cluster 0") && Catch::Contains("more than min(3V_k, N) = 6"));
  // The same count is fine where the cluster is big enough to have it...
  // ... but then its levels are missing: still an error, not a crash.
  CHECK_FALSE(DecodePcaResidual(payload, 10, 30, std::vector<int32_t>(10, 0), 1, "count").ok());
  payload[0] = 9;  // version
  CHECK(DecodePcaResidual(payload, 10, 9, part, 2, "ver").status().code() == StatusCode::kCorruptStream);
}

// ---- version 2: level prediction (PcaLayout::predict_levels) ----

TEST_CASE("pca coder: a prediction residual is undone exactly and a level leaving int32 is caught", "[residual]") {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int32_t> big(-(1 << 27) + 1, (1 << 27) - 1);
  // 17 vertices in one cluster, vertex v adjacent to v - 1, v + 1 and v + 5.
  std::vector<std::vector<int>> columns(1);
  for (int c = 0; c < 51; ++c) columns[0].push_back(c);
  TriangleMatrix tris(15, 3);
  for (int t = 0; t < 15; ++t) tris.row(t) << t, t + 1, std::min(16, t + 5);
  auto adjacency = BuildVertexAdjacency(tris, 17);
  REQUIRE(adjacency.ok());
  auto neighbours = PcaClusterNeighbours(columns, *adjacency, "test");
  REQUIRE(neighbours.ok());
  const PcaEarlierNeighbours& nb = (*neighbours)[0];
  // Vertex 6 is in triangles (1, 2, 6), (5, 6, 10) and (6, 7, 11): its earlier neighbours are 1, 2 and 5.
  CHECK(std::vector<int32_t>(nb.positions.begin() + nb.offsets[6], nb.positions.begin() + nb.offsets[7]) ==
        std::vector<int32_t>{1, 2, 5});
  for (int order = 0; order <= 2; ++order) {
    std::vector<int32_t> levels(51);
    for (int32_t& v : levels) v = big(rng);
    levels[7] = (1 << 28) - 1;  // the largest magnitude the encoder's steps allow
    levels[8] = -(1 << 28) + 1;
    std::vector<int32_t> residual;
    PcaCoefResidual(levels, order, &residual);
    if (order == 0) CHECK(residual == levels);
    if (order == 1) CHECK(residual[10] == levels[10] - levels[9]);
    if (order == 2) CHECK(residual[20] == levels[20] - (2 * levels[19] - levels[18]));
    REQUIRE(PcaUndoCoefPrediction(residual, order));
    CHECK(residual == levels);
    PcaEigenResidual(levels, order, &nb, &residual);
    if (order == 1) CHECK(residual[10] == levels[10] - levels[7]);
    // Coordinate 1 of vertex 6: the mean of vertices 1, 2 and 5, rounded to nearest.
    const int64_t sum = int64_t{levels[4]} + levels[7] + levels[16];
    if (order == 2) CHECK(residual[19] == levels[19] - static_cast<int32_t>(std::llround(sum / 3.0)));
    REQUIRE(PcaUndoEigenPrediction(residual, order, &nb));
    CHECK(residual == levels);
  }
  // Halves round away from zero. Vertex 1's earlier neighbour is 0, vertex
  // 2's are 0 and 1; coordinate 0 of the three is -1, -2 and 0.
  const std::vector<int32_t> three = {-1, 0, 0, -2, 0, 0, 0, 0, 0};
  const PcaEarlierNeighbours chain{{0, 0, 1, 3}, {0, 0, 1}};
  std::vector<int32_t> out;
  PcaEigenResidual(three, 2, &chain, &out);
  CHECK(out[3] == -2 - (-1));  // mean -1
  CHECK(out[6] == 0 - (-2));   // mean -1.5 rounds to -2
  // A residual that a corrupt stream may hold: the level it gives is beyond int32.
  std::vector<int32_t> hostile = {std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  CHECK_FALSE(PcaUndoCoefPrediction(hostile, 1));
  std::vector<int32_t> hostile2 = {0, std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  CHECK_FALSE(PcaUndoCoefPrediction(hostile2, 2));
  std::vector<int32_t> hostile3(6, std::numeric_limits<int32_t>::max());
  CHECK_FALSE(PcaUndoEigenPrediction(hostile3, 1, nullptr));
  CHECK_FALSE(PcaUndoEigenPrediction(hostile3, 2, nullptr));  // the neighbour predictor needs the neighbours
  // An adjacency of another size is an error naming it.
  auto wrong = PcaClusterNeighbours(columns, *BuildVertexAdjacency(tris, 18), "test");
  REQUIRE_FALSE(wrong.ok());
  CHECK_THAT(wrong.status().message(), Catch::Contains("18 vertices"));
}

Coded EncodePredicted(const SignalBlock& r, const std::vector<int32_t>& part, int clusters, int64_t budget,
                      const CsrAdjacency* adjacency = nullptr) {
  auto encoder =
      PcaResidualEncoder::Create(r, part, clusters, PcaLayout{.predict_levels = true, .adjacency = adjacency});
  REQUIRE(encoder.ok());
  PcaParams p;
  p.budget_bytes = budget;
  Coded c;
  auto enc = encoder->Encode(p, &c.info);
  REQUIRE(enc.ok());
  c.enc = std::move(*enc);
  auto dec = DecodePcaResidual(c.enc.bytes, static_cast<int>(r.rows()), static_cast<int>(r.cols()), part, clusters,
                               "pca", adjacency);
  REQUIRE(dec.ok());
  REQUIRE(*dec == c.enc.reconstruction);
  return c;
}

TEST_CASE("pca coder: the eigenvectors' neighbour predictor follows the mesh, not the vertex order", "[residual]") {
  // Realistic() is smooth along its vertex index; here vertex v takes the
  // place perm[v] of that order, and the mesh is a strip along the places,
  // so the previous vertex of a cluster is anywhere while its mesh
  // neighbours are near.
  const int vertices = 200;
  const SignalBlock smooth = Realistic(60, vertices, 9);
  std::vector<int> perm(vertices);
  for (int v = 0; v < vertices; ++v) perm[static_cast<size_t>(v)] = v;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(4));
  std::vector<int> at(vertices);  // the vertex at each place
  for (int v = 0; v < vertices; ++v) at[static_cast<size_t>(perm[static_cast<size_t>(v)])] = v;
  SignalBlock r(smooth.rows(), smooth.cols());
  for (int v = 0; v < vertices; ++v)
    for (int a = 0; a < 3; ++a) r.col(3 * v + a) = smooth.col(3 * perm[static_cast<size_t>(v)] + a);
  TriangleMatrix tris(vertices - 2, 3);
  for (int i = 0; i + 2 < vertices; ++i)
    tris.row(i) << at[static_cast<size_t>(i)], at[static_cast<size_t>(i + 1)], at[static_cast<size_t>(i + 2)];
  auto adjacency = BuildVertexAdjacency(tris, vertices);
  REQUIRE(adjacency.ok());
  const std::vector<int32_t> part = BlockPartition(vertices, 2);
  for (const int64_t budget : {3000, 9000}) {
    const Coded without = EncodePredicted(r, part, 2, budget);
    const Coded with = EncodePredicted(r, part, 2, budget, &*adjacency);
    const double e_without = (without.enc.reconstruction - r).squaredNorm();
    const double e_with = (with.enc.reconstruction - r).squaredNorm();
    INFO("budget " << budget << ": error " << e_without << " without the mesh, " << e_with << " with it");
    CHECK(e_with < e_without);
    // It uses the neighbours: without the adjacency the decoder cannot.
    auto blind =
        DecodePcaResidual(with.enc.bytes, static_cast<int>(r.rows()), static_cast<int>(r.cols()), part, 2, "blind");
    REQUIRE_FALSE(blind.ok());
    CHECK(blind.status().code() == StatusCode::kCorruptStream);
    CHECK_THAT(blind.status().message(), Catch::Contains("neighbour predictor without the mesh adjacency"));
  }
}

TEST_CASE("pca coder: predicted levels decode to the reconstruction and cost less on smooth motion", "[residual]") {
  const SignalBlock r = Realistic(60, 200, 9);
  const std::vector<int32_t> part = BlockPartition(200, 4);
  for (const int64_t budget : {3000, 9000, 30000}) {
    const Coded raw = EncodeAndCheck(r, part, 4, budget);
    const Coded pred = EncodePredicted(r, part, 4, budget);
    REQUIRE(raw.enc.bytes[0] == kPcaFormatVersion);
    REQUIRE(pred.enc.bytes[0] == kPcaPredictedFormatVersion);
    const double size = static_cast<double>(pred.enc.bytes.size());
    CHECK(std::abs(size - static_cast<double>(budget)) <= 0.02 * static_cast<double>(budget));
    // The same budget buys a smaller error: the smooth coefficient series
    // cost less as differences.
    const double e_raw = (raw.enc.reconstruction - r).squaredNorm();
    const double e_pred = (pred.enc.reconstruction - r).squaredNorm();
    INFO("budget " << budget << ": error " << e_raw << " raw, " << e_pred << " predicted");
    CHECK(e_pred < e_raw);
  }
  // The bytes do not depend on the thread count.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Coded one = EncodePredicted(r, part, 4, 9000);
  omp_set_num_threads(threads);
  CHECK(one.enc.bytes == EncodePredicted(r, part, 4, 9000).enc.bytes);
}

TEST_CASE("pca coder: corrupt predicted payloads are kCorruptStream naming the component, never crashes",
          "[residual]") {
  const SignalBlock r = Realistic(12, 16, 2);
  const std::vector<int32_t> part = BlockPartition(16, 2);
  const Coded c = EncodePredicted(r, part, 2, 400);
  CheckCorruptionsRejected(c.enc.bytes, part);
  // Hand-made: one component whose coefficient predictor is 3 (the largest is 2).
  auto payload_with = [](uint32_t eigen_predictor, uint32_t coef_predictor, int32_t first, int32_t second) {
    ArithmeticEncoder enc;
    PcaContexts ctx;
    const UegConfig side = PcaSideConfig();
    EncodeUeg(enc, ctx.count, side, 1);
    EncodeSigned(enc, ctx.step, side, 0);
    EncodeSigned(enc, ctx.step, side, 0);
    EncodeUeg(enc, ctx.rice, side, 0);
    EncodeUeg(enc, ctx.rice, side, 0);
    EncodeUeg(enc, ctx.predictor, side, eigen_predictor);
    EncodeUeg(enc, ctx.predictor, side, coef_predictor);
    std::vector<int32_t> eigen(3, 0), coef = {first, second};
    const UegConfig cfg = RiceLevelConfig(0);
    for (size_t j = 0; j < eigen.size(); ++j) EncodeSigned(enc, PcaLevelContext(ctx, 0, 0, 0, eigen, j), cfg, 0);
    for (size_t j = 0; j < coef.size(); ++j) EncodeSigned(enc, PcaLevelContext(ctx, 1, 0, 0, coef, j), cfg, coef[j]);
    const std::vector<uint8_t> coded = enc.Finish();
    std::vector<uint8_t> payload = {kPcaPredictedFormatVersion, static_cast<uint8_t>(coded.size()), 0, 0, 0};
    payload.insert(payload.end(), coded.begin(), coded.end());
    return payload;
  };
  const std::vector<int32_t> one_vertex = {0};
  REQUIRE(DecodePcaResidual(payload_with(1, 2, 5, 7), 2, 3, one_vertex, 1, "fine").ok());
  auto d = DecodePcaResidual(payload_with(0, 3, 5, 7), 2, 3, one_vertex, 1, "order");
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(d.status().message(), Catch::Contains("cluster 0, component 0") && Catch::Contains("predictor orders"));
  // Residuals that sum beyond int32 under order 1.
  const int32_t big = std::numeric_limits<int32_t>::max() - 1;
  d = DecodePcaResidual(payload_with(0, 1, big, big), 2, 3, one_vertex, 1, "overflow");
  REQUIRE_FALSE(d.ok());
  CHECK(d.status().code() == StatusCode::kCorruptStream);
  CHECK_THAT(d.status().message(), Catch::Contains("cluster 0, component 0") && Catch::Contains("leaves int32"));
}

}  // namespace
}  // namespace famc
