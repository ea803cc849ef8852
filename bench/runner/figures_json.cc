#include "bench/runner/figures_json.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace famc {
namespace {

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }
nlohmann::ordered_json Box(const BoundingBox& b) { return {{"min", Vec(b.min)}, {"max", Vec(b.max)}}; }

// Numbers print with enough digits to compare runs, without trailing noise.
std::string Number(const nlohmann::ordered_json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_null()) return "n/a";
  std::ostringstream s;
  s.precision(8);
  s << v.get<double>();
  return s.str();
}

void Flatten(const nlohmann::ordered_json& j, const std::string& prefix, size_t max_array, std::string* out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      Flatten(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), max_array, out);
    return;
  }
  std::string value;
  if (j.is_array()) {
    const bool numeric = std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_number(); });
    if (!numeric) {
      for (size_t i = 0; i < j.size(); ++i) Flatten(j[i], prefix + "[" + std::to_string(i) + "]", max_array, out);
      return;
    }
    if (j.size() <= max_array) {
      for (const auto& e : j) value += (value.empty() ? "" : " ") + Number(e);
    } else {
      double lo = j[0].get<double>(), hi = lo;
      for (const auto& e : j) {
        lo = std::min(lo, e.get<double>());
        hi = std::max(hi, e.get<double>());
      }
      value = std::to_string(j.size()) + " values, " + Number(lo) + " .. " + Number(hi) + " (--json for all)";
    }
  } else if (j.is_string()) {
    value = j.get<std::string>();
  } else if (j.is_boolean()) {
    value = j.get<bool>() ? "true" : "false";
  } else {
    value = Number(j);
  }
  *out += prefix + ": " + value + "\n";
}

}  // namespace

AnimationFacts DescribeAnimation(const Animation& animation, const std::string& format) {
  AnimationFacts f;
  f.source = animation.metadata().source;
  f.format = format;
  f.num_vertices = animation.num_vertices();
  f.num_frames = animation.num_frames();
  f.num_triangles = animation.num_triangles();
  f.fps = animation.metadata().fps;
  f.bbox_frame0 = animation.FrameBoundingBox(0);
  f.bbox_all_frames = animation.BoundingBoxAllFrames();
  f.diag0 = f.bbox_frame0.Diagonal();
  return f;
}

nlohmann::ordered_json ToJson(const AnimationFacts& f) {
  return {{"source", f.source},
          {"format", f.format},
          {"num_vertices", f.num_vertices},
          {"num_frames", f.num_frames},
          {"num_triangles", f.num_triangles},
          {"fps", f.fps},
          {"bbox_frame0", Box(f.bbox_frame0)},
          {"bbox_all_frames", Box(f.bbox_all_frames)},
          {"diag0", f.diag0}};
}

nlohmann::ordered_json DistortionScalarsJson(const Distortion& d) {
  return {{"kg", d.kg},
          {"kg_vertex_mean", d.kg_vertex_mean},
          {"kg_denominator", d.kg_denominator},
          {"kg_vertex_mean_denominator", d.kg_vertex_mean_denominator},
          {"rmse", d.rmse},
          {"rmse_rel", d.rmse_rel},
          {"da_vertex", d.da_vertex},
          {"da_surface", d.da_surface},
          {"max_err", d.max_err},
          {"diag0", d.diag0}};
}

nlohmann::ordered_json DistortionPerFrameJson(const Distortion& d) {
  return {{"per_frame_rmse", d.per_frame_rmse}, {"per_frame_surface_rms", d.per_frame_surface_rms}};
}

nlohmann::ordered_json ToJson(const Distortion& d) {
  nlohmann::ordered_json j = DistortionScalarsJson(d);
  const nlohmann::ordered_json series = DistortionPerFrameJson(d);
  for (auto it = series.begin(); it != series.end(); ++it) j[it.key()] = *it;
  return j;
}

nlohmann::ordered_json ToJson(const StreamBytes& b) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int c = 0; c < kNumRateCategories; ++c) j[RateCategoryName(static_cast<RateCategory>(c))] = b.by_category[c];
  return j;
}

nlohmann::ordered_json ToJson(const RateFigures& r) {
  StreamBytes by_chunk;
  by_chunk.by_category = r.bytes_by_chunk;
  return {{"bytes", r.bytes},
          {"bytes_frame0", r.bytes_frame0},
          {"frame0_known", r.frame0_known},
          {"bytes_by_chunk", ToJson(by_chunk)},
          {"bpvf", r.bpvf},
          {"kbps", r.kbps},
          {"kbps_1000", r.kbps_1000},
          {"bpvf_with_frame0", r.bpvf_with_frame0},
          {"kbps_with_frame0", r.kbps_with_frame0},
          {"kbps_1000_with_frame0", r.kbps_1000_with_frame0},
          {"fps", r.fps}};
}

