#include "codec/signal/dct_transform.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace famc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A plain complex number: std::complex multiplication goes through the
// NaN-checking __muldc3 without -ffast-math, which would dominate the FFT.
struct Cpx {
  double re;
  double im;
};
inline Cpx Add(Cpx a, Cpx b) { return {a.re + b.re, a.im + b.im}; }
inline Cpx Sub(Cpx a, Cpx b) { return {a.re - b.re, a.im - b.im}; }
inline Cpx Mul(Cpx a, Cpx b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
inline Cpx Scale(Cpx a, double s) { return {a.re * s, a.im * s}; }
// a * (-i)
inline Cpx MulMinusI(Cpx a) { return {a.im, -a.re}; }
inline Cpx Conj(Cpx a) { return {a.re, -a.im}; }

// exp(-2πi·num/den), with num reduced first so the angle stays in [0, 2π).
Cpx Root(int64_t num, int64_t den) {
  num %= den;
  if (num < 0) num += den;
  const double a = -2.0 * kPi * static_cast<double>(num) / static_cast<double>(den);
  return {std::cos(a), std::sin(a)};
}

// Largest prime radix of the Stockham passes. A direct radix-p pass costs
// about p complex multiply-adds per sample, Bluestein (three FFTs of length
// >= 2N) about 30; so primes up to 31 stay direct and a larger prime factor
// sends the whole length to Bluestein.
constexpr int kMaxDirectPrime = 31;

// One pass of a decimation-in-frequency Stockham FFT. The signals being
// transformed at this pass have length n_cur = radix·m and are interleaved
// with stride s: element j of signal q is x[q + s·j].
struct FftPass {
  int radix = 1;
  int m = 1;
  std::vector<Cpx> twiddle;  // m x radix: w_{n_cur}^{j·t} at [j·radix + t]
  std::vector<Cpx> roots;    // radix: w_radix^r (generic radices only)
};

// Complex forward DFT X[k] = Σ_t x[t]·exp(-2πi·t·k/n) for n whose prime
// factors are all <= kMaxDirectPrime, on `batch` interleaved signals.
class StockhamFft {
 public:
  StockhamFft() = default;
  explicit StockhamFft(int n) : n_(n) {
    std::vector<int> radices;
    int rest = n;
    while (rest % 4 == 0) {
      radices.push_back(4);
      rest /= 4;
    }
    while (rest % 2 == 0) {
      radices.push_back(2);
      rest /= 2;
    }
    for (int p = 3; p <= kMaxDirectPrime; p += 2) {
      while (rest % p == 0) {
        radices.push_back(p);
        rest /= p;
      }
    }
    int n_cur = n;
    for (int p : radices) {
      FftPass pass;
      pass.radix = p;
      pass.m = n_cur / p;
      pass.twiddle.resize(static_cast<size_t>(pass.m) * p);
      for (int j = 0; j < pass.m; ++j) {
        for (int t = 0; t < p; ++t) {
          pass.twiddle[static_cast<size_t>(j) * p + t] = Root(static_cast<int64_t>(j) * t, n_cur);
        }
      }
      if (p > 5) {
        pass.roots.resize(p);
        for (int r = 0; r < p; ++r) pass.roots[r] = Root(r, p);
      }
      passes_.push_back(std::move(pass));
      n_cur /= p;
    }
  }

  static bool Supports(int n) {
    for (int p = 2; p <= kMaxDirectPrime; ++p) {
      while (n % p == 0) n /= p;
    }
    return n == 1;
  }

  // data and work hold n x batch values (row t = time t). Returns the buffer
  // that holds the result (data or work; the other one is clobbered).
  Cpx* Forward(Cpx* data, Cpx* work, int batch) const {
    Cpx* x = data;
    Cpx* y = work;
    size_t s = static_cast<size_t>(batch);
    for (const FftPass& pass : passes_) {
      switch (pass.radix) {
        case 2:
          Pass2(pass, s, x, y);
          break;
        case 3:
          Pass3(pass, s, x, y);
          break;
        case 4:
          Pass4(pass, s, x, y);
          break;
        case 5:
          Pass5(pass, s, x, y);
          break;
        default:
          PassGeneric(pass, s, x, y);
          break;
      }
      std::swap(x, y);
      s *= static_cast<size_t>(pass.radix);
    }
    return x;
  }

  int length() const { return n_; }

 private:
  // Each pass: for every j < m and signal q < s, gather a_r = x[q + s(j + r·m)],
  // take the radix-point DFT b_t, store b_t·w^{jt} at y[q + s(radix·j + t)].
  static void Pass2(const FftPass& p, size_t s, const Cpx* x, Cpx* y) {
    const size_t m = static_cast<size_t>(p.m);
    for (size_t j = 0; j < m; ++j) {
      const Cpx w1 = p.twiddle[j * 2 + 1];
      const Cpx* x0 = x + s * j;
      const Cpx* x1 = x + s * (j + m);
      Cpx* y0 = y + s * (2 * j);
      Cpx* y1 = y0 + s;
      for (size_t q = 0; q < s; ++q) {
        const Cpx a0 = x0[q], a1 = x1[q];
        y0[q] = Add(a0, a1);
        y1[q] = Mul(Sub(a0, a1), w1);
      }
    }
  }

  static void Pass3(const FftPass& p, size_t s, const Cpx* x, Cpx* y) {
    const size_t m = static_cast<size_t>(p.m);
    const double h = std::sqrt(3.0) / 2.0;
    for (size_t j = 0; j < m; ++j) {
      const Cpx w1 = p.twiddle[j * 3 + 1], w2 = p.twiddle[j * 3 + 2];
      const Cpx* x0 = x + s * j;
      const Cpx* x1 = x + s * (j + m);
      const Cpx* x2 = x + s * (j + 2 * m);
      Cpx* y0 = y + s * (3 * j);
      Cpx* y1 = y0 + s;
      Cpx* y2 = y1 + s;
      for (size_t q = 0; q < s; ++q) {
        const Cpx a0 = x0[q], a1 = x1[q], a2 = x2[q];
        const Cpx t1 = Add(a1, a2);
        const Cpx mid = Sub(a0, Scale(t1, 0.5));
        const Cpx n = MulMinusI(Scale(Sub(a1, a2), h));
        y0[q] = Add(a0, t1);
        y1[q] = Mul(Add(mid, n), w1);
        y2[q] = Mul(Sub(mid, n), w2);
      }
    }
  }

  static void Pass4(const FftPass& p, size_t s, const Cpx* x, Cpx* y) {
    const size_t m = static_cast<size_t>(p.m);
    for (size_t j = 0; j < m; ++j) {
      const Cpx w1 = p.twiddle[j * 4 + 1], w2 = p.twiddle[j * 4 + 2], w3 = p.twiddle[j * 4 + 3];
      const Cpx* x0 = x + s * j;
      const Cpx* x1 = x + s * (j + m);
      const Cpx* x2 = x + s * (j + 2 * m);
      const Cpx* x3 = x + s * (j + 3 * m);
      Cpx* y0 = y + s * (4 * j);
      Cpx* y1 = y0 + s;
      Cpx* y2 = y1 + s;
      Cpx* y3 = y2 + s;
      for (size_t q = 0; q < s; ++q) {
        const Cpx a0 = x0[q], a1 = x1[q], a2 = x2[q], a3 = x3[q];
        const Cpx e0 = Add(a0, a2), e1 = Sub(a0, a2);
        const Cpx o0 = Add(a1, a3), o1 = MulMinusI(Sub(a1, a3));
        y0[q] = Add(e0, o0);
        y1[q] = Mul(Add(e1, o1), w1);
        y2[q] = Mul(Sub(e0, o0), w2);
        y3[q] = Mul(Sub(e1, o1), w3);
      }
    }
  }

  static void Pass5(const FftPass& p, size_t s, const Cpx* x, Cpx* y) {
    const size_t m = static_cast<size_t>(p.m);
    const double c1 = std::cos(2 * kPi / 5), c2 = std::cos(4 * kPi / 5);
    const double s1 = std::sin(2 * kPi / 5), s2 = std::sin(4 * kPi / 5);
    for (size_t j = 0; j < m; ++j) {
      const Cpx* w = &p.twiddle[j * 5];
      const Cpx* x0 = x + s * j;
      const Cpx* x1 = x + s * (j + m);
      const Cpx* x2 = x + s * (j + 2 * m);
      const Cpx* x3 = x + s * (j + 3 * m);
      const Cpx* x4 = x + s * (j + 4 * m);
      Cpx* y0 = y + s * (5 * j);
      for (size_t q = 0; q < s; ++q) {
        const Cpx a0 = x0[q], a1 = x1[q], a2 = x2[q], a3 = x3[q], a4 = x4[q];
        const Cpx t1 = Add(a1, a4), t2 = Add(a2, a3);
        const Cpx t3 = Sub(a1, a4), t4 = Sub(a2, a3);
        const Cpx m1 = Add(a0, Add(Scale(t1, c1), Scale(t2, c2)));
        const Cpx m2 = Add(a0, Add(Scale(t1, c2), Scale(t2, c1)));
        const Cpx n1 = MulMinusI(Add(Scale(t3, s1), Scale(t4, s2)));
        const Cpx n2 = MulMinusI(Sub(Scale(t3, s2), Scale(t4, s1)));
        y0[q] = Add(a0, Add(t1, t2));
        y0[q + s] = Mul(Add(m1, n1), w[1]);
        y0[q + 2 * s] = Mul(Add(m2, n2), w[2]);
        y0[q + 3 * s] = Mul(Sub(m2, n2), w[3]);
        y0[q + 4 * s] = Mul(Sub(m1, n1), w[4]);
      }
    }
  }

  // O(radix) per output for the remaining primes 7..kMaxDirectPrime, as
  // loops over the signals q (contiguous, so they vectorize).
  static void PassGeneric(const FftPass& p, size_t s, const Cpx* x, Cpx* y) {
    const size_t m = static_cast<size_t>(p.m);
    const int radix = p.radix;
    for (size_t j = 0; j < m; ++j) {
      const Cpx* w = &p.twiddle[j * radix];
      Cpx* yj = y + s * (static_cast<size_t>(radix) * j);
      for (int t = 0; t < radix; ++t) {
        Cpx* out = yj + s * t;
        const Cpx* x0 = x + s * j;
        for (size_t q = 0; q < s; ++q) out[q] = x0[q];
        int idx = 0;  // r·t mod radix
        for (int r = 1; r < radix; ++r) {
          idx += t;
          if (idx >= radix) idx -= radix;
          const Cpx root = p.roots[idx];
          const Cpx* xr = x + s * (j + r * m);
          for (size_t q = 0; q < s; ++q) out[q] = Add(out[q], Mul(xr[q], root));
        }
        if (t > 0) {
          const Cpx tw = w[t];
          for (size_t q = 0; q < s; ++q) out[q] = Mul(out[q], tw);
        }
      }
    }
  }

  int n_ = 1;
  std::vector<FftPass> passes_;
};

// A forward DFT of any length: Stockham directly, or Bluestein's chirp-z
// (a length-n DFT as a circular convolution of length m >= 2n-1, m a power
// of two) when n has a prime factor > kMaxDirectPrime.
class AnyLengthDft {
 public:
  explicit AnyLengthDft(int n) : n_(n) {
    if (StockhamFft::Supports(n)) {
      direct_ = StockhamFft(n);
      buffer_rows_ = n;
      return;
    }
    bluestein_ = true;
    int m = 1;
    while (m < 2 * n - 1) m *= 2;
    inner_ = StockhamFft(m);
    buffer_rows_ = m;
    // chirp[t] = exp(-iπ t²/n); t² reduced mod 2n to keep the angle small.
    chirp_.resize(n);
    for (int t = 0; t < n; ++t) {
      const int64_t t2 = (static_cast<int64_t>(t) * t) % (2 * static_cast<int64_t>(n));
      chirp_[t] = Root(t2, 2 * static_cast<int64_t>(n));
    }
    // kernel = DFT_m(b) / m, b[t] = conj(chirp[|t|]) on the circle of length m.
    std::vector<Cpx> b(m, Cpx{0, 0}), work(m);
    for (int t = 0; t < n; ++t) {
      b[t] = Conj(chirp_[t]);
      if (t > 0) b[m - t] = Conj(chirp_[t]);
    }
    const Cpx* r = inner_.Forward(b.data(), work.data(), 1);
    kernel_.resize(m);
    for (int t = 0; t < m; ++t) kernel_[t] = Scale(r[t], 1.0 / m);
  }

  // Rows each of the two buffers passed to Forward must have.
  int buffer_rows() const { return buffer_rows_; }

  // data holds the n x batch input; both buffers have buffer_rows() x batch
  // values. Returns the buffer whose first n rows hold the DFT.
  Cpx* Forward(Cpx* data, Cpx* work, int batch) const {
    if (!bluestein_) return direct_.Forward(data, work, batch);
    const size_t b = static_cast<size_t>(batch);
    const size_t n = static_cast<size_t>(n_);
    const size_t m = static_cast<size_t>(buffer_rows_);
    for (size_t t = 0; t < n; ++t) {
      for (size_t q = 0; q < b; ++q) data[t * b + q] = Mul(data[t * b + q], chirp_[t]);
    }
    for (size_t i = n * b; i < m * b; ++i) data[i] = Cpx{0, 0};
    Cpx* a = inner_.Forward(data, work, batch);
    // The inverse DFT as conj(DFT(conj(.))): the 1/m is in the kernel.
    for (size_t t = 0; t < m; ++t) {
      for (size_t q = 0; q < b; ++q) a[t * b + q] = Conj(Mul(a[t * b + q], kernel_[t]));
    }
    Cpx* other = a == data ? work : data;
    Cpx* c = inner_.Forward(a, other, batch);
    for (size_t k = 0; k < n; ++k) {
      for (size_t q = 0; q < b; ++q) c[k * b + q] = Mul(chirp_[k], Conj(c[k * b + q]));
    }
    return c;
  }

 private:
  int n_;
  int buffer_rows_ = 0;
  bool bluestein_ = false;
  StockhamFft direct_;
  StockhamFft inner_;
  std::vector<Cpx> chirp_;
  std::vector<Cpx> kernel_;
};

}  // namespace

