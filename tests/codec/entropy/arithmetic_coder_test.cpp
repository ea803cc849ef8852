#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/entropy/arithmetic_decoder.h"
#include "codec/entropy/arithmetic_encoder.h"
#include "codec/entropy/arithmetic_shared.h"
#include "tests/codec/entropy/model_oracle.h"

using namespace famc;

namespace {

// One coded bin of a test stream: a context index, or kBypass.
struct Bin {
  uint8_t ctx;
  bool value;
};
constexpr uint8_t kBypass = 0xFF;

// Encodes `bins` with `num_contexts` fresh contexts; adds the ideal code
// length of the model (oracle) to *ideal_bits and checks, bin by bin, that
// the coder's model probability is the oracle's.
std::vector<uint8_t> EncodeAll(const std::vector<Bin>& bins, size_t num_contexts, double* ideal_bits) {
  ArithmeticEncoder enc;
  ContextSet ctx(num_contexts);
  std::vector<testing::OracleContext> oracle(num_contexts);
  testing::IdealLength ideal;
  size_t model_mismatches = 0;
  for (const Bin& b : bins) {
    if (b.ctx == kBypass) {
      enc.EncodeBypass(b.value);
      ideal.Bypass();
    } else {
      model_mismatches += ctx[b.ctx].p1() != static_cast<uint32_t>(oracle[b.ctx].P1() * 32768);
      enc.EncodeBin(ctx[b.ctx], b.value);
      ideal.Context(oracle[b.ctx], b.value);
    }
  }
  CHECK(model_mismatches == 0);
  *ideal_bits = ideal.bits;
  return enc.Finish();
}

// Decodes `bins.size()` bins with the same schedule; returns the number of
// bins that differ, and the decoder's Finish() status in *status.
size_t DecodeAndCount(const std::vector<uint8_t>& bytes, const std::vector<Bin>& bins, size_t num_contexts,
                      Status* status) {
  ArithmeticDecoder dec(bytes, "test stream");
  ContextSet ctx(num_contexts);
  size_t wrong = 0;
  for (const Bin& b : bins) {
    const bool v = b.ctx == kBypass ? dec.DecodeBypass() : dec.DecodeBin(ctx[b.ctx]);
    wrong += v != b.value;
  }
  *status = dec.Finish();
  return wrong;
}

// Checks the coded size against the ideal code length. DESIGN.md §6 asks
// for at most 1 % above it plus a few bytes; the coder does better, so the
// bound here is 0.1 % plus 8 bytes (64 bits), so that a loss of precision
// shows. Below: at most 0.1 % minus 8 bytes (the coder cannot beat its own
// model by more than rounding; a looser bound would hide a broken oracle).
void CheckSize(size_t bytes, double ideal_bits) {
  const double bits = 8.0 * static_cast<double>(bytes);
  INFO("coded bits " << bits << ", ideal " << ideal_bits << ", ratio " << bits / ideal_bits);
  CHECK(bits <= ideal_bits * 1.001 + 64);
  CHECK(bits >= ideal_bits * 0.999 - 64);
}

}  // namespace

TEST_CASE("arithmetic_coder: empty stream round trip", "[entropy]") {
  ArithmeticEncoder enc;
  const std::vector<uint8_t> bytes = enc.Finish();
  CHECK(bytes.empty());
  ArithmeticDecoder dec(bytes, "empty");
  CHECK(dec.Finish().ok());
  CHECK_FALSE(dec.overrun());
  CHECK(dec.virtual_bytes_read() == kDecoderLookaheadBytes);

  // A reset encoder starts a new, independent stream.
  ContextModel c;
  enc.EncodeBin(c, true);
  const std::vector<uint8_t> one = enc.Finish();
  CHECK(one.size() == 1);
  CHECK(enc.Finish().empty());
  ContextModel d;
  ArithmeticDecoder dec1(one, "one bin");
  CHECK(dec1.DecodeBin(d));
  CHECK(dec1.Finish().ok());
}

TEST_CASE("arithmetic_coder: 4M skewed and random bins within 0.1% of the model's ideal length", "[entropy]") {
  // 12 stationary contexts with P(1) from 0.01 to 0.99 (3M bins), 4 contexts
  // whose P(1) drifts between 0.02 and 0.6 (1M bins), all interleaved at
  // random, plus a bypass bin after about every 8th context bin.
  const std::vector<double> p_stationary = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.9, 0.97, 0.99};
  constexpr size_t kStationary = 3'000'000, kDrifting = 1'000'000;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Bin> bins;
  bins.reserve((kStationary + kDrifting) * 9 / 8 + 16);
  for (size_t i = 0; i < kStationary + kDrifting; ++i) {
    const bool drifting = rng() % 4 == 0;
    uint8_t c;
    double p;
    if (drifting) {
      c = static_cast<uint8_t>(12 + rng() % 4);
      p = 0.31 + 0.29 * std::sin(static_cast<double>(i) * 1e-4 * (c - 11));
    } else {
      c = static_cast<uint8_t>(rng() % 12);
      p = p_stationary[c];
    }
    bins.push_back({c, u01(rng) < p});
    if (rng() % 8 == 0) bins.push_back({kBypass, (rng() & 1) != 0});
  }
  double ideal = 0;
  const std::vector<uint8_t> bytes = EncodeAll(bins, 16, &ideal);
  CheckSize(bytes.size(), ideal);
  Status status;
  CHECK(DecodeAndCount(bytes, bins, 16, &status) == 0);
  CHECK(status.ok());
}

