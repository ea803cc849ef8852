// Orthonormal temporal DCT (DCT-II forward, DCT-III inverse) of any length,
// for the FAMC `dct` residual coder (DESIGN.md §5, "dct" row: orthonormal
// DCT-II along time per vertex coordinate; O(F·log F·V)).
//
// Definition (forward, orthonormal DCT-II of a signal x[0..N-1]):
//   X[k] = s(k) · Σ_{t=0}^{N-1} x[t] · cos(π·(2t+1)·k / (2N)),
//   s(0) = sqrt(1/N), s(k>0) = sqrt(2/N).
// The inverse (orthonormal DCT-III) is its transpose, so Inverse(Forward(x))
// = x up to rounding and Σ x² = Σ X² (Parseval). This is the basis of the
// reference software's DCTEncoder (which evaluates it in O(N²) float).
//
// Algorithm: Makhoul's N-point reordering (evens forward, odds backward) turns
// the DCT into one complex DFT of length N plus a twiddle; two real signals are
// packed into one complex DFT (real and imaginary parts). The DFT is a
// mixed-radix Stockham FFT (radices 4, 2, 3, 5 and generic prime radices up
// to 31); a length with a prime factor > 31 uses Bluestein's chirp-z over a
// power-of-two FFT. Cost O(N log N) per signal for every N >= 1. Accuracy:
// within 1e-12 of the O(N²) definition relative to max|X| (tested for N =
// 1..130 and 400).
//
// Shape: blocks are N x C, row t = time t, column c = one signal
// (codec/signal/signal_block.h; the F x 3V residual matrix as it is).
//
// Threads: the signals of a block are cut into fixed groups of
// kDctColumnGroup columns, spread over OpenMP threads. The result does not
// depend on the thread count. It may differ in the last bits from
// transforming a column on its own, because column 2i and 2i+1 share one
// complex FFT; encoder and decoder see identical results as long as they call
// Inverse on blocks of the same width (the coders always do).
#pragma once

#include <memory>

#include "codec/core/status.h"
#include "codec/signal/signal_block.h"

namespace famc {

// Columns handled together by one thread (an even number; the pairs 2i, 2i+1
// of a group share complex FFTs).
inline constexpr int kDctColumnGroup = 32;

// A precomputed DCT of one length N (FFT factorization, twiddles, Bluestein
// chirp). Immutable after Create: one plan may be used by many threads at
// once and copied cheaply (the tables are shared). Make one plan per segment
// length and reuse it.
class DctPlan {
 public:
  // Fails with InvalidArgument for n < 1 or n > kMaxLength.
  static StatusOr<DctPlan> Create(int n);
  static constexpr int kMaxLength = 1 << 24;

  int length() const;

  // In place: every column of `block` (length() x C) is replaced by its
  // orthonormal DCT-II; row k = frequency k. InvalidArgument if the block
  // does not have length() rows. C = 0 is allowed (nothing to do).
  Status Forward(SignalBlockRef block) const;
  // In place: every column (frequency k in row k) is replaced by its inverse
  // (orthonormal DCT-III), i.e. the signal along time.
  Status Inverse(SignalBlockRef block) const;

  struct Impl;  // defined in dct_transform.cc

 private:
  explicit DctPlan(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

// One-shot conveniences that build a plan for block.rows() (prefer a DctPlan
// when transforming several blocks of one length). Fail for 0 rows.
Status ForwardDct(SignalBlockRef block);
Status InverseDct(SignalBlockRef block);

}  // namespace famc