struct DctPlan::Impl {
  explicit Impl(int n) : n(n), dft(n) {
    fwd_a.resize(n);
    fwd_b.resize(n);
    cos_t.resize(n);
    sin_t.resize(n);
    inv_gain.resize(n);
    for (int k = 0; k < n; ++k) {
      const double theta = kPi * k / (2.0 * n);
      const double s = std::sqrt((k == 0 ? 1.0 : 2.0) / n);
      cos_t[k] = std::cos(theta);
      sin_t[k] = std::sin(theta);
      // The 1/2 of separating the two packed signals is folded in here.
      fwd_a[k] = 0.5 * s * cos_t[k];
      fwd_b[k] = 0.5 * s * sin_t[k];
      inv_gain[k] = 1.0 / (s * n);
    }
  }

  // Makhoul's reordering: v[t] = x[Source(t)] (evens ascending, then odds
  // descending).
  int Source(int t) const { return t < (n + 1) / 2 ? 2 * t : 2 * (n - 1 - t) + 1; }

  void ForwardGroup(SignalBlockRef& block, int c0, int width, Cpx* b0, Cpx* b1) const;
  void InverseGroup(SignalBlockRef& block, int c0, int width, Cpx* b0, Cpx* b1) const;

  int n;
  AnyLengthDft dft;
  std::vector<double> fwd_a, fwd_b;  // s(k)·cos(θk)/2, s(k)·sin(θk)/2
  std::vector<double> cos_t, sin_t;  // cos, sin of θk = πk/(2n)
  std::vector<double> inv_gain;      // 1 / (s(k)·n)
};

