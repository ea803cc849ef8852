// Distortion of a decoded animation against its original (DESIGN.md §7).
//
// A is the original, Â the decoded animation, both F frames x V vertices
// (Animation layout, codec/mesh/animation.h); a_fv is vertex v of frame f.
// diag0 is the diagonal of the ORIGINAL frame 0's bounding box, the scale of
// every relative figure. Definitions:
//
//   e_f        = Σ_v ‖a_fv − â_fv‖²                         (frame f's squared error)
//   kg         = 100·sqrt(Σ_f e_f) / ‖A − E(A)‖_F, E(A)_fv = c_f = (1/V) Σ_v a_fv
//                (Karni–Gotsman, frame-centroid variant most papers use)
//   kg_vertex_mean = the same with E(A)_fv = m_v = (1/F) Σ_f a_fv
//                (the variant of the reference software's LD code)
//   rmse       = sqrt(Σ_f e_f / (V·F))                       input units
//   rmse_rel   = rmse / diag0
//   per_frame_rmse[f] = sqrt(e_f / V)                        input units
//   da_vertex  = (1/F) Σ_f per_frame_rmse[f] / diag0          (est.)
//   da_surface = (1/F) Σ_f S_f / diag0                       (est.)
//                S_f = symmetric RMS surface distance between frame f of A and
//                of Â, sampled at step = surface_step_fraction·diag0 (exact
//                definition in codec/metrics/surface_distance.h)
//   max_err    = max_f,v ‖a_fv − â_fv‖                       (L∞, input units)
//
// If a KG denominator is 0 (A equals its own E(A)), that kg is 0 when A = Â
// and +inf otherwise.
//
// Numerics: every per-frame sum is accumulated in double in vertex order (or
// sample order) by one thread, and frames are combined in frame order, so the
// figures are bit-identical whatever the number of OpenMP threads. Means are
// subtracted before squaring (two passes), never Σx² − (Σx)²/n.
#pragma once

#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

struct DistortionOptions {
  // Compute da_surface (needs triangles; costs far more than the vertex
  // figures). false: da_surface and per_frame_surface_rms are NaN / empty.
  bool surface = true;
  // Surface sampling step, as a fraction of the original frame 0's bounding-box
  // diagonal (dimensionless); allowed range [1e-4, 1].
  double surface_step_fraction = 0.005;

  // Names the bad field and its allowed range.
  Status Validate() const;
};

struct Distortion {
  double kg = 0;                          // percent: 100·‖A−Â‖_F / ‖A − E(A)‖_F, E(A) = frame centroids
  double kg_vertex_mean = 0;              // percent: same with E(A) = each vertex's temporal mean
  double kg_denominator = 0;              // ‖A − E(A)‖_F (frame centroid), input units; Chicken ~730.1
  double kg_vertex_mean_denominator = 0;  // ‖A − E(A)‖_F (vertex mean), input units; Chicken ~4556.8
  double rmse = 0;                        // sqrt(Σ‖a−â‖² / (V·F)), input units
  double rmse_rel = 0;                    // rmse / diag0 (dimensionless)
  double da_vertex = 0;                   // mean over frames of per-frame vertex RMSE / diag0 (dimensionless)
  double da_surface = 0;                  // mean over frames of symmetric RMS surface distance / diag0
                                          // (dimensionless; NaN if not computed)
  double max_err = 0;                     // largest vertex distance over all frames (L∞), input units
  double diag0 = 0;                       // frame 0's bounding-box diagonal of the ORIGINAL, input units
  std::vector<double> per_frame_rmse;     // F values, input units
  std::vector<double> per_frame_surface_rms;  // F values of S_f, input units (empty if not computed)
};

// Compares `decoded` against `original`.
// Errors (InvalidArgument, naming what is wrong):
//  - invalid options;
//  - either animation fails Animation::Validate (e.g. a NaN in decoded: the
//    message names "decoded", the frame and the vertex);
//  - different frame or vertex counts (the message gives both counts);
//  - frame 0 of the original has a zero bounding-box diagonal (relative
//    figures undefined);
//  - options.surface and the original has no triangles. The decoded surface
//    uses the decoded animation's triangles, or the original's when decoded
//    has none (constant connectivity: decoders may not repeat it);
//  - options.surface and a frame would need more than kMaxSurfaceSamples
//    samples (codec/metrics/surface_distance.h).
// Runs the frames in parallel with OpenMP; results do not depend on the
// thread count.
StatusOr<Distortion> ComputeDistortion(const Animation& original, const Animation& decoded,
                                       const DistortionOptions& options = {});

}  // namespace famc
