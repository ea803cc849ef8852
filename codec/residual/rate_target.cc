#include "codec/residual/rate_target.h"

#include <algorithm>
#include <cmath>

#include "codec/signal/residual_quantizer.h"

namespace famc {

Status RateTargetOptions::Validate() const {
  if (target_kbps > 0 && target_bpvf > 0)
    return InvalidArgumentError("famc options: target_kbps = " + std::to_string(target_kbps) + " and target_bpvf = " +
                                std::to_string(target_bpvf) + " are both set; give one rate target");
  return Status::Ok();
}

double TargetBytes(const RateTargetOptions& target, int num_vertices, int num_frames) {
  if (target.target_kbps > 0) return target.target_kbps * 1024.0 * num_frames / (8.0 * kTargetFps);
  const double bpvf = target.target_bpvf > 0 ? target.target_bpvf : kDefaultTargetBpvf;
  return bpvf * num_vertices * static_cast<double>(num_frames) / 8.0;
}

int MatchedQatForError(double residual_range, double rms_error) {
  if (!(residual_range > 0) || !(rms_error > 0)) return 18;  // nothing left to match: finest
  const double q = std::log2(residual_range / (rms_error * std::sqrt(12.0)));
  return std::clamp(static_cast<int>(std::lround(q)) + 7, 12, 18);
}

double ResidualRange(const SignalBlock& residual) {
  double range = 0;
  for (int j = 0; j < 3; ++j) {
    const StridedValues v = ComponentValues(residual, j);
    double lo = v[0], hi = v[0];
    for (size_t i = 1; i < v.count; ++i) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    range += (hi - lo) / 3.0;
  }
  return range;
}

namespace {
// The RMS error from ‖reconstruction - residual‖² over `values` values.
double RmsError(double squared_error, double values) { return std::sqrt(squared_error / values); }
}  // namespace

std::pair<double, double> RangeAndError(const SignalBlock& residual, const SignalBlock& reconstruction) {
  return {ResidualRange(residual),
          RmsError((reconstruction - residual).squaredNorm(), static_cast<double>(residual.size()))};
}

std::variant<int64_t, BudgetShortfall> RateTargetedResidualEncoder::Budget(const ResidualContext& ctx,
                                                                           const MotionCandidate& candidate) const {
  const int v_count = ctx.num_vertices, f_count = ctx.num_frames;
  const double target = TargetBytes(target_, v_count, f_count);
  const double side = static_cast<double>(candidate.side_bytes);
  const double budget = std::floor(target - side);
  if (budget >= 1) return static_cast<int64_t>(budget);
  const double kbps_per_byte = 8.0 * kTargetFps / (1024.0 * f_count);
  const double bpvf_per_byte = 8.0 / (static_cast<double>(v_count) * f_count);
  BudgetShortfall s;
  s.budget_bytes = static_cast<int64_t>(budget);
  s.needed_bytes = candidate.side_bytes;
  s.message = coder_name_ + ": target " + std::to_string(target * kbps_per_byte) + " kbps (" +
              std::to_string(target * bpvf_per_byte) + " bpvf, " + std::to_string(static_cast<int64_t>(target)) +
              " bytes without frame 0) leaves nothing for the residual: the side information (header, global "
              "motion, partition, affine at qAT=" +
              std::to_string(candidate.qat) + ", weights) alone is " + std::to_string(static_cast<int64_t>(side)) +
              " bytes (" + std::to_string(side * kbps_per_byte) + " kbps); raise the target or lower clusters/qAT";
  return s;
}

StatusOr<RateTargetedResult> RateTargetedResidualEncoder::Attempt(MotionCandidate& candidate,
                                                                  const ResidualContext& ctx, bool may_preview,
                                                                  bool consume, bool measure_error,
                                                                  std::optional<bool> reconstruct) const {
  auto budget = Budget(ctx, candidate);
  if (auto* s = std::get_if<BudgetShortfall>(&budget)) return RateTargetedResult(std::move(*s));
  ASSIGN_OR_RETURN(RateTargetedResult r, CodeAt(candidate, ctx, std::get<int64_t>(budget), may_preview, consume,
                                                measure_error, reconstruct.value_or(ctx.reconstruction || !consume)));
  if (auto* coded = std::get_if<RateTargetedCoding>(&r); coded != nullptr && measure_error && !coded->squared_error)
    return InternalError(coder_name_ + ": asked to measure its error, the coding returned none");
  return r;
}

StatusOr<ResidualEncoder::CodedOrShortfall> RateTargetedResidualEncoder::EncodeAt(const ResidualContext& ctx, int qat,
                                                                                  MotionCandidates& motion) const {
  RETURN_IF_ERROR(target_.Validate());
  ASSIGN_OR_RETURN(MotionCandidate * c, motion.At(qat));
  if (ctx.num_frames == 1) return CodedOrShortfall(ResidualChoice{qat, {}});
  ASSIGN_OR_RETURN(RateTargetedResult r, Attempt(*c, ctx, /*may_preview=*/false, /*consume=*/true));
  if (auto* s = std::get_if<BudgetShortfall>(&r)) return CodedOrShortfall(std::move(*s));
  return CodedOrShortfall(ResidualChoice{qat, std::get<RateTargetedCoding>(std::move(r)).encoding});
}

StatusOr<ResidualChoice> RateTargetedResidualEncoder::Encode(const ResidualContext& ctx, int qat_option,
                                                             MotionCandidates& motion) const {
  RETURN_IF_ERROR(target_.Validate());
  const auto done = [](int qat, RateTargetedCoding&& c) { return ResidualChoice{qat, std::move(c.encoding)}; };
  if (qat_option != 0 || ctx.num_frames == 1) {
    const int qat = qat_option != 0 ? qat_option : kProbeQat;
    ASSIGN_OR_RETURN(MotionCandidate * c, motion.At(qat));
    if (ctx.num_frames == 1) return ResidualChoice{qat, {}};
    ASSIGN_OR_RETURN(RateTargetedResult r, Attempt(*c, ctx, /*may_preview=*/false, /*consume=*/true));
    if (auto* s = std::get_if<BudgetShortfall>(&r)) return InvalidArgumentError(s->message);
    return done(qat, std::get<RateTargetedCoding>(std::move(r)));
  }
  // 1. The probe, coarser while its side information does not fit. A coder
  // that measures its own error codes it consuming its residual when the
  // caller wants no reconstruction (the range is taken first), as does one
  // whose probe the candidates can make again; the others keep the residual
  // for RangeAndError.
  const bool measured = !ctx.reconstruction && MeasuresError();
  // A probe that consumes its residual and returns its reconstruction, from
  // which the residual made again is subtracted for the error (the range is
  // taken first; ConsumesRestorableProbe).
  const bool restored = !ctx.reconstruction && !measured && ConsumesRestorableProbe() && motion.CanRestore();
  int probe = kProbeQat;
  double probe_range = 0;
  const auto attempt_probe = [&](MotionCandidate& c, bool may_preview) {
    if (measured || restored) probe_range = ResidualRange(c.residual);
    return Attempt(c, ctx, may_preview, /*consume=*/measured || restored, /*measure_error=*/measured,
                   /*reconstruct=*/ctx.reconstruction || !measured);
  };
  ASSIGN_OR_RETURN(MotionCandidate * probe_motion, motion.At(probe));
  ASSIGN_OR_RETURN(RateTargetedResult best, attempt_probe(*probe_motion, Previews()));
  while (std::holds_alternative<BudgetShortfall>(best) && probe - 2 >= kMinProbeQat) {
    motion.Discard(probe);
    probe -= 2;
    ASSIGN_OR_RETURN(probe_motion, motion.At(probe));
    ASSIGN_OR_RETURN(best, attempt_probe(*probe_motion, /*may_preview=*/false));
  }
  if (auto* s = std::get_if<BudgetShortfall>(&best)) return InvalidArgumentError(s->message);
  RateTargetedCoding& probe_coding = std::get<RateTargetedCoding>(best);
  if (probe != kProbeQat) return done(probe, std::move(probe_coding));
  // 2. The matched qAT, or the finest below it that the target pays for.
  const double values = static_cast<double>(ctx.num_frames - 1) * (3.0 * ctx.num_vertices);
  double restored_squared_error = 0;
  if (restored) {
    // reconstruction - residual in the reconstruction's storage (nobody
    // reads it again), the residual made again value by value: the sum
    // RangeAndError forms, bit for bit.
    SignalBlock difference = std::move(probe_coding.encoding.reconstruction);
    RETURN_IF_ERROR(motion.SubtractResidual(probe, &difference));
    restored_squared_error = difference.squaredNorm();
  }
  const auto [range, error] = measured   ? std::pair(probe_range, RmsError(*probe_coding.squared_error, values))
                              : restored ? std::pair(probe_range, RmsError(restored_squared_error, values))
                                         : RangeAndError(probe_motion->residual, probe_coding.encoding.reconstruction);
  // Nobody reads them again when the caller wants no reconstruction: the
  // probe's reconstruction, and its residual unless a continuation still
  // codes from it, are freed before the matched qAT is coded (the
  // encoder's peak memory).
  // A continuation's residual is freed too when the candidates can make it
  // again (Restore) should the probe stand.
  bool restore_probe = false;
  if (!ctx.reconstruction) {
    probe_coding.encoding.reconstruction = SignalBlock();
    restore_probe = probe_coding.finish && motion.CanRestore();
    if (!probe_coding.finish || restore_probe) probe_motion->residual = SignalBlock();
  }
  for (int qat = MatchedQatForError(range, error); qat > probe; --qat) {
    ASSIGN_OR_RETURN(MotionCandidate * c, motion.At(qat));
    ASSIGN_OR_RETURN(RateTargetedResult matched, Attempt(*c, ctx, /*may_preview=*/false, /*consume=*/true));
    if (auto* coded = std::get_if<RateTargetedCoding>(&matched)) {
      motion.Discard(probe);
      return done(qat, std::move(*coded));
    }
    motion.Discard(qat);
  }
  // 3. The probe stands.
  if (probe_coding.finish) {
    if (restore_probe) RETURN_IF_ERROR(motion.Restore(probe));
    ASSIGN_OR_RETURN(ResidualEncoding finished, probe_coding.finish());
    return ResidualChoice{probe, std::move(finished)};
  }
  return done(probe, std::move(probe_coding));
}

}  // namespace famc
