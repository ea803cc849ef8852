// The ONE place where figures become JSON (STYLE.md lesson 8: one schema,
// defined once). The CLI's info/encode/metrics output, the runner's results
// files and any console table all go through these functions, so a field has
// one name everywhere. Units are in the names or stated below; the schema of
// results files is documented in results/README.md.
//
// Field names (every number is a JSON number; NaN becomes null):
//   Distortion   kg, kg_vertex_mean (percent), kg_denominator,
//                kg_vertex_mean_denominator, rmse, max_err, diag0 (input
//                units), rmse_rel, da_vertex, da_surface (relative to diag0),
//                per_frame_rmse, per_frame_surface_rms (arrays, input units)
//   RateFigures  bytes, bytes_frame0, bytes_by_chunk {header, frame0, ...},
//                bpvf, kbps, kbps_1000 (without frame 0, FAMC-comparable),
//                bpvf_with_frame0, kbps_with_frame0, kbps_1000_with_frame0, fps
//   StreamInfo   format_version, coder (descriptor), coder_name, coder_id,
//                num_vertices, num_frames, num_triangles, fps, bytes,
//                header_bytes, bytes_by_category {...},
//                chunks [{index, type, offset, payload_bytes}]
//   AnimationFacts  source, format, num_vertices, num_frames, num_triangles,
//                fps, bbox_frame0 {min, max}, bbox_all_frames {min, max},
//                diag0 (input units)
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "codec/mesh/animation.h"
#include "codec/metrics/distortion.h"
#include "codec/metrics/rate.h"
#include "codec/pipeline/pipeline.h"

namespace famc {

// Key order is kept as written (results files read top-down: facts, rate,
// distortion), hence ordered_json rather than nlohmann::json.
using FiguresJson = nlohmann::ordered_json;

// What is known about an input sequence before coding it.
struct AnimationFacts {
  std::string source;           // file or folder it was read from
  std::string format;           // "obj", "pc2", "mdd", "md2", "famc"
  int num_vertices = 0;         // V
  int num_frames = 0;           // F
  int num_triangles = 0;        // T
  double fps = 25.0;            // frames per second, Hz
  BoundingBox bbox_frame0;      // input units
  BoundingBox bbox_all_frames;  // input units
  double diag0 = 0;             // frame 0's bounding-box diagonal, input units
};

// Precondition: animation.Validate() is OK (V, F > 0).
AnimationFacts DescribeAnimation(const Animation& animation, const std::string& format);

FiguresJson ToJson(const AnimationFacts& facts);
// Every distortion figure: DistortionScalarsJson's, then DistortionPerFrameJson's.
FiguresJson ToJson(const Distortion& distortion);
// The scalar figures only (what a results point holds) ...
FiguresJson DistortionScalarsJson(const Distortion& distortion);
// ... and the per-frame series only: {per_frame_rmse, per_frame_surface_rms}
// (a results file's "per_frame" section).
FiguresJson DistortionPerFrameJson(const Distortion& distortion);
FiguresJson ToJson(const RateFigures& rate);
FiguresJson ToJson(const StreamBytes& bytes);  // {header: n, frame0: n, ...}
FiguresJson ToJson(const StreamInfo& info);

// The unit of every field of the objects above, one entry per field name:
// {"unit": "..."} plus, where the unit alone does not define the figure, what
// it assumes (kbps: "bits_per_kilobit", "fps", "includes_frame0"). `fps` is
// the frame rate of the rates (nullopt: written as null, when the figures of
// one file disagree). results/README.md ("units") lists them.
FiguresJson RateUnitsJson(std::optional<double> fps);
FiguresJson DistortionScalarUnitsJson();
FiguresJson DistortionPerFrameUnitsJson();
FiguresJson AnimationFactsUnitsJson();

// The console form of the same JSON: one "key: value" line per leaf, nested
// keys joined with '.', arrays of up to `max_array` numbers inline, longer
// ones summarised as "<n> values, min .. max (--json for all)".
std::string FiguresText(const FiguresJson& figures, size_t max_array = 12);

}  // namespace famc