void DctPlan::Impl::ForwardGroup(SignalBlockRef& block, int c0, int width, Cpx* b0, Cpx* b1) const {
  const int pairs = (width + 1) / 2;
  const size_t bp = static_cast<size_t>(pairs);
  // Columns 2q, 2q+1 of the group are the real and imaginary parts of
  // complex signal q: a row of the block is already in that layout.
  for (int t = 0; t < n; ++t) {
    const double* src = &block(Source(t), c0);
    Cpx* dst = b0 + static_cast<size_t>(t) * bp;
    for (int q = 0; 2 * q + 1 < width; ++q) dst[q] = Cpx{src[2 * q], src[2 * q + 1]};
    if (width % 2) dst[pairs - 1] = Cpx{src[width - 1], 0.0};
  }
  const Cpx* z = dft.Forward(b0, b1, pairs);
  const int full = width / 2;  // complete (even, odd) column pairs
  for (int k = 0; k < n; ++k) {
    const int nk = k == 0 ? 0 : n - k;
    const Cpx* zk = z + static_cast<size_t>(k) * bp;
    const Cpx* zn = z + static_cast<size_t>(nk) * bp;
    double* out = &block(k, c0);
    const double a = fwd_a[k], b = fwd_b[k];
    for (int q = 0; q < full; ++q) {
      out[2 * q] = a * (zk[q].re + zn[q].re) + b * (zk[q].im - zn[q].im);
      out[2 * q + 1] = a * (zk[q].im + zn[q].im) + b * (zn[q].re - zk[q].re);
    }
    if (width % 2) out[2 * full] = a * (zk[full].re + zn[full].re) + b * (zk[full].im - zn[full].im);
  }
}

