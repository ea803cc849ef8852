#include "codec/core/bit_io.h"

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

using namespace famc;

TEST_CASE("bit_io: MSB-first layout and zero padding", "[core]") {
  BitWriter w;
  w.PutBits(0b101, 3);
  w.PutBit(true);
  w.PutBits(0xABCD, 16);
  CHECK(w.bit_count() == 20);
  const std::vector<uint8_t> bytes = w.Take();
  REQUIRE(bytes.size() == 3);
  CHECK(bytes[0] == 0xBA);  // 1011 then the top nibble A of 0xABCD
  CHECK(bytes[1] == 0xBC);
  CHECK(bytes[2] == 0xD0);  // last nibble, zero padded
  CHECK(w.bit_count() == 0);
}

TEST_CASE("bit_io: random round trip of widths 0..64", "[core]") {
  std::mt19937_64 rng(7);
  std::vector<std::pair<uint64_t, int>> fields;
  BitWriter w;
  for (int i = 0; i < 5000; ++i) {
    const int n = static_cast<int>(rng() % 65);
    const uint64_t mask = n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
    const uint64_t v = rng() & mask;
    fields.emplace_back(v, n);
    w.PutBits(v | ~mask, n);  // bits above n must be ignored
  }
  const size_t bits = w.bit_count();
  const std::vector<uint8_t> bytes = w.Take();
  CHECK(bytes.size() == (bits + 7) / 8);
  BitReader r(bytes, "rt");
  for (const auto& [v, n] : fields) {
    uint64_t got = 0;
    REQUIRE(r.GetBits(n, &got).ok());
    REQUIRE(got == v);
  }
  CHECK(r.bit_position() == bits);
  CHECK(r.bits_left() == bytes.size() * 8 - bits);
}

TEST_CASE("bit_io: reading past the end is an error that keeps the position", "[core]") {
  const std::vector<uint8_t> bytes = {0xF0, 0x0F};
  BitReader r(bytes, "tiny.bits");
  uint32_t v = 0;
  REQUIRE(r.GetBits(12, &v).ok());
  CHECK(v == 0xF00);
  uint64_t big = 99;
  const Status s = r.GetBits(5, &big);
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kCorruptStream);
  CHECK(s.message().find("tiny.bits") != std::string::npos);
  CHECK(s.message().find("at bit 12") != std::string::npos);
  CHECK(big == 99);
  CHECK(r.bit_position() == 12);
  REQUIRE(r.GetBits(4, &v).ok());
  CHECK(v == 0xF);
  CHECK(r.AtEnd());
  bool b = false;
  CHECK_FALSE(r.GetBit(&b).ok());
  CHECK(r.GetBits(0, &v).ok());  // zero bits at the end are fine

  BitReader empty({}, "empty");
  CHECK_FALSE(empty.GetBit(&b).ok());
  CHECK(empty.GetBits(65, &big).code() == StatusCode::kInvalidArgument);
  CHECK(empty.GetBits(33, &v).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("bit_io: align to byte", "[core]") {
  BitWriter w;
  w.PutBits(1, 1);
  w.Flush();
  w.PutBits(0x5A, 8);
  const std::vector<uint8_t> bytes = w.Take();
  REQUIRE(bytes.size() == 2);
  BitReader r(bytes, "align");
  bool b = false;
  REQUIRE(r.GetBit(&b).ok());
  CHECK(b);
  r.AlignToByte();
  CHECK(r.bit_position() == 8);
  r.AlignToByte();
  CHECK(r.bit_position() == 8);
  uint32_t v = 0;
  REQUIRE(r.GetBits(8, &v).ok());
  CHECK(v == 0x5A);
}
