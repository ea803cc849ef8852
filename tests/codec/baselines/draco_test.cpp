#include <random>

#include <catch2/catch.hpp>

#include "codec/baselines/draco_decoder.h"
#include "codec/baselines/draco_encoder.h"
#include "tests/codec/baselines/baseline_test_util.h"
#include "tests/codec/pipeline/pipeline_test_util.h"

using namespace famc;
using famc::testing::BaselineCoder;
using famc::testing::EncodeDecode;

namespace {

// Draco's quantization bound for frame f at qp bits: half a step of the
// frame's bounding cube (its largest extent over 2^qp − 1), plus float32
// rounding of the input and of the dequantized value.
double DracoBound(const Animation& a, int f, int qp) {
  const BoundingBox box = a.FrameBoundingBox(f);
  const double range = (box.max - box.min).maxCoeff();
  const double scale = std::max(box.max.cwiseAbs().maxCoeff(), box.min.cwiseAbs().maxCoeff());
  return 0.5 * range / ((1 << qp) - 1) * (1 + 1e-5) + 4e-7 * scale;
}

// Largest distance ratio |decoded(f, v) − original(f, v)|_inf / bound over
// all frames: <= 1 when every vertex kept its index.
double WorstRatio(const Animation& a, const Animation& d, int qp) {
  double worst = 0;
  for (int f = 0; f < a.num_frames(); ++f) {
    const double bound = DracoBound(a, f, qp);
    for (int v = 0; v < a.num_vertices(); ++v)
      worst = std::max(worst, (a.vertex(f, v) - d.vertex(f, v)).cwiseAbs().maxCoeff() / bound);
  }
  return worst;
}

}  // namespace

TEST_CASE("draco: synthetic round trip within Draco's quantization bound", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(5, 40);
  for (int qp : {4, 11, 20}) {
    const auto rt = EncodeDecode(a, *BaselineCoder("draco", {{"qp", std::to_string(qp)}}));
    INFO("qp = " << qp);
    CHECK(WorstRatio(a, rt.decoded, qp) <= 1.0);
    const StreamBytes& sb = rt.encoded.stream_bytes;
    CHECK(sb[RateCategory::kFrame0] > 0u);
    CHECK(sb[RateCategory::kResidual] > 0u);
    CHECK(rt.decoded.metadata().fps == 30.0);
  }
  Animation one = famc::testing::MakeTestAnimation(1, 6);
  const auto rt1 = EncodeDecode(one, *BaselineCoder("draco"));
  CHECK(rt1.decoded.num_frames() == 1);
}

TEST_CASE("draco: decoded vertex i is original vertex i (correspondence kept)", "[baselines]") {
  // Random points with duplicates: Draco's kd-tree and mesh encoders would
  // reorder or merge them. The quantization bound at qp = 16 is far below the
  // distance between distinct points, so any permutation fails the check.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int F = 3, V = 300;
  Animation a(F, V);
  for (int f = 0; f < F; ++f)
    for (int v = 0; v < V; ++v)
      a.vertex(f, v) = v % 10 == 9 ? Eigen::Vector3d(a.vertex(f, v - 1)) : Eigen::Vector3d(u(rng), u(rng), u(rng));
  const auto rt = EncodeDecode(a, *BaselineCoder("draco", {{"qp", "16"}}));
  CHECK(WorstRatio(a, rt.decoded, 16) <= 1.0);
  // The check is sharp: swapping two decoded vertices breaks it.
  Animation swapped = rt.decoded;
  swapped.vertex(1, 3).swap(swapped.vertex(1, 4));
  CHECK(WorstRatio(a, swapped, 16) > 100.0);
}

TEST_CASE("draco: faerie round trip and the qp ladder (error never up, bytes never down)", "[baselines]") {
  const Animation a = famc::testing::LoadFaerie();
  double last_err = 1e300;
  size_t last_bytes = 0;
  for (int qp : {6, 8, 10, 12, 14}) {
    const auto rt = EncodeDecode(a, *BaselineCoder("draco", {{"qp", std::to_string(qp)}}));
    INFO("qp = " << qp);
    CHECK(WorstRatio(a, rt.decoded, qp) <= 1.0);
    const double err = famc::testing::Rmse(a, rt.decoded);
    CHECK(err <= last_err);
    CHECK(rt.encoded.bytes.size() >= last_bytes);
    last_err = err;
    last_bytes = rt.encoded.bytes.size();
  }
}

TEST_CASE("draco: corrupt streams give errors", "[baselines]") {
  const Animation a = famc::testing::MakeTestAnimation(4, 30);
  const auto rt = EncodeDecode(a, *BaselineCoder("draco"));
  famc::testing::CheckCorruptStreamsFail(rt.encoded.bytes);

  auto enc = EncodeDraco(a, DracoOptions{});
  REQUIRE(enc.ok());
  BaselineChunks c;
  c.num_vertices = a.num_vertices();
  c.num_frames = a.num_frames();
  c.num_triangles = a.num_triangles();
  c.connectivity = enc->connectivity;
  c.frame0 = enc->frame0;
  c.residual = enc->residual;
  c.where_residual = "residual";
  REQUIRE(DecodeDraco(c, DracoOptions{}).ok());
  // Behind the CRCs: every truncation of the per-frame buffers is an error
  // naming the residual chunk; flipped bytes never crash.
  for (size_t n = 0; n < enc->residual.size(); ++n) {
    BaselineChunks cut = c;
    cut.residual = std::span(enc->residual).first(n);
    const auto d = DecodeDraco(cut, DracoOptions{});
    INFO("residual cut to " << n);
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().message().find("residual") != std::string::npos);
  }
  for (size_t at = 0; at < enc->residual.size(); ++at) {
    std::vector<uint8_t> bad = enc->residual;
    bad[at] ^= 0xa5;
    BaselineChunks flipped = c;
    flipped.residual = bad;
    const auto d = DecodeDraco(flipped, DracoOptions{});
    if (d.ok()) CHECK(d->positions().allFinite());
  }
  BaselineChunks more = c;
  more.num_vertices = 31;  // the buffers hold 30 points
  CHECK_FALSE(DecodeDraco(more, DracoOptions{}).ok());
}

TEST_CASE("draco: invalid and unknown parameters are refused naming the key", "[baselines]") {
  auto coder = BaselineCoder("draco");
  CHECK(coder->Descriptor() == "draco:qp=11,cl=7");
  famc::testing::CheckRefused(*coder, "qp", "0");
  famc::testing::CheckRefused(*coder, "qp", "31");
  famc::testing::CheckRefused(*coder, "cl", "11");
  famc::testing::CheckRefused(*coder, "cl", "-1");
  famc::testing::CheckRefused(*coder, "q", "8");
  DracoOptions o;
  o.cl = 12;
  const Status s = o.Validate();
  REQUIRE_FALSE(s.ok());
  CHECK(s.message().find("cl") != std::string::npos);
}