void DctPlan::Impl::InverseGroup(SignalBlockRef& block, int c0, int width, Cpx* b0, Cpx* b1) const {
  const int pairs = (width + 1) / 2;
  const size_t bp = static_cast<size_t>(pairs);
  // Build conj(Z/n), Z = V1 + i·V2, V[k] = e^{iθk}·(Y[k] - i·Y[n-k]), Y[n] = 0,
  // Y = X / s(k): the inverse DFT then becomes a forward one. An odd last
  // column is paired with zeros.
  const int full = width / 2;
  for (int k = 0; k < n; ++k) {
    const double* xk = &block(k, c0);
    const double* xn = &block(k == 0 ? 0 : n - k, c0);
    const double gk = inv_gain[k], gn = k == 0 ? 0.0 : inv_gain[n - k];
    const double co = cos_t[k], si = sin_t[k];
    Cpx* dst = b0 + static_cast<size_t>(k) * bp;
    for (int q = 0; q < full; ++q) {
      const double a = xk[2 * q] * gk, b = xn[2 * q] * gn;
      const double c = xk[2 * q + 1] * gk, d = xn[2 * q + 1] * gn;
      dst[q] = Cpx{(a * co + b * si) - (c * si - d * co), -((a * si - b * co) + (c * co + d * si))};
    }
    if (width % 2) {
      const double a = xk[2 * full] * gk, b = xn[2 * full] * gn;
      dst[full] = Cpx{a * co + b * si, -(a * si - b * co)};
    }
  }
  const Cpx* r = dft.Forward(b0, b1, pairs);
  for (int t = 0; t < n; ++t) {
    const Cpx* rt = r + static_cast<size_t>(t) * bp;
    double* out = &block(Source(t), c0);
    for (int q = 0; q < full; ++q) {
      out[2 * q] = rt[q].re;
      out[2 * q + 1] = -rt[q].im;
    }
    if (width % 2) out[2 * full] = rt[full].re;
  }
}

