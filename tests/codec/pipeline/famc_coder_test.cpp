#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "codec/metrics/distortion.h"
#include "codec/pipeline/famc_encoder.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "codec/residual/dct_coder.h"
#include "codec/residual/lift_coder.h"
#include "codec/residual/lift_decoder.h"
#include "codec/skinning/motion_coding.h"
#include "famc_test_paths.h"
#include "tests/codec/pipeline/famc_test_util.h"

namespace famc {
namespace {

std::unique_ptr<Coder> MakeFamc(const std::string& name, const std::vector<CoderParamValue>& settings) {
  auto coder = CoderRegistry::Builtin().Create(name, settings);
  REQUIRE(coder.ok());
  return std::move(coder).value();
}

double MaxAbsDiff(const Animation& a, const Animation& b) {
  return (a.positions() - b.positions()).cwiseAbs().maxCoeff();
}

TEST_CASE("famc: decoder output equals the encoder reconstruction bit for bit", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(3, 12, /*affine=*/true);
  for (const char* name : {"lift", "dct"}) {
    INFO(name);
    auto coder = MakeFamc(name, {{"clusters", "3"}});
    auto enc = Encode(anim, *coder);
    REQUIRE(enc.ok());
    auto dec = Decode(enc->bytes, "mem.famc");
    REQUIRE(dec.ok());
    REQUIRE(dec->num_frames() == anim.num_frames());
    CHECK(dec->positions() == enc->reconstruction.positions());
    CHECK(dec->triangles() == anim.triangles());
    // Lossy but close: below 1 % of the diagonal everywhere.
    CHECK(MaxAbsDiff(*dec, anim) < 0.01 * anim.Diagonal0());
  }
}

TEST_CASE("famc: without a reconstruction and from a given-up animation the bytes are the same", "[pipeline]") {
  // EncodeInputs::reconstruction = false (famcbench encode, the sweep)
  // frees the target, the prediction and the residual early and makes no
  // reconstruction; Encode(Animation&&) (famcbench encode) makes the
  // animation itself the target. Nothing of the stream may change.
  const Animation anim = testing::SmallPartsAnimation(3, 12, /*affine=*/true);
  struct Case {
    const char* name;
    std::vector<CoderParamValue> settings;
  };
  const std::vector<Case> cases = {
      {"dct", {{"clusters", "3"}}},
      {"lift", {{"clusters", "3"}}},
      {"ld", {{"clusters", "3"}}},
      {"ld", {{"skinning", "0"}}},
      {"pca", {{"clusters", "3"}, {"target_bpvf", "24"}}},
      {"lift-opt", {{"clusters", "3"}, {"target_bpvf", "24"}}},
      // Lower targets: the probe stands, and without a reconstruction
      // lift-opt finishes its preview from the probe's residual made again
      // (MotionCandidates::Restore); pca measures the probe's error itself.
      // Without a reconstruction lift-opt's probe also consumes its
      // residual, which the rate control makes again for the probe's
      // error (ConsumesRestorableProbe).
      {"pca", {{"clusters", "3"}, {"target_bpvf", "12"}}},
      {"lift-opt", {{"clusters", "3"}, {"target_bpvf", "12"}}},
      {"dct", {{"clusters", "3"}, {"motion", "rdo"}}},
      {"lift", {{"clusters", "3"}, {"motion", "rdo"}}},
      {"pca", {{"clusters", "3"}, {"target_bpvf", "24"}, {"motion", "rdo"}}},
  };
  for (const Case& c : cases) {
    auto coder = MakeFamc(c.name, c.settings);
    INFO(coder->Descriptor());
    auto with = Encode(anim, *coder);
    EncodeInputs bare;
    bare.reconstruction = false;
    auto without = Encode(anim, *coder, bare);
    INFO(with.status().ToString());
    REQUIRE(with.ok());
    REQUIRE(without.ok());
    CHECK(with->bytes == without->bytes);
    CHECK(with->reconstruction.num_frames() == anim.num_frames());
    CHECK(without->reconstruction.num_frames() == 0);
    auto dec = Decode(without->bytes, "mem.famc");
    REQUIRE(dec.ok());
    CHECK(dec->positions() == with->reconstruction.positions());
    for (const bool reconstruction : {true, false}) {
      Animation given_up = anim;
      EncodeInputs in;
      in.reconstruction = reconstruction;
      auto consumed = Encode(std::move(given_up), *coder, in);
      REQUIRE(consumed.ok());
      CHECK(consumed->bytes == with->bytes);
      if (reconstruction) CHECK(consumed->reconstruction.positions() == with->reconstruction.positions());
      if (reconstruction) CHECK(consumed->reconstruction.triangles() == anim.triangles());
    }
  }
  // A consumable that is not the animation encoded is refused.
  auto coder = MakeFamc("lift", {{"clusters", "3"}});
  Animation other = anim;
  EncodeInputs wrong;
  wrong.consumable = &other;
  CHECK(Encode(anim, *coder, wrong).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("famc: the stream is byte-identical with 1 and 2 OpenMP threads", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(3, 10, /*affine=*/false);
  const int saved = omp_get_max_threads();
  for (const char* name : {"lift", "dct"}) {
    INFO(name);
    // Threshold mode, so the segmentation's merge loop runs in full.
    auto coder = MakeFamc(name, {{"clusters", "0"}, {"globalRMSE", "0.001"}});
    omp_set_num_threads(1);
    auto one = Encode(anim, *coder);
    omp_set_num_threads(2);
    auto two = Encode(anim, *coder);
    REQUIRE(one.ok());
    REQUIRE(two.ok());
    CHECK(one->bytes == two->bytes);
  }
  omp_set_num_threads(saved);
}

TEST_CASE("famc: rigid parts leave residuals at the quantization noise level", "[pipeline]") {
  std::vector<int32_t> labels;
  const Animation anim = testing::SmallPartsAnimation(3, 16, /*affine=*/false, &labels);
  auto partition = MakePartition(labels);
  REQUIRE(partition.ok());
  const LiftOptions options{.qCoord = 10};
  auto out = EncodeFamc(anim, FamcMotionOptions{}, *LiftCoderSpec::MakeEncoder(options), "lift",
                        EncodeInputs{.partition = &*partition});
  REQUIRE(out.ok());
  const Chunk* residual = nullptr;
  for (const Chunk& c : out->chunks)
    if (c.type == ChunkType::kResidual) residual = &c;
  REQUIRE(residual);
  // The residual range of each component (lift_shared.h: u8 bits, then
  // min and max per component) is the motion model's prediction error, which
  // for exactly rigid parts only holds the qAT and qFrame0 rounding.
  const double diag = anim.Diagonal0();
  for (int j = 0; j < 3; ++j) {
    double lo = 0, hi = 0;
    std::memcpy(&lo, residual->payload.data() + 1 + 16 * j, 8);
    std::memcpy(&hi, residual->payload.data() + 9 + 16 * j, 8);
    CHECK(hi - lo < 2e-3 * diag);
    // Frames 1..F-1 are off by at most half a step of that range.
    const double half_step = 0.5 * (hi - lo) / ((1 << options.qCoord) - 1);
    for (int t = 1; t < anim.num_frames(); ++t)
      for (int v = 0; v < anim.num_vertices(); ++v)
        REQUIRE(std::abs(out->reconstruction.vertex(t, v)[j] - anim.vertex(t, v)[j]) <= half_step * 1.0001 + 1e-12);
  }
}

TEST_CASE("famc: a given partition of the wrong size is an error", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(2, 6, false);
  Partition p;
  p.num_clusters = 1;
  p.cluster_of_vertex.assign(5, 0);
  auto out =
      EncodeFamc(anim, FamcMotionOptions{}, *DctCoderSpec::MakeEncoder({}), "dct", EncodeInputs{.partition = &p});
  REQUIRE_FALSE(out.ok());
  CHECK(out.status().message().find("partition") != std::string::npos);
}

TEST_CASE("famc: motion options filled in code are held to the table's ranges", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(2, 6, false);
  FamcMotionOptions motion;
  motion.qGlobal = 2;
  auto out = EncodeFamc(anim, motion, *LiftCoderSpec::MakeEncoder({}), "lift");
  REQUIRE_FALSE(out.ok());
  CHECK(out.status().message() == "coder 'famc': parameter 'qGlobal': value '2' is outside [4, 24] bits");
}

TEST_CASE("famc: bad options name the field", "[pipeline]") {
  auto coder = CoderRegistry::Builtin().Create("lift");
  REQUIRE(coder.ok());
  // qAT is 0 (matched) or [4, 24]: one rule, from the table, for --set and Validate.
  const Status two = (*coder)->Set("qAT", "2");
  CHECK(two.message() == "coder 'lift': parameter 'qAT': value '2' is outside [4, 24] bits or 0 (matched)");
  CHECK((*coder)->Set("qAT", "0").ok());
  CHECK_FALSE((*coder)->Set("qCoord", "40").ok());
  CHECK_FALSE((*coder)->Set("qDCT", "8").ok());  // a dct parameter
  CHECK((*coder)->Set("qCoord", "6").ok());
  CHECK((*coder)->Descriptor().find("lift:qCoord=6,qAT=0") == 0);
}

TEST_CASE("famc: one-frame animations code without a residual chunk", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(2, 1, false);
  for (const char* name : {"lift", "dct"}) {
    auto coder = MakeFamc(name, {{"clusters", "2"}});
    auto enc = Encode(anim, *coder);
    REQUIRE(enc.ok());
    auto dec = Decode(enc->bytes, "one.famc");
    REQUIRE(dec.ok());
    CHECK(dec->positions() == enc->reconstruction.positions());
  }
}

// Truncated and corrupted streams of every coder: the conformance suite
// (tests/conformance, one shared helper for every registered coder).

// Raising the residual precision never raises the error and never lowers
// the bytes, on the first 20 frames of Chicken (a subset: cheap under ASan).
TEST_CASE("famc: on Chicken, more residual bits give less error and more bytes", "[pipeline][data]") {
  const Animation anim = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 20);
  for (const char* name : {"lift", "dct"}) {
    INFO(name);
    const std::string key = std::string(name) == "lift" ? "qCoord" : "qDCT";
    double last_kg = 1e300;
    size_t last_bytes = 0;
    for (int q : {4, 7, 10}) {
      INFO(key << "=" << q);
      auto coder = MakeFamc(name, {{key, std::to_string(q)}});
      auto enc = Encode(anim, *coder);
      REQUIRE(enc.ok());
      DistortionOptions d_options;
      d_options.surface = false;
      auto d = ComputeDistortion(anim, enc->reconstruction, d_options);
      REQUIRE(d.ok());
      const double kg = d->kg;
      CHECK(kg <= last_kg);
      CHECK(enc->bytes.size() >= last_bytes);
      last_kg = kg;
      last_bytes = enc->bytes.size();
    }
  }
}

TEST_CASE("famc: a partition given through Encode is the one the stream carries", "[pipeline]") {
  std::vector<int32_t> labels;
  const Animation anim = testing::SmallPartsAnimation(3, 8, /*affine=*/true, &labels);
  auto partition = MakePartition(labels);
  REQUIRE(partition.ok());
  // One cluster fewer than generated: the coder could not have found it.
  std::vector<int32_t> merged = labels;
  for (int32_t& l : merged) l = l == 2 ? 1 : l;
  auto given = MakePartition(merged);
  REQUIRE(given.ok());
  for (const char* name : {"lift", "dct"}) {
    auto coder = MakeFamc(name, {{"clusters", "3"}});
    EncodeInputs inputs;
    inputs.partition = &*given;
    auto enc = Encode(anim, *coder, inputs);
    REQUIRE(enc.ok());
    auto own = Encode(anim, *coder);
    REQUIRE(own.ok());
    CHECK(enc->bytes != own->bytes);
    // The partition chunk decodes to the given partition.
    auto parsed = ParseStream(enc->bytes, "given.famc");
    REQUIRE(parsed.ok());
    bool found = false;
    for (const ParsedChunk& c : parsed->chunks) {
      if (c.type != ChunkType::kPartition) continue;
      auto decoded = DecodePartition(c.payload, anim.num_vertices(), "given.famc");
      REQUIRE(decoded.ok());
      CHECK(decoded->cluster_of_vertex == given->cluster_of_vertex);
      found = true;
    }
    CHECK(found);
    auto dec = Decode(enc->bytes, "given.famc");
    REQUIRE(dec.ok());
    CHECK(dec->positions() == enc->reconstruction.positions());
  }
  auto none = CoderRegistry::Builtin().Create("none");
  REQUIRE(none.ok());
  CHECK_FALSE((*none)->UsesPartition());
  EncodeInputs inputs;
  inputs.partition = &*partition;
  auto refused = Encode(anim, **none, inputs);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.status().message().find("partition") != std::string::npos);
}

TEST_CASE("famc: qAT 0 is matched to the residual step, an explicit qAT is kept", "[pipeline]") {
  CHECK(FamcMotionOptions{}.qAT == 0);
  CHECK(LiftMatchedQat(4) == 12);
  CHECK(LiftMatchedQat(8) == 15);
  CHECK(LiftMatchedQat(20) == 18);
  CHECK(DctMatchedQat(2) == 10);
  CHECK(DctMatchedQat(6) == 13);
  // The affine chunk starts with the bits it was coded at (motion_coding.h).
  const Animation anim = testing::SmallPartsAnimation(2, 6, false);
  auto coder = MakeFamc("lift", {{"clusters", "2"}, {"qCoord", "8"}});
  auto enc = Encode(anim, *coder);
  REQUIRE(enc.ok());
  auto parsed = ParseStream(enc->bytes, "qat.famc");
  REQUIRE(parsed.ok());
  for (const ParsedChunk& c : parsed->chunks)
    if (c.type == ChunkType::kAffine) CHECK(c.payload[0] == 15);
  // An explicit qAT is what the stream carries, for every coder.
  for (const char* name : {"lift", "dct"}) {
    auto fixed = MakeFamc(name, {{"clusters", "2"}, {"qAT", "9"}});
    auto e = Encode(anim, *fixed);
    REQUIRE(e.ok());
    auto p = ParseStream(e->bytes, "qat9.famc");
    REQUIRE(p.ok());
    for (const ParsedChunk& c : p->chunks)
      if (c.type == ChunkType::kAffine) CHECK(c.payload[0] == 9);
  }
}

TEST_CASE("famc: qWeights 0 is matched for dct and 16 for the other modes and an explicit one is kept", "[pipeline]") {
  CHECK(FamcMotionOptions{}.qWeights == 0);
  CHECK(DctMatchedQweights(2) == 10);
  CHECK(DctMatchedQweights(8) == 12);
  CHECK(LiftCoderSpec::MakeEncoder({})->MatchedQweights() == 16);
  CHECK(DctCoderSpec::MakeEncoder({.qDCT = 8})->MatchedQweights() == 12);
  auto dct = MakeFamc("dct", {});
  CHECK_FALSE(dct->Set("qWeights", "32").ok());
  CHECK(dct->Set("qWeights", "14").ok());
  // The weights chunk starts with the bits it was coded at (motion_coding.h).
  const Animation anim = testing::SmallPartsAnimation(2, 6, false);
  for (const auto& [coder, bits] : {std::pair<std::string, int>{"dct", 12}, {"lift", 16}}) {
    auto c = MakeFamc(coder, {{"clusters", "2"}});
    auto enc = Encode(anim, *c);
    REQUIRE(enc.ok());
    auto parsed = ParseStream(enc->bytes, "qw.famc");
    REQUIRE(parsed.ok());
    for (const ParsedChunk& ch : parsed->chunks)
      if (ch.type == ChunkType::kWeights) CHECK(ch.payload[0] == bits);
  }
}

}  // namespace
}  // namespace famc
