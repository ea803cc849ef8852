// Rate figures of a coded stream (DESIGN.md §7 "Rate").
//
// Every figure is computed from the sizes of the bytes the decoder actually
// reads, split into the categories of DESIGN.md §7 `bytes_by_chunk`. The
// FAMC-comparable figures leave frame 0 out: FAMC's own stream does not carry
// the first frame, which a static mesh coder sends (DESIGN.md §4.7); the
// `*_with_frame0` figures count every byte.
//
// Definitions (V vertices, F frames, B bytes, fps frames per second):
//   bpvf       = 8·B / (V·F)                bits per vertex per frame
//   kbps       = 8·B·fps / (1024·F)         FAMC convention: 1024-bit kilobits
//   kbps_1000  = 8·B·fps / (1000·F)         SI kilobits
// with B = bytes − bytes_frame0 for the FAMC-comparable figures and B = bytes
// for the `_with_frame0` ones. F is the number of frames of the sequence in
// both cases (frame 0 included), as the reference encoder divides by it.
// Example: 1 bpvf at 25 fps is 3030·25/1024 = 73.97 kbps on Chicken (V = 3030)
// and 70.90 kbps on Cow (V = 2904).
#pragma once

#include <array>
#include <cstdint>

#include "codec/core/status.h"

namespace famc {

// The byte categories of a stream (DESIGN.md §7 bytes_by_chunk). The value is
// the index into StreamBytes::by_category and RateFigures::bytes_by_chunk.
enum class RateCategory {
  kHeader = 0,    // container header and per-chunk framing (type, length, CRC)
  kFrame0,        // the key frame (static mesh coder)
  kGlobalMotion,  // per-frame barycenter trajectory
  kPartition,     // cluster id per vertex
  kAffine,        // per-cluster affine motion
  kWeights,       // skinning weights
  kResidual,      // residual coder output
  kExternal,      // an external codec's stream file (codec/external), frame 0 excepted when the encoder reported it
};
inline constexpr int kNumRateCategories = 8;

// "header", "frame0", "global_motion", "partition", "affine", "weights",
// "residual", "external" (the names used in results JSON); "unknown" for a
// value outside the enum.
const char* RateCategoryName(RateCategory c);

// Byte counts of one stream, per category.
struct StreamBytes {
  std::array<uint64_t, kNumRateCategories> by_category{};  // bytes, index = RateCategory

  uint64_t& operator[](RateCategory c) { return by_category[static_cast<int>(c)]; }
  uint64_t operator[](RateCategory c) const { return by_category[static_cast<int>(c)]; }
  // Sum over every category, bytes.
  uint64_t total() const;
};

struct RateOptions {
  double fps = 25.0;  // frames per second of playback (FAMC convention: 25), Hz

  // fps must be finite and in (0, kMaxFps = 1e6] (codec/mesh/animation.h).
  Status Validate() const;
};

struct RateFigures {
  uint64_t bytes = 0;                                         // whole stream, bytes
  uint64_t bytes_frame0 = 0;                                  // frame-0 category, bytes
  std::array<uint64_t, kNumRateCategories> bytes_by_chunk{};  // bytes, index = RateCategory
  // Without frame 0 (FAMC-comparable).
  double bpvf = 0;       // bits / (V·F)
  double kbps = 0;       // 1024-bit kilobits per second
  double kbps_1000 = 0;  // 1000-bit kilobits per second
  // With frame 0 (every byte of the stream).
  double bpvf_with_frame0 = 0;       // bits / (V·F)
  double kbps_with_frame0 = 0;       // 1024-bit kilobits per second
  double kbps_1000_with_frame0 = 0;  // 1000-bit kilobits per second
  double fps = 25.0;                 // the frame rate the kbps figures assume, Hz
  // Whether bytes_frame0 is known. An external codec's frame-0 share is
  // unknown unless its encoder reports it: then bytes_frame0 is 0 and the
  // figures without frame 0 (bpvf, kbps, kbps_1000) are NaN; compare only
  // the *_with_frame0 figures of such a point.
  bool frame0_known = true;
};

// Rate figures of a stream of `bytes` for an animation of `num_vertices` x
// `num_frames`. Errors (InvalidArgument): num_vertices or num_frames <= 0,
// options invalid, or a byte total that overflows 64 bits.
StatusOr<RateFigures> ComputeRate(const StreamBytes& bytes, int num_vertices, int num_frames,
                                  const RateOptions& options = {});

// The same figures with frame 0's share unknown (frame0_known = false): the
// with-frame-0 figures of every byte in `bytes`, the others NaN.
StatusOr<RateFigures> ComputeRateFrame0Unknown(const StreamBytes& bytes, int num_vertices, int num_frames,
                                               const RateOptions& options = {});

}  // namespace famc
