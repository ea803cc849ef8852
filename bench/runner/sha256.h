// SHA-256 (FIPS 180-4), the hash of config files and of input animations in
// results provenance (results/README.md). Written from the standard; checked
// against its test vectors (SHA-256("abc") = ba7816bf...f20015ad).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace famc {

// Incremental hasher: Update() any number of times, then HexDigest() once.
class Sha256 {
 public:
  Sha256();
  void Update(std::span<const uint8_t> bytes);
  void Update(std::string_view text);
  // 64 lowercase hex digits. Finalizes: call Update() no more afterwards.
  std::string HexDigest();

 private:
  void Block(const uint8_t* block);  // one 64-byte block

  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_{};
  size_t buffered_ = 0;  // bytes in buffer_
  uint64_t length_ = 0;  // message length so far, bytes
};

// One-shot convenience.
std::string Sha256Hex(std::span<const uint8_t> bytes);

}  // namespace famc