nlohmann::ordered_json ToJson(const StreamInfo& info) {
  nlohmann::ordered_json chunks = nlohmann::ordered_json::array();
  for (const ChunkInfo& c : info.chunks)
    chunks.push_back({{"index", c.index},
                      {"type", ChunkTypeName(c.type)},
                      {"offset", c.offset},
                      {"payload_bytes", c.payload_bytes}});
  const StreamHeader& h = info.header;
  return {{"format_version", h.format_version},
          {"coder", info.descriptor},
          {"coder_name", h.coder_name},
          {"coder_id", static_cast<int>(h.coder_id)},
          {"num_vertices", h.num_vertices},
          {"num_frames", h.num_frames},
          {"num_triangles", h.num_triangles},
          {"fps", h.fps},
          {"bytes", info.total_bytes},
          {"header_bytes", info.header_bytes},
          {"bytes_by_category", ToJson(info.stream_bytes)},
          {"chunks", chunks}};
}

// Unit names are spelled out ("byte", "percent") rather than symbols, so a
// reader needs no convention; lengths are those of the input file's positions.
namespace {

constexpr const char* kLength = "input length unit";
constexpr const char* kRelative = "fraction of diag0";

nlohmann::ordered_json Unit(const char* unit) { return {{"unit", unit}}; }

// The rates without and with frame 0: a unit plus what it assumes.
nlohmann::ordered_json RateUnit(const char* unit, std::optional<int> bits_per_kilobit, std::optional<double> fps,
                                bool includes_frame0) {
  nlohmann::ordered_json j = Unit(unit);
  if (bits_per_kilobit) {
    j["bits_per_kilobit"] = *bits_per_kilobit;
    j["fps"] = fps ? nlohmann::ordered_json(*fps) : nlohmann::ordered_json(nullptr);
  }
  j["includes_frame0"] = includes_frame0;
  return j;
}

}  // namespace

nlohmann::ordered_json RateUnitsJson(std::optional<double> fps) {
  constexpr const char* kBpvf = "bit per vertex per frame";
  constexpr const char* kKbps = "kilobit per second";
  return {{"bytes", Unit("byte")},
          {"bytes_frame0", Unit("byte")},
          {"frame0_known", {{"unit", "boolean"},
                            {"meaning", "false: an external codec that did not report its frame-0 bytes; the "
                                        "figures without frame 0 are null and only the *_with_frame0 ones compare"}}},
          {"bytes_by_chunk", Unit("byte")},
          {"bpvf", RateUnit(kBpvf, std::nullopt, fps, false)},
          {"kbps", RateUnit(kKbps, 1024, fps, false)},
          {"kbps_1000", RateUnit(kKbps, 1000, fps, false)},
          {"bpvf_with_frame0", RateUnit(kBpvf, std::nullopt, fps, true)},
          {"kbps_with_frame0", RateUnit(kKbps, 1024, fps, true)},
          {"kbps_1000_with_frame0", RateUnit(kKbps, 1000, fps, true)},
          {"fps", Unit("Hz")}};
}

nlohmann::ordered_json DistortionScalarUnitsJson() {
  return {{"kg", Unit("percent")},           {"kg_vertex_mean", Unit("percent")},
          {"kg_denominator", Unit(kLength)}, {"kg_vertex_mean_denominator", Unit(kLength)},
          {"rmse", Unit(kLength)},           {"rmse_rel", Unit(kRelative)},
          {"da_vertex", Unit(kRelative)},    {"da_surface", Unit(kRelative)},
          {"max_err", Unit(kLength)},        {"diag0", Unit(kLength)}};
}

nlohmann::ordered_json DistortionPerFrameUnitsJson() {
  return {{"per_frame_rmse", Unit(kLength)}, {"per_frame_surface_rms", Unit(kLength)}};
}

nlohmann::ordered_json AnimationFactsUnitsJson() {
  return {{"num_vertices", Unit("count")},  {"num_frames", Unit("count")},
          {"num_triangles", Unit("count")}, {"fps", Unit("Hz")},
          {"bbox_frame0", Unit(kLength)},   {"bbox_all_frames", Unit(kLength)},
          {"diag0", Unit(kLength)}};
}

std::string FiguresText(const nlohmann::ordered_json& figures, size_t max_array) {
  std::string out;
  Flatten(figures, "", max_array, &out);
  return out;
}

}  // namespace famc
