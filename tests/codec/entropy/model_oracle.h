// Test-only slow oracle of the arithmetic coder's adaptive model
// (STYLE.md lesson 10): an independent replay of the two-rate update
// documented in codec/entropy/arithmetic_shared.h, and the ideal code length
// of a bin sequence under it (sum of -log2 of the model probability of each
// coded bin at the moment it is coded, plus 1 bit per bypass bin).
#pragma once

#include <cmath>
#include <cstdint>

namespace famc::testing {

// One context, written from the formula in the header (not from the code).
struct OracleContext {
  int64_t fast = 1 << 14;  // P(1) * 2^15, window 2^4
  int64_t slow = 1 << 14;  // P(1) * 2^15, window 2^7

  // The probability of a 1 that the coder uses for the next bin, in [0, 1].
  double P1() const { return static_cast<double>((fast + slow) / 2) / 32768.0; }

  // Returns the ideal cost of `bin` in bits, then adapts.
  double CostAndUpdate(bool bin) {
    const double p1 = P1();
    const double cost = -std::log2(bin ? p1 : 1.0 - p1);
    if (bin) {
      fast += (32768 - fast) / 16;
      slow += (32768 - slow) / 128;
    } else {
      fast -= fast / 16;
      slow -= slow / 128;
    }
    return cost;
  }
};

// Accumulates the ideal code length of a stream, in bits.
struct IdealLength {
  double bits = 0;
  void Context(OracleContext& ctx, bool bin) { bits += ctx.CostAndUpdate(bin); }
  void Bypass() { bits += 1; }
};

}  // namespace famc::testing
