// Test helper of the results tests: a point with every figure set.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "bench/runner/results.h"

namespace famc::testing {

// A point of coder `label` at qCoord `q` (swept) with parameters of each
// type (integers, reals, a string), a NaN figure (da_surface, not computed),
// per-frame series, timings and two stages.
inline PointResult MakePoint(const std::string& sequence, const std::string& label, double q) {
  PointResult p;
  p.sequence = sequence;
  p.label = label;
  p.coder = label;
  p.descriptor = label + ":qCoord=" + std::to_string(static_cast<int>(q)) + ",qAT=12";
  p.params = {PointParam::Integer("qCoord", static_cast<int64_t>(q)), PointParam::Integer("qAT", 12),
              PointParam::Real("globalRMSE", 0.0025), PointParam::Real("scale", 2.0), PointParam::String("tag", "a b")};
  p.swept = p.params[0];
  p.rate.bytes = 12345;
  p.rate.bytes_frame0 = 2000;
  p.rate.bytes_by_chunk = {40, 2000, 300, 200, 900, 800, 8105};
  p.rate.bpvf = 1.0 / 3.0;
  p.rate.kbps = 123.456789012345;
  p.rate.kbps_1000 = 126.4;
  p.rate.bpvf_with_frame0 = 0.4;
  p.rate.kbps_with_frame0 = 150.25;
  p.rate.kbps_1000_with_frame0 = 153.9;
  p.distortion.kg = 0.1 * q;
  p.distortion.kg_vertex_mean = 0.07;
  p.distortion.kg_denominator = 730.1;
  p.distortion.kg_vertex_mean_denominator = 4556.8;
  p.distortion.rmse = 1e-3;
  p.distortion.rmse_rel = 2e-5;
  p.distortion.da_vertex = 1.5e-5;
  p.distortion.da_surface = std::numeric_limits<double>::quiet_NaN();  // not computed
  p.distortion.max_err = 0.01;
  p.distortion.diag0 = 50.5;
  p.distortion.per_frame_rmse = {0, 1e-3, 2e-3};
  p.timings.repetitions = 3;
  p.timings.encode_seconds = {1.5, 1.25, 2.0};
  p.timings.decode_seconds = {0.5, 0.25, 0.75};
  p.timings.metrics_seconds = {0.1, 0.1, 0.2};
  p.timings.stages = {{"segmentation", {0.8, 0.7, 0.9}}, {"affine", {0.1, 0.1, 0.1}}};
  p.peak_rss_bytes = 123456789;
  return p;
}

}  // namespace famc::testing