StatusOr<DctPlan> DctPlan::Create(int n) {
  if (n < 1 || n > kMaxLength) {
    return InvalidArgumentError("DCT length " + std::to_string(n) + " outside [1, " + std::to_string(kMaxLength) + "]");
  }
  return DctPlan(std::make_shared<const Impl>(n));
}

int DctPlan::length() const { return impl_->n; }

namespace {

template <typename GroupFn>
Status RunGroups(const char* what, int n, SignalBlockRef& block, int buffer_rows, GroupFn fn) {
  if (block.rows() != n) {
    return InvalidArgumentError(std::string(what) + ": block has " + std::to_string(block.rows()) +
                                " rows, plan length is " + std::to_string(n));
  }
  const int cols = static_cast<int>(block.cols());
  const int groups = (cols + kDctColumnGroup - 1) / kDctColumnGroup;
  const size_t buf = static_cast<size_t>(buffer_rows) * (kDctColumnGroup / 2);
#pragma omp parallel if (groups > 1)
  {
    std::vector<Cpx> b0(buf), b1(buf);
#pragma omp for schedule(static)
    for (int g = 0; g < groups; ++g) {
      const int c0 = g * kDctColumnGroup;
      const int width = std::min(kDctColumnGroup, cols - c0);
      fn(c0, width, b0.data(), b1.data());
    }
  }
  return Status::Ok();
}

}  // namespace

Status DctPlan::Forward(SignalBlockRef block) const {
  const Impl& impl = *impl_;
  return RunGroups("DCT forward", impl.n, block, impl.dft.buffer_rows(),
                   [&](int c0, int width, Cpx* b0, Cpx* b1) { impl.ForwardGroup(block, c0, width, b0, b1); });
}

Status DctPlan::Inverse(SignalBlockRef block) const {
  const Impl& impl = *impl_;
  return RunGroups("DCT inverse", impl.n, block, impl.dft.buffer_rows(),
                   [&](int c0, int width, Cpx* b0, Cpx* b1) { impl.InverseGroup(block, c0, width, b0, b1); });
}

Status ForwardDct(SignalBlockRef block) {
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(static_cast<int>(block.rows())));
  return plan.Forward(block);
}

Status InverseDct(SignalBlockRef block) {
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(static_cast<int>(block.rows())));
  return plan.Inverse(block);
}

}  // namespace famc
