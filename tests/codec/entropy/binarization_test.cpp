#include "codec/entropy/binarization.h"

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

namespace {

// Values that hit every branch of UEG-k with cut-off c and order k.
std::vector<uint32_t> EdgeValues(uint32_t c, uint32_t k, std::mt19937_64& rng) {
  std::vector<uint32_t> v = {0,
                             1,
                             2,
                             3,
                             c,
                             c + 1,
                             c + 2,
                             1000,
                             65535,
                             65536,
                             (1u << 31) - 1,
                             1u << 31,
                             std::numeric_limits<uint32_t>::max(),
                             std::numeric_limits<uint32_t>::max() - 1};
  if (c > 0) v.push_back(c - 1);
  for (uint32_t j = 0; j < 6; ++j) {  // EG-k group boundaries above the cut-off
    const uint64_t edge = uint64_t{c} + (uint64_t{1} << k) * ((uint64_t{1} << j) - 1);
    if (edge <= std::numeric_limits<uint32_t>::max()) {
      v.push_back(static_cast<uint32_t>(edge));
      if (edge > 0) v.push_back(static_cast<uint32_t>(edge - 1));
    }
  }
  for (int i = 0; i < 40; ++i) {  // random magnitudes of random bit lengths
    const int bits = static_cast<int>(rng() % 33);
    v.push_back(bits == 32 ? static_cast<uint32_t>(rng()) : static_cast<uint32_t>(rng() & ((uint64_t{1} << bits) - 1)));
  }
  return v;
}

// Codes `values` with one context set, decodes them back, and checks both
// sides adapted the same contexts.
void ExpectUegRoundTrip(const std::vector<uint32_t>& values, const UegConfig& cfg) {
  ArithmeticEncoder enc;
  ValueContexts ectx;
  for (uint32_t v : values) EncodeUeg(enc, ectx, cfg, v);
  const std::vector<uint8_t> bytes = enc.Finish();
  ArithmeticDecoder dec(bytes, "ueg");
  ValueContexts dctx;
  for (uint32_t v : values) {
    INFO("value " << v);
    REQUIRE(DecodeUeg(dec, dctx, cfg) == v);
  }
  REQUIRE(dec.Finish().ok());
  CHECK(dctx.prefix == ectx.prefix);
}

}  // namespace

TEST_CASE("binarization: UEG-k round trip over orders, cut-offs and magnitudes", "[entropy]") {
  std::mt19937_64 rng(1);
  for (const uint32_t k : {0u, 1u, 2u, 3u, 5u, 8u, 16u, 31u}) {
    for (const uint32_t c : {0u, 1u, 2u, 5u, 12u, 32u}) {
      for (const uint32_t nctx : {1u, 4u, 16u}) {
        const UegConfig cfg{k, c, nctx};
        REQUIRE(cfg.Validate().ok());
        INFO("k " << k << " cutoff " << c << " contexts " << nctx);
        ExpectUegRoundTrip(EdgeValues(c, k, rng), cfg);
      }
    }
  }
}

TEST_CASE("binarization: signed values round trip incl. int32 extremes", "[entropy]") {
  std::mt19937_64 rng(2);
  for (const UegConfig cfg : {UegConfig{}, UegConfig{0, 0, 1}, UegConfig{2, 4, 3}, UegConfig{31, 32, 16}}) {
    std::vector<int32_t> values = {0,
                                   1,
                                   -1,
                                   2,
                                   -2,
                                   100,
                                   -100,
                                   std::numeric_limits<int32_t>::max(),
                                   std::numeric_limits<int32_t>::min(),
                                   std::numeric_limits<int32_t>::max() - 1,
                                   std::numeric_limits<int32_t>::min() + 1};
    std::geometric_distribution<int32_t> small(0.3);
    for (int i = 0; i < 3000; ++i) {  // a Laplacian-like residual stream
      const int32_t m = small(rng);
      values.push_back(rng() & 1 ? m : -m);
    }
    for (int i = 0; i < 200; ++i) values.push_back(static_cast<int32_t>(rng()));
    ArithmeticEncoder enc;
    std::vector<ValueContexts> ectx(3);  // e.g. one per coordinate
    for (size_t i = 0; i < values.size(); ++i) EncodeSigned(enc, ectx[i % 3], cfg, values[i]);
    const std::vector<uint8_t> bytes = enc.Finish();
    ArithmeticDecoder dec(bytes, "signed");
    std::vector<ValueContexts> dctx(3);
    for (size_t i = 0; i < values.size(); ++i) {
      INFO("value " << i << " = " << values[i]);
      REQUIRE(DecodeSigned(dec, dctx[i % 3], cfg) == values[i]);
    }
    REQUIRE(dec.Finish().ok());
  }
}

TEST_CASE("binarization: skewed residuals cost little", "[entropy]") {
  // 100k values with P(0) = 0.9 and small magnitudes: the context-coded
  // significance and prefix must beat the 1-bit-per-value floor of a
  // non-adaptive flag (entropy of this source is ~0.6 bit/value).
  std::mt19937_64 rng(4);
  ArithmeticEncoder enc;
  ValueContexts ctx;
  const UegConfig cfg;
  for (int i = 0; i < 100000; ++i) {
    const uint64_t r = rng() % 100;
    const int32_t v = r < 90 ? 0 : r < 95 ? 1 : r < 99 ? -1 : 2;
    EncodeSigned(enc, ctx, cfg, v);
  }
  const size_t bytes = enc.Finish().size();
  CHECK(bytes * 8 < 70000);
}

