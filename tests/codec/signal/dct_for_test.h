// Test-only slow oracle of the orthonormal DCT (STYLE.md lesson 10): the
// O(N²) definition of codec/signal/dct_transform.h evaluated in long
// double, one signal at a time.
#pragma once

#include <cmath>
#include <vector>

namespace famc::testing {

// X[k] = s(k) Σ_t x[t] cos(π(2t+1)k / 2N), s(0) = sqrt(1/N), s(k) = sqrt(2/N).
inline std::vector<double> SlowDct2(const std::vector<double>& x) {
  const long double pi = 3.141592653589793238462643383279502884L;
  const size_t n = x.size();
  std::vector<double> out(n);
  for (size_t k = 0; k < n; ++k) {
    long double sum = 0;
    for (size_t t = 0; t < n; ++t) {
      // (2t+1)k mod 4N keeps the cosine argument small and exact.
      const unsigned long long r = ((2ull * t + 1) * k) % (4ull * n);
      sum += static_cast<long double>(x[t]) * std::cos(pi * static_cast<long double>(r) / (2.0L * n));
    }
    const long double s = std::sqrt((k == 0 ? 1.0L : 2.0L) / static_cast<long double>(n));
    out[k] = static_cast<double>(s * sum);
  }
  return out;
}

// The transpose: x[t] = Σ_k s(k) X[k] cos(π(2t+1)k / 2N).
inline std::vector<double> SlowDct3(const std::vector<double>& X) {
  const long double pi = 3.141592653589793238462643383279502884L;
  const size_t n = X.size();
  std::vector<double> out(n);
  for (size_t t = 0; t < n; ++t) {
    long double sum = 0;
    for (size_t k = 0; k < n; ++k) {
      const unsigned long long r = ((2ull * t + 1) * k) % (4ull * n);
      const long double s = std::sqrt((k == 0 ? 1.0L : 2.0L) / static_cast<long double>(n));
      sum += s * static_cast<long double>(X[k]) * std::cos(pi * static_cast<long double>(r) / (2.0L * n));
    }
    out[t] = static_cast<double>(sum);
  }
  return out;
}

}  // namespace famc::testing
