#include "codec/metrics/rate.h"

#include <cmath>
#include <limits>
#include <string>

#include "codec/mesh/animation.h"

namespace famc {

const char* RateCategoryName(RateCategory c) {
  switch (c) {
    case RateCategory::kHeader:
      return "header";
    case RateCategory::kFrame0:
      return "frame0";
    case RateCategory::kGlobalMotion:
      return "global_motion";
    case RateCategory::kPartition:
      return "partition";
    case RateCategory::kAffine:
      return "affine";
    case RateCategory::kWeights:
      return "weights";
    case RateCategory::kResidual:
      return "residual";
    case RateCategory::kExternal:
      return "external";
  }
  return "unknown";
}

uint64_t StreamBytes::total() const {
  uint64_t sum = 0;
  for (uint64_t b : by_category) sum += b;
  return sum;
}

Status RateOptions::Validate() const {
  if (!std::isfinite(fps) || fps <= 0 || fps > kMaxFps) {
    return InvalidArgumentError("rate options: fps = " + std::to_string(fps) +
                                " must be in (0, 1e6] frames per second");
  }
  return Status::Ok();
}

StatusOr<RateFigures> ComputeRate(const StreamBytes& bytes, int num_vertices, int num_frames,
                                  const RateOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  if (num_vertices <= 0 || num_frames <= 0) {
    return InvalidArgumentError("rate: need num_vertices > 0 and num_frames > 0, got V = " +
                                std::to_string(num_vertices) + ", F = " + std::to_string(num_frames));
  }
  // Checked sum: a corrupt size table must not wrap around to a small rate.
  uint64_t total = 0;
  for (int c = 0; c < kNumRateCategories; ++c) {
    const uint64_t b = bytes.by_category[c];
    if (b > std::numeric_limits<uint64_t>::max() - total) {
      return InvalidArgumentError(std::string("rate: byte total overflows 64 bits at category ") +
                                  RateCategoryName(static_cast<RateCategory>(c)));
    }
    total += b;
  }

  RateFigures r;
  r.bytes = total;
  r.bytes_frame0 = bytes[RateCategory::kFrame0];
  r.bytes_by_chunk = bytes.by_category;
  r.fps = options.fps;

  const double vf = static_cast<double>(num_vertices) * num_frames;
  const double bits_all = 8.0 * static_cast<double>(total);
  const double bits_no0 = 8.0 * static_cast<double>(total - r.bytes_frame0);
  const double per_second = options.fps / num_frames;  // bits -> bits per second
  r.bpvf = bits_no0 / vf;
  r.kbps = bits_no0 * per_second / 1024.0;
  r.kbps_1000 = bits_no0 * per_second / 1000.0;
  r.bpvf_with_frame0 = bits_all / vf;
  r.kbps_with_frame0 = bits_all * per_second / 1024.0;
  r.kbps_1000_with_frame0 = bits_all * per_second / 1000.0;
  return r;
}

StatusOr<RateFigures> ComputeRateFrame0Unknown(const StreamBytes& bytes, int num_vertices, int num_frames,
                                               const RateOptions& options) {
  if (bytes[RateCategory::kFrame0] != 0)
    return InvalidArgumentError("rate: frame 0's share is unknown but the frame0 category holds " +
                                std::to_string(bytes[RateCategory::kFrame0]) + " bytes");
  ASSIGN_OR_RETURN(RateFigures r, ComputeRate(bytes, num_vertices, num_frames, options));
  r.frame0_known = false;
  r.bpvf = r.kbps = r.kbps_1000 = std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace famc
