// The rate target of the rate-targeted residual coders (pca, lift-opt) and
// the rate control they share: which qAT the motion is coded at, and how a
// target that cannot pay for the side information is handled
// (docs/rate_control.md has the measurements behind the rules).
//
// Target: the whole stream without frame 0 (FAMC convention, metrics/rate.h),
// target_kbps·1024·F / (8·25) or target_bpvf·V·F / 8 bytes; the residual
// gets what is left after MotionCandidate::side_bytes.
//
// Rate control (qAT = 0, F >= 2):
//   1. Code at the probe qAT kProbeQat (a coder that previews, lift-opt,
//      may stop before its final pass and hand back a continuation). When
//      the target cannot pay for the probe's side information
//      (BudgetShortfall), retry 2 bits coarser, down to kMinProbeQat; with a
//      coarser probe no second attempt is made.
//   2. From the RMS error e of the probe's reconstruction, the qAT matched
//      to it (MatchedQatForError); code at it, or at the finest qAT between
//      it and the probe that the target still pays for.
//   3. None fits: the probe stands (a preview is finished, resuming its
//      search).
// With qAT given, or F = 1, the motion is coded once at qAT (kProbeQat when
// 0) and a shortfall is an error.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "codec/core/params.h"
#include "codec/core/status.h"
#include "codec/residual/residual_coder.h"

namespace famc {

inline constexpr double kDefaultTargetBpvf = 2.0;
inline constexpr double kTargetFps = 25.0;  // FAMC convention for kbps
inline constexpr double kMaxTargetKbps = 1e9;
inline constexpr double kMaxTargetBpvf = 1e4;
inline constexpr int kProbeQat = 12;
inline constexpr int kMinProbeQat = 6;

struct RateTargetOptions {
  // At most one may be non-zero; both 0 = kDefaultTargetBpvf.
  double target_kbps = 0;  // 1024-bit kilobits per second at 25 fps, [0, kMaxTargetKbps]
  double target_bpvf = 0;  // bits per vertex per frame, [0, kMaxTargetBpvf]
  // The cross-field rule: not both set.
  Status Validate() const;
};

// The two parameters, for the table of a coder whose options struct is
// RateTargetOptions or derives from it.
template <class Options>
std::vector<ParamField<Options>> RateTargetParams() {
  return {RealParam<Options>("target_kbps", "kbps",
                             "rate target without frame 0 at 25 fps, 1024-bit kilobits (0: use target_bpvf)", 0,
                             kMaxTargetKbps, &RateTargetOptions::target_kbps),
          RealParam<Options>("target_bpvf", "bpvf", "rate target without frame 0 (0 and target_kbps 0: 2 bpvf)", 0,
                             kMaxTargetBpvf, &RateTargetOptions::target_bpvf)};
}

// The target in bytes without frame 0 for V vertices and F frames.
double TargetBytes(const RateTargetOptions& target, int num_vertices, int num_frames);

// The qAT lift's rule gives (clamp(qCoord + 7, 12, 18)) for the lift step
// with the same RMS error: lift's error at qCoord bits is
// range / ((2^qCoord - 1)·sqrt(12)), so qCoord_equivalent =
// log2(range / (e·sqrt(12))), range = mean component range of the residual.
int MatchedQatForError(double residual_range, double rms_error);

// Mean over x, y, z of the residual's component range and the RMS error of
// its reconstruction (MatchedQatForError's inputs).
std::pair<double, double> RangeAndError(const SignalBlock& residual, const SignalBlock& reconstruction);
// The first of the two alone.
double ResidualRange(const SignalBlock& residual);

// One coding of a rate-targeted coder at one motion candidate.
struct RateTargetedCoding {
  // The reconstruction always; the bytes empty when `finish` is set.
  ResidualEncoding encoding;
  // Set by a preview that stopped before its final pass: codes the bytes,
  // resuming the preview's search (may move from the candidate's residual).
  std::function<StatusOr<ResidualEncoding>()> finish;
  // Set by a coding asked to measure its error: ‖reconstruction -
  // residual‖², the sum RangeAndError forms, bit for bit.
  std::optional<double> squared_error;
};
using RateTargetedResult = std::variant<RateTargetedCoding, BudgetShortfall>;

// The rate control above, for a coder that implements CodeAt.
class RateTargetedResidualEncoder : public ResidualEncoder {
 public:
  RateTargetedResidualEncoder(std::string coder_name, RateTargetOptions target)
      : coder_name_(std::move(coder_name)), target_(target) {}
  StatusOr<ResidualChoice> Encode(const ResidualContext& ctx, int qat_option, MotionCandidates& motion) const final;
  StatusOr<CodedOrShortfall> EncodeAt(const ResidualContext& ctx, int qat, MotionCandidates& motion) const final;
  bool RateTargeted() const final { return true; }

 protected:
  // Codes candidate.residual ((F-1) x 3V, F >= 2) in at most about
  // budget_bytes (>= 1). may_preview: the coder may return a continuation
  // instead of its final pass. consume: it may move from candidate.residual.
  // measure_error (only for a coder whose MeasuresError is true): set
  // RateTargetedCoding::squared_error. reconstruct: somebody reads
  // encoding.reconstruction (else the coder may leave it empty: the same
  // bytes). BudgetShortfall when the budget is below the least the coder
  // needs, with candidate.residual as it was.
  virtual StatusOr<RateTargetedResult> CodeAt(MotionCandidate& candidate, const ResidualContext& ctx,
                                              int64_t budget_bytes, bool may_preview, bool consume, bool measure_error,
                                              bool reconstruct) const = 0;
  virtual bool Previews() const { return false; }
  // True: the coder measures its own error (CodeAt's measure_error), so
  // that the probe, when the caller wants no reconstruction, is coded
  // consuming its residual and makes no reconstruction (the encoder's peak
  // memory: the residual's range is taken before). False: the probe keeps
  // its residual and returns its reconstruction, which RangeAndError reads.
  virtual bool MeasuresError() const { return false; }
  // True (for a coder that does not measure its error): when the caller
  // wants no reconstruction and the candidates can make a residual again
  // (MotionCandidates::CanRestore), the probe is coded consuming its
  // residual (its range taken before), still returning its reconstruction,
  // from which the rate control subtracts the residual made again value by
  // value (MotionCandidates::SubtractResidual) for the error: the coder's
  // transform works in the residual's own storage instead of a copy, and
  // the residual is never whole next to the reconstruction (the encoder's
  // peak memory; the same doubles, so the same error and bytes).
  virtual bool ConsumesRestorableProbe() const { return false; }

 private:
  // The residual's budget at `candidate`: BudgetShortfall when the target
  // leaves nothing after the side information.
  std::variant<int64_t, BudgetShortfall> Budget(const ResidualContext& ctx, const MotionCandidate& candidate) const;
  // CodeAt with the budget at `candidate`. reconstruct: as CodeAt's; by
  // default what the caller wants, and for a coding that keeps its residual
  // (a probe: RangeAndError matches qAT to its error) always.
  StatusOr<RateTargetedResult> Attempt(MotionCandidate& candidate, const ResidualContext& ctx, bool may_preview,
                                       bool consume, bool measure_error = false,
                                       std::optional<bool> reconstruct = std::nullopt) const;

  std::string coder_name_;
  RateTargetOptions target_;
};

}  // namespace famc
