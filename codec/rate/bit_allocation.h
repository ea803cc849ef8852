// Model-based bit allocation of the `lift-opt` residual coder (DESIGN.md
// §5.2; paper §3.2.2 after Payan & Antonini): a Lagrangian allocation of the
// quantizer steps of a set of subbands, each described by the GG model of
// gg_model.h, with bisection on λ.
//
// Allocation (paper eq. 6). Minimise D_T = Σ_i n_i·w_i·σ_i²·D̃(u_i) subject to
// R_T = Σ_i n_i·R̃(u_i) <= target bits, with w_i the synthesis-basis energy of
// subband i (ComputeLiftingEnergies). For a given λ each subband minimises
// w_i·σ_i²·D̃(u) + λ·R̃(u) on its own (the Lagrangian condition of DESIGN.md
// §5.2: equal weighted slopes); "skipped" (u = ∞: D̃ = 1, R̃ = 0, every
// coefficient in the zero bin, no step sent) is one of the candidates.
// Bisection on log λ finds the allocation whose model rate meets the target.
//
// Everything here is deterministic and serial (no OpenMP): results do not
// depend on the thread count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/core/status.h"
#include "codec/rate/gg_model.h"

namespace famc {

// One subband as the allocation sees it.
struct SubbandModel {
  int64_t count = 0;    // coefficients n_i, >= 0
  double weight = 1.0;  // w_i, distortion in the signal per unit coefficient error², > 0
  GgModel model;        // α_i, σ_i (σ = 0: always skipped)
};

// The steps of one allocation.
struct Allocation {
  std::vector<double> steps;    // Δ_i = u_i·σ_i [signal units]; 0 = skipped
  double lambda = 0;            // the multiplier it solved for [distortion per bit]; 0 for a common step
  double model_bits = 0;        // Σ n_i·R̃(u_i) [bits]
  double model_distortion = 0;  // Σ n_i·w_i·σ_i²·D̃(u_i) [signal units²]
  bool finest = false;          // the target was above the finest steps' rate (the cap)
};

// The Lagrangian optimum for one λ > 0: each subband on its own, the best
// of a grid of 32 steps per octave refined to the vertex of the parabola
// through its neighbours (so steps and rate move continuously with λ).
Allocation AllocateForLambda(std::span<const SubbandModel> subbands, double lambda, const GgQuantizerTables& tables);

// Bisection on log λ (60 halvings) for the allocation with the largest model
// rate <= target_bits. A target above the rate of the finest steps
// (2^kMinLog2Step·σ everywhere) gives those steps (the cap); a target below
// the cheapest non-empty allocation gives every subband skipped.
// InvalidArgument for a negative or non-finite target or a bad subband.
StatusOr<Allocation> AllocateBits(std::span<const SubbandModel> subbands, double target_bits,
                                  const GgQuantizerTables& tables);

// The ablation of issue 4 ("allocation switched off"): one step Δ common to
// every subband, bisected on log Δ until the model rate meets the target
// (same cap and error rules as AllocateBits). A subband is skipped only when
// its σ is 0.
StatusOr<Allocation> AllocateCommonStep(std::span<const SubbandModel> subbands, double target_bits,
                                        const GgQuantizerTables& tables);

}  // namespace famc
