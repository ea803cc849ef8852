#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "codec/core/byte_io.h"
#include "codec/core/crc32.h"
#include "codec/core/file_io.h"
#include "codec/core/status.h"

using namespace famc;

namespace {
StatusOr<int> Half(int x) {
  if (x % 2) return InvalidArgumentError("odd: " + std::to_string(x));
  return x / 2;
}
Status Quarter(int x, int* out) {
  ASSIGN_OR_RETURN(int h, Half(x));
  ASSIGN_OR_RETURN(*out, Half(h));
  return Status::Ok();
}
}  // namespace

TEST_CASE("status: propagation through ASSIGN_OR_RETURN", "[core]") {
  int q = 0;
  REQUIRE(Quarter(8, &q).ok());
  CHECK(q == 2);
  const Status s = Quarter(6, &q);
  REQUIRE_FALSE(s.ok());
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(s.message() == "odd: 3");
  CHECK(s.WithPrefix("x.pc2").ToString() == "invalid argument: x.pc2: odd: 3");
}

TEST_CASE("crc32: check value of the IEEE polynomial", "[core]") {
  const char* text = "123456789";
  const auto* p = reinterpret_cast<const uint8_t*>(text);
  CHECK(Crc32({p, 9}) == 0xCBF43926u);
  CHECK(Crc32({p + 4, 5}, Crc32({p, 4})) == 0xCBF43926u);
  CHECK(Crc32({}) == 0u);
}

TEST_CASE("byte_io: round trip of every type", "[core]") {
  ByteWriter w;
  w.PutU8(0xAB);
  w.PutU16LE(0x1234);
  w.PutU32LE(0xDEADBEEF);
  w.PutU64LE(0x0123456789ABCDEFull);
  w.PutI32LE(-5);
  w.PutU32BE(0x01020304);
  w.PutF32LE(1.5f);
  w.PutF32BE(-2.25f);
  w.PutF64LE(3.141592653589793);
  w.PutString("famc");
  const std::vector<uint64_t> vs = {0, 1, 127, 128, 300, 1ull << 35, std::numeric_limits<uint64_t>::max()};
  for (uint64_t v : vs) w.PutVarint(v);
  const std::vector<int64_t> ss = {
      0, -1, 1, -64, 64, std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max()};
  for (int64_t v : ss) w.PutSignedVarint(v);
  const auto bytes = w.Take();
  CHECK(bytes[15] == 0xFB);  // -5 little-endian low byte
  CHECK(bytes[19] == 0x01);  // big-endian high byte first

  ByteReader r(bytes, "test");
  uint8_t u8;
  uint16_t u16;
  uint32_t u32;
  uint64_t u64;
  int32_t i32;
  float f;
  double d;
  REQUIRE(r.GetU8(&u8).ok());
  CHECK(u8 == 0xAB);
  REQUIRE(r.GetU16LE(&u16).ok());
  CHECK(u16 == 0x1234);
  REQUIRE(r.GetU32LE(&u32).ok());
  CHECK(u32 == 0xDEADBEEF);
  REQUIRE(r.GetU64LE(&u64).ok());
  CHECK(u64 == 0x0123456789ABCDEFull);
  REQUIRE(r.GetI32LE(&i32).ok());
  CHECK(i32 == -5);
  REQUIRE(r.GetU32BE(&u32).ok());
  CHECK(u32 == 0x01020304u);
  REQUIRE(r.GetF32LE(&f).ok());
  CHECK(f == 1.5f);
  REQUIRE(r.GetF32BE(&f).ok());
  CHECK(f == -2.25f);
  REQUIRE(r.GetF64LE(&d).ok());
  CHECK(d == 3.141592653589793);
  std::string s;
  REQUIRE(r.GetString(&s).ok());
  CHECK(s == "famc");
  for (uint64_t v : vs) {
    REQUIRE(r.GetVarint(&u64).ok());
    CHECK(u64 == v);
  }
  int64_t i64;
  for (int64_t v : ss) {
    REQUIRE(r.GetSignedVarint(&i64).ok());
    CHECK(i64 == v);
  }
  CHECK(r.AtEnd());
  const Status past = r.GetU8(&u8);
  CHECK(past.code() == StatusCode::kCorruptStream);
  CHECK(past.message().find("test: at byte") == 0);
}

TEST_CASE("byte_io: every truncation of a record fails cleanly", "[core]") {
  ByteWriter w;
  w.PutU32LE(7);
  w.PutVarint(1ull << 40);
  w.PutString("hello");
  w.PutF64LE(2.0);
  const auto bytes = w.Take();
  for (size_t n = 0; n < bytes.size(); ++n) {
    ByteReader r(std::span<const uint8_t>(bytes.data(), n), "cut");
    uint32_t a;
    uint64_t b;
    std::string c;
    double d;
    const bool ok = r.GetU32LE(&a).ok() && r.GetVarint(&b).ok() && r.GetString(&c).ok() && r.GetF64LE(&d).ok();
    CHECK_FALSE(ok);
  }
}

TEST_CASE("byte_io: hostile varints and string lengths are refused", "[core]") {
  const std::vector<uint8_t> eleven(11, 0xFF);
  ByteReader r(eleven, "v");
  uint64_t v;
  CHECK_FALSE(r.GetVarint(&v).ok());
  ByteWriter w;
  w.PutVarint(1ull << 50);  // claims a 1 PB string
  ByteReader r2(w.bytes(), "s");
  std::string s;
  CHECK_FALSE(r2.GetString(&s).ok());
}

TEST_CASE("file_io: atomic writer leaves nothing behind on failure", "[core]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "famc_core_test";
  fs::create_directories(dir);
  const std::string target = (dir / "out.bin").string();
  REQUIRE(WriteFileAtomic(target, std::string("old")).ok());
  {
    AtomicFileWriter w(target);
    REQUIRE(w.Open().ok());
    REQUIRE(w.Write(std::string("new partial")).ok());
    // destroyed without Commit(): a failed run
  }
  auto bytes = ReadFileBytes(target);
  REQUIRE(bytes.ok());
  CHECK(std::string(bytes->begin(), bytes->end()) == "old");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
  CHECK_FALSE(ReadFileBytes((dir / "missing").string()).ok());
  CHECK(ReadFileBytes((dir / "missing").string()).status().message().find("missing") != std::string::npos);
  fs::remove_all(dir);
}