TEST_CASE("binarization: hostile UEG-k codes are errors, not loops or UB", "[entropy]") {
  const UegConfig pure_eg{0, 0, 1};
  SECTION("an Exp-Golomb prefix longer than 32 bits") {
    ArithmeticEncoder enc;
    for (int i = 0; i < 200; ++i) enc.EncodeBypass(true);
    const std::vector<uint8_t> bytes = enc.Finish();
    ArithmeticDecoder dec(bytes, "eg-prefix");
    ValueContexts ctx;
    CHECK(DecodeUeg(dec, ctx, pure_eg) == 0);
    const Status s = dec.Finish();
    REQUIRE_FALSE(s.ok());
    CHECK(s.code() == StatusCode::kCorruptStream);
    CHECK(s.message().find("eg-prefix: arithmetic stream: UEG-k: Exp-Golomb prefix") != std::string::npos);
  }
  SECTION("a value above 2^32 - 1 after the cut-off") {
    ArithmeticEncoder enc;
    ValueContexts ctx;
    const UegConfig cfg{0, 32, 4};
    for (int i = 0; i < 32; ++i) enc.EncodeBin(ctx.prefix[i < 3 ? i : 3], true);
    enc.EncodeBypassBits(0xFFFFFFFFu, 32);  // 32 prefix ones: valid only up to 2^32 - 1
    enc.EncodeBypass(false);
    enc.EncodeBypassBits(0xFFFFFFFFu, 32);
    const std::vector<uint8_t> bytes = enc.Finish();
    ArithmeticDecoder dec(bytes, "big");
    ValueContexts dctx;
    CHECK(DecodeUeg(dec, dctx, cfg) == 0);
    CHECK(dec.corrupt());
    CHECK(dec.Finish().message().find("does not fit in 32 bits") != std::string::npos);
  }
  SECTION("a positive magnitude of 2^31") {
    ArithmeticEncoder enc;
    ValueContexts ctx;
    enc.EncodeBin(ctx.significance, true);
    EncodeUeg(enc, ctx, pure_eg, (1u << 31) - 1);
    enc.EncodeBypass(false);  // positive
    const std::vector<uint8_t> bytes = enc.Finish();
    ArithmeticDecoder dec(bytes, "int32");
    ValueContexts dctx;
    CHECK(DecodeSigned(dec, dctx, pure_eg) == 0);
    CHECK(dec.Finish().message().find("does not fit in int32") != std::string::npos);
  }
  SECTION("random garbage decoded as signed values") {
    std::mt19937_64 rng(8);
    int failed = 0;
    for (int s = 0; s < 200; ++s) {
      std::vector<uint8_t> garbage(1 + rng() % 64);
      for (uint8_t& g : garbage) g = static_cast<uint8_t>(rng());
      ArithmeticDecoder dec(garbage, "garbage");
      ValueContexts ctx;
      for (int i = 0; i < 500; ++i) (void)DecodeSigned(dec, ctx, UegConfig{});
      failed += !dec.Finish().ok();
    }
    CHECK(failed >= 190);
  }
}

TEST_CASE("binarization: UegConfig validation names the field", "[entropy]") {
  CHECK(UegConfig{}.Validate().ok());
  const Status k = UegConfig{32, 12, 6}.Validate();
  CHECK(k.code() == StatusCode::kInvalidArgument);
  CHECK(k.message() == "UegConfig.k = 32 outside 0..31");
  CHECK(UegConfig{0, 33, 6}.Validate().message() == "UegConfig.cutoff = 33 outside 0..32");
  CHECK(UegConfig{0, 12, 0}.Validate().message() == "UegConfig.prefix_contexts = 0 outside 1..16");
  CHECK_FALSE(UegConfig{0, 12, 17}.Validate().ok());
  CHECK(UegConfig{0, 12, 6, 31}.Validate().ok());
  CHECK(UegConfig{0, 12, 6, 32}.Validate().message() == "UegConfig.rice_bits = 32 outside 0..31");
}

TEST_CASE("binarization: Rice split round trips every magnitude and only adds bypass bits", "[entropy]") {
  std::mt19937_64 rng(7);
  for (const uint32_t b : {1u, 3u, 8u, 31u}) {
    for (const uint32_t c : {0u, 4u, 16u}) {
      const UegConfig cfg{0, c, 16, b};
      REQUIRE(cfg.Validate().ok());
      std::vector<uint32_t> values = EdgeValues(c, 0, rng);
      for (uint32_t v : EdgeValues(c, 0, rng)) values.push_back(v << b);
      INFO("rice " << b << " cutoff " << c);
      ExpectUegRoundTrip(values, cfg);
    }
  }
  // The low bits are bypass: values equal above bit b code exactly like
  // their high part with b bypass bits appended (same context states).
  const UegConfig split{0, 16, 16, 4};
  const UegConfig plain{0, 16, 16, 0};
  ValueContexts a, b;
  ArithmeticEncoder ea, eb;
  for (uint32_t v : {5u, 17u, 200u, 31u}) {
    EncodeUeg(ea, a, split, v);
    EncodeUeg(eb, b, plain, v >> 4);
    eb.EncodeBypassBits(v & 15u, 4);
  }
  CHECK(ea.Finish() == eb.Finish());
  CHECK(a.prefix == b.prefix);
}
