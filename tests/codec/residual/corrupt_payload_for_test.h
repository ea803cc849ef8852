// Test-only helper of the residual coder tests: a decoder given every
// truncation of a valid payload must fail with kCorruptStream naming the
// stream, and given any single flipped byte must fail or return a finite
// block, never crash (DESIGN.md §9 "never crashes or hangs on hostile
// input"). The lift-opt test uses it; dct/lift tests have the same loops.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/core/status.h"

namespace famc::testing {

// decode(bytes, name) -> StatusOr<SignalBlock>.
template <typename Decode>
void CheckCutAndFlippedPayloads(const std::vector<uint8_t>& b, Decode decode) {
  for (size_t n = 0; n < b.size(); ++n) {
    auto d = decode(std::span<const uint8_t>(b.data(), n), std::string("cut"));
    REQUIRE_FALSE(d.ok());
    CHECK(d.status().code() == StatusCode::kCorruptStream);
    CHECK(d.status().message().rfind("cut", 0) == 0);
  }
  int errors = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    std::vector<uint8_t> bad = b;
    bad[i] ^= 0x5A;
    auto d = decode(std::span<const uint8_t>(bad), std::string("flip"));
    if (!d.ok())
      ++errors;
    else
      CHECK(d->allFinite());
  }
  CHECK(errors > 0);
}

}  // namespace famc::testing