TEST_CASE("arithmetic_coder: very skewed single context within 0.1% of the ideal length", "[entropy]") {
  // p = 0.001 codes at ~0.01 bit/bin: the regime where a range coder's
  // rounding and the termination overhead show most.
  for (const double p : {0.001, 0.999}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<Bin> bins(400'000);
    for (Bin& b : bins) b = {0, u01(rng) < p};
    double ideal = 0;
    const std::vector<uint8_t> bytes = EncodeAll(bins, 1, &ideal);
    CheckSize(bytes.size(), ideal);
    Status status;
    CHECK(DecodeAndCount(bytes, bins, 1, &status) == 0);
    CHECK(status.ok());
  }
}

TEST_CASE("arithmetic_coder: many short streams round trip and terminate exactly", "[entropy]") {
  std::mt19937_64 rng(5);
  for (int s = 0; s < 3000; ++s) {
    const size_t n = rng() % 200;
    std::vector<Bin> bins(n);
    for (Bin& b : bins) {
      const uint64_t r = rng();
      b.ctx = r % 5 == 0 ? kBypass : static_cast<uint8_t>(r % 3);
      b.value = (r >> 8) % 16 < (b.ctx == 0 ? 1u : b.ctx == 1 ? 14u : 8u);
    }
    double ideal = 0;
    const std::vector<uint8_t> bytes = EncodeAll(bins, 3, &ideal);
    REQUIRE((bytes.empty() == bins.empty()));
    Status status;
    REQUIRE(DecodeAndCount(bytes, bins, 3, &status) == 0);
    REQUIRE(status.ok());
    // A trailing byte after a non-empty stream is always caught, even a zero
    // one (which the decoder would have fed itself, so the bins still decode
    // right). After the empty stream it cannot be: "00" is a valid stream.
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    REQUIRE(DecodeAndCount(longer, bins, 3, &status) == 0);
    if (!bins.empty()) REQUIRE_FALSE(status.ok());
  }
}

TEST_CASE("arithmetic_coder: bypass bits equal single bypass bins and cost 1 bit each", "[entropy]") {
  std::mt19937_64 rng(3);
  ArithmeticEncoder a, b;
  std::vector<std::pair<uint32_t, int>> fields;
  size_t total_bits = 0;
  for (int i = 0; i < 20000; ++i) {
    const int n = static_cast<int>(rng() % 33);
    const uint32_t v = n == 32 ? static_cast<uint32_t>(rng()) : static_cast<uint32_t>(rng()) & ((1u << n) - 1);
    fields.emplace_back(v, n);
    total_bits += static_cast<size_t>(n);
    a.EncodeBypassBits(v, n);
    for (int j = n - 1; j >= 0; --j) b.EncodeBypass((v >> j) & 1u);
  }
  const std::vector<uint8_t> bytes = a.Finish();
  CHECK(bytes == b.Finish());
  CHECK(bytes.size() <= (total_bits + 7) / 8 + 2);
  ArithmeticDecoder dec(bytes, "bypass");
  for (const auto& [v, n] : fields) REQUIRE(dec.DecodeBypassBits(n) == v);
  CHECK(dec.Finish().ok());
}

TEST_CASE("arithmetic_decoder: truncated streams are reported as corrupt", "[entropy]") {
  // Bypass-only: the decoder's byte consumption does not depend on the bytes,
  // so every truncation must be caught.
  std::mt19937_64 rng(9);
  ArithmeticEncoder enc;
  std::vector<Bin> bypass(4000);
  for (Bin& b : bypass) {
    b = {kBypass, (rng() & 1) != 0};
    enc.EncodeBypass(b.value);
  }
  const std::vector<uint8_t> full = enc.Finish();
  for (size_t cut = 1; cut <= full.size(); cut += 1 + cut / 4) {
    const std::vector<uint8_t> part(full.begin(), full.end() - static_cast<long>(cut));
    Status status;
    DecodeAndCount(part, bypass, 1, &status);
    INFO("cut " << cut << " of " << full.size());
    CHECK_FALSE(status.ok());
    CHECK(status.code() == StatusCode::kCorruptStream);
    CHECK(status.message().find("test stream: arithmetic stream: read past the end") != std::string::npos);
  }

  // Context-coded streams: what garbage decodes to changes how far the
  // decoder reads, so detection is statistical; 300 streams of 1000 skewed
  // bins each, truncated by 1..8 bytes.
  int caught = 0, tried = 0;
  for (int s = 0; s < 300; ++s) {
    std::vector<Bin> bins(1000);
    for (Bin& b : bins) b = {static_cast<uint8_t>(rng() % 2), rng() % 10 < (b.ctx ? 1u : 5u)};
    double ideal = 0;
    const std::vector<uint8_t> bytes = EncodeAll(bins, 2, &ideal);
    const size_t cut = 1 + rng() % 8;
    if (cut >= bytes.size()) continue;
    const std::vector<uint8_t> part(bytes.begin(), bytes.end() - static_cast<long>(cut));
    Status status;
    DecodeAndCount(part, bins, 2, &status);
    ++tried;
    caught += !status.ok();
  }
  INFO("caught " << caught << " of " << tried);
  CHECK(tried > 250);
  CHECK(caught >= tried * 9 / 10);
}

TEST_CASE("arithmetic_decoder: random garbage never crashes and overrun is reported", "[entropy]") {
  std::mt19937_64 rng(17);
  for (int s = 0; s < 400; ++s) {
    std::vector<uint8_t> garbage(rng() % 100);
    for (uint8_t& g : garbage) g = static_cast<uint8_t>(rng());
    if (s == 0) garbage.assign(64, 0xFF);  // impossible from the first window
    ArithmeticDecoder dec(garbage, "garbage");
    ContextSet ctx(4, 3000);
    // 2000 bypass bins consume 250 bytes whatever the input: more than any
    // garbage buffer here holds, so the decoder must overrun.
    for (int i = 0; i < 3000; ++i) {
      if (i % 3 == 0) {
        (void)dec.DecodeBin(ctx[static_cast<size_t>(i) % 4]);
      } else {
        (void)dec.DecodeBypass();
      }
    }
    CHECK(dec.overrun());
    CHECK(dec.bytes_read() == garbage.size());
    const Status status = dec.Finish();
    CHECK_FALSE(status.ok());
    CHECK(status.message().find("garbage: arithmetic stream") != std::string::npos);
    if (s == 0) CHECK(status.message().find("impossible") != std::string::npos);
  }
}

TEST_CASE("context_model: probabilities stay strictly inside (0, 1)", "[entropy]") {
  ContextModel all_ones(kProbOne - 1), all_zeros(1);
  ContextModel clamped_high(kProbOne + 5), clamped_low(0);
  CHECK(clamped_high == all_ones);
  CHECK(clamped_low == all_zeros);
  for (int i = 0; i < 5000; ++i) {
    all_ones.Update(true);
    all_zeros.Update(false);
  }
  CHECK(all_ones.p1() >= kProbOne - 200);
  CHECK(all_ones.p1() <= kProbOne - 1);
  CHECK(all_zeros.p1() >= 1);
  CHECK(all_zeros.p1() <= 200);
  ContextSet set(3, 1000);
  CHECK(set.size() == 3);
  CHECK(set[2].p1() == 1000);
  set[2].Update(true);
  CHECK(set[2].p1() > 1000);
  set.Reset();
  CHECK(set[2].p1() == kProbHalf);
  CHECK(set.subset(1, 2).size() == 2);
}

TEST_CASE("arithmetic_decoder: MaxBinsInStream bounds the bins of the most compressible streams", "[entropy]") {
  // The encoder's cheapest stream: one context, always the same bin.
  constexpr int64_t kBins = 8'000'000;
  for (const bool bin : {false, true}) {
    ArithmeticEncoder enc;
    ContextModel ctx;
    for (int64_t i = 0; i < kBins; ++i) enc.EncodeBin(ctx, bin);
    const std::vector<uint8_t> bytes = enc.Finish();
    INFO("bin " << bin << ": " << bytes.size() << " bytes");
    CHECK(kBins <= MaxBinsInStream(bytes.size()));
    // Tight: within 3 % of what the bound allows (2559 of its 2600 per byte).
    CHECK(kBins > 0.97 * static_cast<double>(MaxBinsInStream(bytes.size())));
    CHECK(CheckCodedCount(kBins, bytes.size(), "s", "bins").ok());
    const Status too_many = CheckCodedCount(MaxBinsInStream(bytes.size()) + 1, bytes.size(), "s.famc: chunk", "bins");
    CHECK(too_many.code() == StatusCode::kCorruptStream);
    CHECK(too_many.message().rfind("s.famc: chunk: ", 0) == 0);
  }
  // The decoder's side, whatever the bytes: zeros make every bin the
  // saturated 1, the longest run a stream of that size can give.
  for (const size_t size : {size_t{0}, size_t{1}, size_t{100}, size_t{3000}}) {
    const std::vector<uint8_t> zeros(size, 0);
    ArithmeticDecoder dec(zeros, "zeros");
    ContextModel ctx;
    int64_t bins = 0;
    while (!dec.overrun()) {
      (void)dec.DecodeBin(ctx);
      ++bins;
    }
    INFO(size << " bytes: " << bins << " bins before the overrun");
    CHECK(bins - 1 <= MaxBinsInStream(size));
  }
}
