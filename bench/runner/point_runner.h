// One point of a sweep (DESIGN.md §10): Encode -> bytes -> Decode(bytes) ->
// ComputeDistortion(input, decoded) + ComputeRate, timed.
#pragma once

#include "bench/runner/config.h"
#include "bench/runner/results.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// Runs `plan` on `input` (its sequence, as LoadSequence gives it): a warm-up
// run when config.repetitions > 1, then config.repetitions timed runs of the
// whole chain, with the config's metric and rate options. The figures come
// from the decoder's output, never the encoder's reconstruction; the timings
// are pooled over the timed runs; peak_rss_bytes is the process's peak
// after the point (shared by points that run at once). Errors: the coder's
// and the codec's, and kInternal when the stream differs between runs (a
// non-deterministic encoder). With `decoded`, the decoder's output of the
// last run is left there (what `famcbench report` shows in its viewer).
StatusOr<PointResult> RunPoint(const PlannedPoint& plan, const Animation& input, const SweepConfig& config,
                               const CoderRegistry& registry, Animation* decoded = nullptr);

}  // namespace famc
