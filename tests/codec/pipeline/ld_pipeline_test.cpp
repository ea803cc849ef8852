// The `ld` coder through the pipeline (issue 7): on the skinning residuals
// and without motion model (skinning=0), decode from bytes equals the
// encoder's reconstruction, partial decodes are valid and improve with
// layers, and other coders refuse a partial decode.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/metrics/distortion.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"
#include "tests/codec/pipeline/famc_test_util.h"

namespace famc {
namespace {

EncodedStream EncodeWith(const Animation& anim, const std::string& coder,
                         const std::vector<CoderParamValue>& settings) {
  auto c = CoderRegistry::Builtin().Create(coder, settings);
  REQUIRE(c.ok());
  auto enc = Encode(anim, **c);
  REQUIRE(enc.ok());
  return std::move(enc).value();
}

double Rmse(const Animation& a, const Animation& b) { return testing::VertexDistortion(a, b).rmse; }

TEST_CASE("ld pipeline: decode equals the reconstruction, with and without skinning", "[pipeline][data]") {
  const Animation anim = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 17);
  for (const char* skinning : {"1", "0"}) {
    for (const char* pred : {"0", "1", "2"}) {
      INFO("skinning=" << skinning << " ldPred=" << pred);
      const EncodedStream enc = EncodeWith(anim, "ld", {{"skinning", skinning}, {"ldPred", pred}, {"qLD", "8"}});
      auto dec = Decode(enc.bytes, "ld.famc");
      REQUIRE(dec.ok());
      CHECK(dec->positions() == enc.reconstruction.positions());
      CHECK(Rmse(anim, *dec) < 0.01 * anim.Diagonal0());
    }
  }
}

TEST_CASE("ld pipeline: without skinning the stream has no motion chunks", "[pipeline][data]") {
  const Animation anim = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 9);
  const EncodedStream with = EncodeWith(anim, "ld", {{"skinning", "1"}});
  const EncodedStream without = EncodeWith(anim, "ld", {{"skinning", "0"}});
  CHECK(with.stream_bytes[RateCategory::kAffine] > 0);
  CHECK(without.stream_bytes[RateCategory::kAffine] == 0);
  CHECK(without.stream_bytes[RateCategory::kWeights] == 0);
  CHECK(without.stream_bytes[RateCategory::kPartition] == 0);
}

TEST_CASE("ld pipeline: partial decodes are valid and improve with layers", "[pipeline][data]") {
  const Animation anim = testing::ReadFirstFrames(FAMC_DATA_DIR "/chicken", 13);
  const EncodedStream enc = EncodeWith(anim, "ld", {{"qLD", "9"}, {"ldLayers", "4"}});
  auto full = Decode(enc.bytes, "ld.famc");
  REQUIRE(full.ok());
  double last = 1e300;
  for (int layers = 1; layers <= 4; ++layers) {
    INFO("layers " << layers);
    DecodeInputs partial;
    partial.partial.ld_layers = layers;
    auto dec = Decode(enc.bytes, "ld.famc", CoderRegistry::Builtin(), partial);
    REQUIRE(dec.ok());
    REQUIRE(dec->num_frames() == anim.num_frames());
    const double e = Rmse(anim, *dec);
    CHECK(e < last);
    last = e;
  }
  CHECK(last == Approx(Rmse(anim, *full)));
  DecodeInputs ip;
  ip.partial.ld_ip_only = true;
  auto dec = Decode(enc.bytes, "ld.famc", CoderRegistry::Builtin(), ip);
  REQUIRE(dec.ok());
  CHECK(dec->positions().allFinite());
  CHECK(Rmse(anim, *dec) >= Rmse(anim, *full));
}

TEST_CASE("ld pipeline: other coders refuse a partial decode naming the option", "[pipeline]") {
  const Animation anim = testing::SmallPartsAnimation(3, 6, /*affine=*/false);
  const EncodedStream enc = EncodeWith(anim, "lift", {{"clusters", "3"}});
  DecodeInputs partial;
  partial.partial.ld_layers = 2;
  auto dec = Decode(enc.bytes, "lift.famc", CoderRegistry::Builtin(), partial);
  REQUIRE_FALSE(dec.ok());
  CHECK(dec.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(dec.status().message(), Catch::Contains("--ld-layers") && Catch::Contains("lift"));
}

TEST_CASE("ld pipeline: ldP beyond what ldB levels hold is refused naming both", "[pipeline]") {
  auto c = CoderRegistry::Builtin().Create("ld", {{"ldP", "8"}, {"ldB", "2"}});
  REQUIRE_FALSE(c.ok());
  CHECK_THAT(c.status().message(), Catch::Contains("ldP") && Catch::Contains("ldB"));
}

}  // namespace
}  // namespace famc
