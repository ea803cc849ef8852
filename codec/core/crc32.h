// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF): the checksum of every famc chunk (DESIGN.md §9).
// Crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstdint>
#include <span>

namespace famc {

// `previous` lets a checksum be computed over several pieces:
// Crc32(b, Crc32(a)) == Crc32(a + b).
uint32_t Crc32(std::span<const uint8_t> data, uint32_t previous = 0);

}  // namespace famc
