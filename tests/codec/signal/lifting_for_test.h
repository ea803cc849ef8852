// Test-only slow oracle of the (4,2) lifting wavelet (STYLE.md lesson 10),
// written from DESIGN.md §5.1 and not from the fast code: one signal at a
// time, the prediction of odd sample x[2k+1] is the cubic Lagrange
// interpolant through the four evens nearest to it that exist (window start
// clamp(k-1, 0, ne-4)), with its weights computed from the node positions
// rather than taken from a table; levels build new vectors rather than
// working in place.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace famc::testing {

// Lagrange basis weights of nodes at positions 2i, i = first..first+3,
// evaluated at position u (exact dyadic values for these nodes).
inline void LagrangeWeights(int first, double u, double w[4]) {
  for (int a = 0; a < 4; ++a) {
    double num = 1, den = 1;
    for (int b = 0; b < 4; ++b) {
      if (a == b) continue;
      num *= u - 2.0 * (first + b);
      den *= 2.0 * (first + a) - 2.0 * (first + b);
    }
    w[a] = num / den;
  }
}

// Round half away from zero when `rounded`, else the value itself.
inline double MaybeRound(double v, bool rounded) { return rounded ? std::round(v) : v; }

// Prediction of x[2k+1] from the evens of x (x.size() >= 7).
inline double SlowPredict(const std::vector<double>& evens, int k) {
  const int ne = static_cast<int>(evens.size());
  const int first = std::clamp(k - 1, 0, ne - 4);
  double w[4];
  LagrangeWeights(first, 2.0 * k + 1.0, w);
  double p = 0;
  for (int a = 0; a < 4; ++a) p += w[a] * evens[first + a];
  return p;
}

// One analysis level: x -> (low, high).
inline void SlowAnalysis(const std::vector<double>& x, bool rounded, std::vector<double>* low,
                         std::vector<double>* high) {
  const int n = static_cast<int>(x.size());
  std::vector<double> evens, d;
  for (int t = 0; t < n; t += 2) evens.push_back(x[t]);
  for (int k = 0; 2 * k + 1 < n; ++k) d.push_back(x[2 * k + 1] - MaybeRound(SlowPredict(evens, k), rounded));
  const int ne = static_cast<int>(evens.size());
  *low = evens;
  for (int i = 1; i <= ne - 2; ++i) (*low)[i] += MaybeRound((d[i - 1] + d[i]) / 4.0, rounded);
  *high = d;
}

// One synthesis level: (low, high) -> x.
inline std::vector<double> SlowSynthesis(const std::vector<double>& low, const std::vector<double>& high,
                                         bool rounded) {
  const int ne = static_cast<int>(low.size());
  std::vector<double> evens = low;
  for (int i = 1; i <= ne - 2; ++i) evens[i] -= MaybeRound((high[i - 1] + high[i]) / 4.0, rounded);
  std::vector<double> x(low.size() + high.size());
  for (int i = 0; i < ne; ++i) x[2 * i] = evens[i];
  for (int k = 0; k < static_cast<int>(high.size()); ++k)
    x[2 * k + 1] = high[k] + MaybeRound(SlowPredict(evens, k), rounded);
  return x;
}

// The whole transform, output as [A_J | H_J | ... | H_1].
inline std::vector<double> SlowLiftForward(const std::vector<double>& x, bool rounded) {
  std::vector<std::vector<double>> highs;
  std::vector<double> cur = x;
  while (cur.size() >= 7) {
    std::vector<double> low, high;
    SlowAnalysis(cur, rounded, &low, &high);
    highs.push_back(high);
    cur = low;
  }
  std::vector<double> out = cur;
  for (auto it = highs.rbegin(); it != highs.rend(); ++it) out.insert(out.end(), it->begin(), it->end());
  return out;
}

inline std::vector<double> SlowLiftInverse(const std::vector<double>& c, bool rounded) {
  // Band lengths from the signal length, finest first.
  std::vector<size_t> lengths;
  for (size_t len = c.size(); len >= 7; len = (len + 1) / 2) lengths.push_back(len);
  if (lengths.empty()) return c;
  const size_t low_len = (lengths.back() + 1) / 2;
  std::vector<double> cur(c.begin(), c.begin() + low_len);
  size_t offset = low_len;
  for (auto it = lengths.rbegin(); it != lengths.rend(); ++it) {
    const size_t high_len = *it / 2;
    std::vector<double> high(c.begin() + offset, c.begin() + offset + high_len);
    offset += high_len;
    cur = SlowSynthesis(cur, high, rounded);
  }
  return cur;
}

}  // namespace famc::testing
