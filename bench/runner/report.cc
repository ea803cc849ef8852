#include "bench/runner/report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <unistd.h>
#include <zlib.h>

#include "bench/runner/compare.h"
#include "bench/runner/config.h"
#include "bench/runner/json_text.h"
#include "bench/runner/point_runner.h"
#include "bench/runner/results.h"
#include "bench/runner/results_runs.h"
#include "bench/runner/sequence_input.h"
#include "codec/core/file_io.h"

namespace famc {
namespace fs = std::filesystem;

Status ReportOptions::Validate() const {
  if (results.empty()) return InvalidArgumentError("report: no results file given");
  if (output_dir.empty()) return InvalidArgumentError("report: no output folder given (-o DIR)");
  if (assets.web_dir.empty() || assets.js_dir.empty())
    return InvalidArgumentError("report: the asset folders are not set");
  return Status::Ok();
}

namespace {

// The grid of one frame's integers: per axis, min and step (0 when the axis
// is flat: every value is min).
struct PositionGrid {
  double min[3] = {0, 0, 0};
  double step[3] = {0, 0, 0};
  // RMS length of the rounding error of a uniform quantizer on this grid:
  // sqrt(sum_k step_k^2 / 12).
  double RmsError() const;
};

double PositionGrid::RmsError() const {
  double s = 0;
  for (double st : step) s += st * st / 12.0;
  return std::sqrt(s);
}

// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string Base64(const std::vector<uint8_t>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t v = (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (const size_t rest = bytes.size() - i; rest > 0) {
    const uint32_t v = (uint32_t{bytes[i]} << 16) | (rest == 2 ? uint32_t{bytes[i + 1]} << 8 : 0);
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The library files the pages load, relative to ReportAssets::js_dir, and
// where they go in the site; the Debian package that has each.
struct LibraryFile {
  const char* source;
  const char* target;
  const char* package;
};
constexpr LibraryFile kLibraries[] = {
    {"three/build/three.min.js", "lib/three.min.js", "libjs-three"},
    {"three/examples/js/controls/OrbitControls.js", "lib/OrbitControls.js", "libjs-three"},
    {"chart.js/chart.min.js", "lib/chart.min.js", "libjs-chart.js"},
};
// The pages of ReportAssets::web_dir copied into the site.
constexpr const char* kWebFiles[] = {"index.html", "sequence.html", "viewer.html", "report.css",
                                     "common.js",  "index.js",      "sequence.js", "viewer.js"};

// The colour of each coder label: report/web/colors.json (shared with
// scripts/plot_rd.py): {"fixed": {label: "#rrggbb"}, "extra": ["#rrggbb", ...]}.
struct Colors {
  std::map<std::string, std::string> fixed;
  std::vector<std::string> extra;
};

StatusOr<Colors> ReadColors(const std::string& path) {
  ASSIGN_OR_RETURN(const FiguresJson j, ReadJsonFile(path));
  Colors c;
  if (!j.is_object() || !j.contains("fixed") || !j["fixed"].is_object() || !j.contains("extra") ||
      !j["extra"].is_array() || j["extra"].empty())
    return InvalidArgumentError(path + ": expected {\"fixed\": {label: colour}, \"extra\": [colour, ...]}");
  for (const auto& [k, v] : j["fixed"].items()) {
    if (!v.is_string()) return InvalidArgumentError(path + ": fixed." + k + ": not a string");
    c.fixed[k] = v.get<std::string>();
  }
  for (const auto& v : j["extra"]) {
    if (!v.is_string()) return InvalidArgumentError(path + ": extra: not a string");
    c.extra.push_back(v.get<std::string>());
  }
  return c;
}

std::string ColorOf(const Colors& colors, const std::string& label) {
  if (auto it = colors.fixed.find(label); it != colors.fixed.end()) return it->second;
  uint32_t h = 2166136261u;  // FNV-1a: the same label gets the same colour in every report
  for (unsigned char ch : label) h = (h ^ ch) * 16777619u;
  return colors.extra[h % colors.extra.size()];
}

// One results file of the report.
struct Run {
  ResultsInput input;
  ResultsFile file;
  FiguresJson json;  // ToJson(file): what the pages read
};

// A point chosen for a 3D player.
struct ViewerChoice {
  size_t run = 0;
  size_t point = 0;  // into Run::file.points
  std::string name;  // "SEQ/LABEL:key=value"
  bool by_default = false;
};

std::string SweptText(const std::optional<PointParam>& swept) {
  if (!swept) return "";
  std::ostringstream s;
  s.precision(17);
  if (swept->type == PointParam::Type::kString)
    s << swept->text;
  else if (swept->type == PointParam::Type::kInteger)
    s << swept->integer;
  else
    s << swept->real;
  return swept->key + "=" + s.str();
}

std::string CurveName(const std::vector<Run>& runs, size_t run, const std::string& label) {
  return runs.size() > 1 ? runs[run].input.name + "/" + label : label;
}

std::string PointName(const std::vector<Run>& runs, size_t run, const PointResult& p) {
  std::string name = p.sequence + "/" + CurveName(runs, run, p.label);
  if (p.swept) name += ":" + SweptText(p.swept);
  return name;
}

// Whether `text` (from a --viewer) names the value of `swept`: the same
// number (8 matches 8.0) or the same string.
bool SweptMatches(const PointParam& swept, const std::string& key, const std::string& text) {
  if (swept.key != key) return false;
  if (swept.type == PointParam::Type::kString) return swept.text == text;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && v == swept.number();
}

StatusOr<ViewerChoice> FindViewer(const std::vector<Run>& runs, const std::string& spec) {
  const size_t slash = spec.find('/');
  const size_t colon = spec.find(':', slash == std::string::npos ? 0 : slash);
  if (slash != std::string::npos && slash > 0) {
    const std::string sequence = spec.substr(0, slash);
    const std::string curve =
        spec.substr(slash + 1, colon == std::string::npos ? std::string::npos : colon - slash - 1);
    std::string key, value;
    if (colon != std::string::npos) {
      const std::string kv = spec.substr(colon + 1);
      const size_t eq = kv.find('=');
      if (eq != std::string::npos) {
        key = kv.substr(0, eq);
        value = kv.substr(eq + 1);
      }
    }
    for (size_t r = 0; r < runs.size(); ++r) {
      const auto& points = runs[r].file.points;
      for (size_t i = 0; i < points.size(); ++i) {
        const PointResult& p = points[i];
        if (p.sequence != sequence || CurveName(runs, r, p.label) != curve) continue;
        const bool match =
            colon == std::string::npos ? !p.swept : (p.swept && !key.empty() && SweptMatches(*p.swept, key, value));
        if (match) return ViewerChoice{r, i, PointName(runs, r, p), false};
      }
    }
  }
  // Not found: list the points that come nearest (the curve's, else the
  // sequence's, else every point), at most 40.
  std::vector<std::string> all, same_sequence, same_curve;
  const std::string seq_prefix = slash == std::string::npos ? spec : spec.substr(0, slash);
  const std::string curve_prefix = colon == std::string::npos ? spec : spec.substr(0, colon);
  for (size_t r = 0; r < runs.size(); ++r)
    for (const PointResult& p : runs[r].file.points) {
      const std::string name = PointName(runs, r, p);
      all.push_back(name);
      if (p.sequence == seq_prefix) same_sequence.push_back(name);
      if (name.rfind(curve_prefix + ":", 0) == 0 || name == curve_prefix) same_curve.push_back(name);
    }
  const std::vector<std::string>& list =
      !same_curve.empty() ? same_curve : (!same_sequence.empty() ? same_sequence : all);
  std::string message = "--viewer '" + spec +
                        "': no such point (the form is SEQ/LABEL:key=value, e.g. chicken/pca:target_kbps=80); "
                        "valid points:";
  for (size_t i = 0; i < list.size() && i < 40; ++i) message += "\n  " + list[i];
  if (list.size() > 40) message += "\n  ... and " + std::to_string(list.size() - 40) + " more";
  return InvalidArgumentError(message);
}

// The default players: per sequence of the first run, its anchor's point
// and the best label's (lowest kg BD-rate against the anchor on
// that sequence) nearest to the middle of the anchor's rate range (the
// geometric mean of its lowest and highest kbps).
std::vector<ViewerChoice> DefaultViewers(const std::vector<Run>& runs, const FiguresJson& kg_table) {
  std::vector<ViewerChoice> out;
  const ResultsFile& file = runs[0].file;
  const FiguresJson& config = file.config;
  if (!config.contains("anchor") || !config["anchor"].is_string()) return out;
  const std::string anchor = config["anchor"].get<std::string>();
  for (const SequenceResult& seq : file.sequences) {
    auto kbps = [](const PointResult& p) { return p.rate.frame0_known ? p.rate.kbps : p.rate.kbps_with_frame0; };
    double lo = INFINITY, hi = 0;
    for (const PointResult& p : file.points)
      if (p.sequence == seq.name && p.label == anchor && kbps(p) > 0) {
        lo = std::min(lo, kbps(p));
        hi = std::max(hi, kbps(p));
      }
    if (hi <= 0) continue;
    const double middle = std::sqrt(lo * hi);
    // The best label on this sequence by kg BD-rate (the table's cells).
    std::string best;
    double best_bd = INFINITY;
    if (kg_table.contains("sequences"))
      for (const auto& s : kg_table["sequences"])
        if (s["sequence"] == seq.name)
          for (const auto& cell : s["results"])
            if (cell.contains("bd_rate_percent") && cell["bd_rate_percent"].is_number() &&
                cell["bd_rate_percent"].get<double>() < best_bd) {
              best_bd = cell["bd_rate_percent"].get<double>();
              best = cell["label"].get<std::string>();
            }
    for (const std::string& label : {anchor, best}) {
      if (label.empty()) continue;
      std::optional<size_t> pick;
      double pick_distance = INFINITY;
      for (size_t i = 0; i < file.points.size(); ++i) {
        const PointResult& p = file.points[i];
        if (p.sequence != seq.name || p.label != label || !(kbps(p) > 0)) continue;
        const double d = std::abs(std::log(kbps(p) / middle));
        if (d < pick_distance) {
          pick_distance = d;
          pick = i;
        }
      }
      if (pick) out.push_back({0, *pick, PointName(runs, 0, file.points[*pick]), true});
    }
  }
  return out;
}

// The grid of `n` values x y z x y z ... at `d` for integers below
// `levels` (256 or 65536): per axis from their minimum, with the step that
// spans their range in levels - 1 steps, or the coarser step whose rounding
// error is `target_rms` (an RMS vector length: step = 2 target_rms),
// whichever is larger.
PositionGrid GridOf(const double* d, Eigen::Index n, double target_rms, double levels) {
  PositionGrid grid;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (Eigen::Index i = 0; i < n; ++i) {
    lo[i % 3] = std::min(lo[i % 3], d[i]);
    hi[i % 3] = std::max(hi[i % 3], d[i]);
  }
  for (int k = 0; k < 3; ++k) {
    grid.min[k] = lo[k];
    grid.step[k] = hi[k] > lo[k] ? std::max((hi[k] - lo[k]) / (levels - 1), 2 * target_rms) : 0.0;
  }
  return grid;
}

// Positions for the page (F x 3V, the Animation layout), closed loop: frame
// f of `positions` minus the page's own reconstruction of the reference
// (`reference` frame f when given: the decoded animation against the
// original as the page shows it; else the page's previous frame) as
// integers on the grid of that difference (GridOf, with `target_rms`):
// 8, 16 or 24 bits, the fewest whose grid keeps the error within target_rms.
// Without a reference, frame 0 is sent exactly, as float64. Each frame's
// error is its own rounding only; `*page` receives the positions the page
// reconstructs (the same IEEE double operations as viewer.js: reference +
// (min + q * step)), needed only without a reference: with one, `page` and
// `frame0` may be nullptr. Returns {encoding, rms_error: the largest frame's
// PositionGrid::RmsError, bits: [F] (8, 16 or 24; 0 for an exact frame 0),
// min: [F][3], step: [F][3] (null for an exact frame 0)}; the integers
// (little-endian, frame-major) go to `bytes` (sent as plain base64,
// Base64Chunks: the page reads them faster than it inflates them), the
// exact frame 0 (float64 little-endian) to `frame0` (zlib, Base64Chunks).
FiguresJson EncodePositions(const PositionMatrix& positions, const PositionMatrix* reference, double target_rms,
                            PositionMatrix* page, std::vector<uint8_t>* bytes, std::vector<uint8_t>* frame0) {
  const Eigen::Index F = positions.rows(), n = positions.cols();
  if (page != nullptr) *page = PositionMatrix(F, n);
  std::vector<double> diff(static_cast<size_t>(n)), scratch(page ? 0 : static_cast<size_t>(n));
  FiguresJson mins = FiguresJson::array(), steps = FiguresJson::array(), bits = FiguresJson::array();
  double rms = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    const double* x = positions.data() + f * n;
    double* out = page ? page->data() + f * n : scratch.data();
    if (reference == nullptr && f == 0) {
      for (Eigen::Index i = 0; i < n; ++i) {
        out[i] = x[i];
        uint64_t u;
        std::memcpy(&u, &x[i], 8);
        for (int b = 0; b < 8; ++b) frame0->push_back(static_cast<uint8_t>(u >> (8 * b)));
      }
      mins.push_back(nullptr);
      steps.push_back(nullptr);
      bits.push_back(0);
      continue;
    }
    const double* base = reference ? reference->data() + f * n : page->data() + (f - 1) * n;
    for (Eigen::Index i = 0; i < n; ++i) diff[i] = x[i] - base[i];
    // The fewest bits (8, 16 or 24) whose grid keeps the error within target_rms.
    int width = 1;
    PositionGrid grid = GridOf(diff.data(), n, target_rms, 256);
    while (width < 3 && grid.RmsError() > target_rms * (1 + 1e-9)) {
      ++width;
      grid = GridOf(diff.data(), n, target_rms, std::ldexp(1.0, 8 * width));
    }
    const double top = std::ldexp(1.0, 8 * width) - 1;
    rms = std::max(rms, grid.RmsError());
    mins.push_back({grid.min[0], grid.min[1], grid.min[2]});
    steps.push_back({grid.step[0], grid.step[1], grid.step[2]});
    bits.push_back(8 * width);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int k = static_cast<int>(i % 3);
      const double q =
          grid.step[k] > 0 ? std::clamp(std::round((diff[i] - grid.min[k]) / grid.step[k]), 0.0, top) : 0.0;
      const uint32_t v = static_cast<uint32_t>(q);
      for (int b = 0; b < width; ++b) bytes->push_back(static_cast<uint8_t>(v >> (8 * b)));
      out[i] = base[i] + (grid.min[k] + v * grid.step[k]);
    }
  }
  FiguresJson j;
  j["encoding"] = reference ? "from-original" : "from-previous-frame";
  j["rms_error"] = rms;
  j["bits"] = std::move(bits);
  j["min"] = std::move(mins);
  j["step"] = std::move(steps);
  return j;
}

// `bytes` as an array of base64 strings of 64 Ki characters (48 KiB each,
// the last shorter): a page parses many short string literals several times
// faster than one long one (measured in Chromium: 15 MB in 0.9 s against
// 1.9 to 3 s), and decodes each on its own.
FiguresJson Base64Chunks(const std::vector<uint8_t>& bytes) {
  constexpr size_t kChunk = 49152;
  FiguresJson out = FiguresJson::array();
  for (size_t at = 0; at < bytes.size(); at += kChunk) {
    const size_t n = std::min(kChunk, bytes.size() - at);
    out.push_back(Base64(std::vector<uint8_t>(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                                              bytes.begin() + static_cast<std::ptrdiff_t>(at + n))));
  }
  return out;
}

// zlib (RFC 1950) of `bytes`, what the page's DecompressionStream("deflate") reads, base64.
StatusOr<FiguresJson> Deflate64(const std::vector<uint8_t>& bytes) {
  uLongf size = compressBound(bytes.size());
  std::vector<uint8_t> out(size);
  if (compress2(out.data(), &size, bytes.data(), bytes.size(), 6) != Z_OK)
    return InternalError("report: zlib could not compress a data file");
  out.resize(size);
  return Base64Chunks(out);
}

std::vector<uint8_t> TriangleBytes(const Animation& a) {
  std::vector<uint8_t> bytes(static_cast<size_t>(a.num_triangles()) * 12);
  size_t o = 0;
  for (int t = 0; t < a.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = static_cast<uint32_t>(a.triangles()(t, k));
      for (int b = 0; b < 4; ++b) bytes[o++] = static_cast<uint8_t>(v >> (8 * b));
    }
  return bytes;
}

// A sequence the players of one run use, read once, and its original as
// the page shows it.
struct LoadedInput {
  Animation animation;
  SweepConfig config;  // the run's config, repetitions 1
  std::vector<PlannedPoint> plan;
  PositionMatrix page;  // the original's positions as viewer.js reconstructs them
  FiguresJson json;     // the original's data file
  std::string file;     // its name in the site
};

// The RMS error of the positions a page shows, as a fraction of the point's
// own RMSE (of the lowest among a sequence's players, for its original):
// below the tenth issue 20 allows. The decoded positions are coded against
// the original as shown, so their error is their own.
constexpr double kPageError = 0.05;
constexpr double kOriginalPageError = 0.09;

struct SiteFile {
  std::string path;  // relative to the site
  std::string text;
};

// The per-vertex error heat map of a player: e = |a - â| / diag0 in
// thousandths (per mille) of diag0, from full-precision positions, F x V,
// sent as 8-bit levels of the colour scale [0, scale_max] (255: scale_max
// and above; zlib, base64), with each frame's exact mean and max.
StatusOr<FiguresJson> ErrorField(const Animation& original, const Animation& decoded) {
  const int F = original.num_frames(), V = original.num_vertices();
  const double diag0 = original.Diagonal0();
  std::vector<double> e(static_cast<size_t>(F) * V);
  FiguresJson frame_mean = FiguresJson::array(), frame_max = FiguresJson::array();
  double max = 0;
  for (int f = 0; f < F; ++f) {
    double sum = 0, fmax = 0;
    for (int v = 0; v < V; ++v) {
      const double x = (original.vertex(f, v) - decoded.vertex(f, v)).norm() / diag0 * 1000.0;
      e[static_cast<size_t>(f) * V + v] = x;
      sum += x;
      fmax = std::max(fmax, x);
    }
    frame_mean.push_back(sum / V);
    frame_max.push_back(fmax);
    max = std::max(max, fmax);
  }
  std::vector<double> sorted = e;
  const size_t k99 = static_cast<size_t>(std::floor(0.99 * static_cast<double>(sorted.size() - 1)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k99), sorted.end());
  const double p99 = sorted[k99];
  // The colour scale runs over [0, scale_max]; larger errors take its top colour.
  const double scale_max = p99 > 0 ? p99 : (max > 0 ? max : 1.0);
  std::vector<uint8_t> bytes(e.size());
  for (size_t i = 0; i < e.size(); ++i)
    bytes[i] = static_cast<uint8_t>(std::lround(std::min(e[i], scale_max) / scale_max * 255.0));
  FiguresJson j;
  j["unit"] = "per mille of diag0";
  j["definition"] =
      "|a - a'| / diag0 x 1000 per vertex and frame (diag0: the original frame 0's bounding-box diagonal)";
  j["max"] = max;
  j["p99"] = p99;
  j["scale_max"] = scale_max;
  j["levels"] = 255;
  j["frame_mean"] = std::move(frame_mean);
  j["frame_max"] = std::move(frame_max);
  ASSIGN_OR_RETURN(j["data"], Deflate64(bytes));
  return j;
}

std::string ScriptCall(const std::string& function, const FiguresJson& data) {
  return "// Written by famcbench report: data for the pages (docs/report.md).\n" + function + "(" + JsonText(data) +
         ");\n";
}

// Checks the output before any work: not a file; if a folder, empty or a
// report (it holds kReportMarker); its parent exists.
Status CheckReportOutput(const std::string& dir) {
  std::error_code ec;
  const fs::path p(dir);
  const fs::file_status st = fs::symlink_status(p, ec);
  if (fs::exists(st)) {
    if (fs::is_symlink(st)) return InvalidArgumentError(dir + ": is a symbolic link (give the folder itself as -o)");
    if (!fs::is_directory(st)) return InvalidArgumentError(dir + ": exists and is not a folder");
    const bool empty = fs::is_empty(p, ec);
    if (!empty && !fs::exists(p / kReportMarker, ec))
      return InvalidArgumentError(dir + ": is a folder that famcbench report did not write (no " +
                                  std::string(kReportMarker) +
                                  " in it); a report replaces only an empty folder or an earlier report");
  }
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    return InvalidArgumentError(dir + ": its folder " + parent.string() + " does not exist");
  return Status::Ok();
}

// Writes `files` into a fresh folder beside `dir`, then puts it in place of
// `dir` (the old report, if any, is removed only after the rename).
StatusOr<uint64_t> WriteSite(const std::string& dir, const std::vector<SiteFile>& files,
                             const std::vector<std::pair<std::string, std::string>>& copies) {
  const fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  const fs::path parent = target.parent_path();
  std::string tmpl = (parent / ("." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) return IoError(dir + ": cannot create a temporary folder beside it");
  const fs::path tmp(buf.data());
  uint64_t total = 0;
  auto fail = [&](const std::string& message) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return IoError(message);
  };
  std::error_code ec;
  for (const SiteFile& f : files) {
    const fs::path path = tmp / f.path;
    fs::create_directories(path.parent_path(), ec);
    if (ec) return fail(dir + ": cannot create " + path.parent_path().string() + ": " + ec.message());
    if (Status s = WriteFileAtomic(path.string(), f.text); !s.ok()) return fail(s.ToString());
    total += f.text.size();
  }
  for (const auto& [from, to] : copies) {
    const fs::path path = tmp / to;
    fs::create_directories(path.parent_path(), ec);
    fs::copy_file(from, path, fs::copy_options::overwrite_existing, ec);
    if (ec) return fail(dir + ": cannot copy " + from + ": " + ec.message());
    total += fs::file_size(path, ec);
  }
  fs::permissions(tmp,
                  fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                      fs::perms::others_exec,
                  ec);
  fs::path old;
  if (fs::exists(target)) {
    old = parent / ("." + target.filename().string() + ".old." + std::to_string(getpid()));
    fs::rename(target, old, ec);
    if (ec) return fail(dir + ": cannot move the old report aside: " + ec.message());
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    if (!old.empty()) fs::rename(old, target, ec2);
    return fail(dir + ": cannot put the report in place: " + ec.message());
  }
  if (!old.empty()) fs::remove_all(old, ec);
  return total;
}

// Reads `sequence` of `run` as its sweep did, checks it is the data the
// results were made from, and encodes its original for the page.
StatusOr<LoadedInput> LoadInput(const Run& run, const std::string& sequence, const std::string& what, double target_rms,
                                const std::string& data_dir, const CoderRegistry& registry) {
  ASSIGN_OR_RETURN(SweepConfig config, ParseConfig(run.file.config, run.input.path + ": config", registry));
  config.repetitions = 1;
  size_t index = config.sequences.size();
  for (size_t s = 0; s < config.sequences.size(); ++s)
    if (config.sequences[s].name == sequence) index = s;
  if (index == config.sequences.size())
    return InvalidArgumentError(what + ": the file's config has no sequence '" + sequence + "'");
  StatusOr<LoadedSequence> seq = LoadSequence(config, index, run.input.path + ": config", data_dir);
  if (!seq.ok())
    return InvalidArgumentError(what + ": cannot read its sequence: " + seq.status().message() +
                                " (fetch the data with scripts/fetch-data.sh, or give --data-dir)");
  const SequenceResult* recorded = nullptr;
  for (const SequenceResult& s : run.file.sequences)
    if (s.name == sequence) recorded = &s;
  if (recorded == nullptr || recorded->input_sha256 != seq->result.input_sha256)
    return InvalidArgumentError(what + ": the sequence '" + sequence + "' read from " + seq->result.facts.source +
                                " is not the data the results were made from (input_sha256 " +
                                seq->result.input_sha256 + ", the file has " +
                                (recorded ? recorded->input_sha256 : std::string("none")) +
                                "); fetch the same data (scripts/fetch-data.sh) or run the sweep again");
  LoadedInput in;
  ASSIGN_OR_RETURN(in.plan, PlanPoints(config, registry));
  in.config = std::move(config);
  in.animation = std::move(seq->animation);
  const Animation& a = in.animation;
  in.json["run"] = run.input.name;
  in.json["sequence"] = sequence;
  in.json["frames"] = a.num_frames();
  in.json["vertices"] = a.num_vertices();
  in.json["triangles_count"] = a.num_triangles();
  in.json["diag0"] = a.Diagonal0();
  ASSIGN_OR_RETURN(in.json["triangles"], Deflate64(TriangleBytes(a)));
  std::vector<uint8_t> bytes, frame0;
  in.json["positions"] = EncodePositions(a.positions(), nullptr, target_rms, &in.page, &bytes, &frame0);
  in.json["positions"]["data"] = Base64Chunks(bytes);
  ASSIGN_OR_RETURN(in.json["positions"]["frame0"], Deflate64(frame0));
  return in;
}

}  // namespace

StatusOr<ReportSummary> WriteReport(const ReportOptions& options, const CoderRegistry& registry) {
  RETURN_IF_ERROR(options.Validate());
  RETURN_IF_ERROR(CheckReportOutput(options.output_dir));
  // Assets first: a missing package is said before any work.
  std::vector<std::pair<std::string, std::string>> copies;
  for (const LibraryFile& lib : kLibraries) {
    const std::string from = (fs::path(options.assets.js_dir) / lib.source).string();
    if (!fs::is_regular_file(from))
      return InvalidArgumentError(std::string("report: ") + from + " is missing: install Debian's " + lib.package +
                                  " (scripts/install-deps.sh)");
    copies.emplace_back(from, lib.target);
  }
  for (const char* name : kWebFiles) {
    const std::string from = (fs::path(options.assets.web_dir) / name).string();
    if (!fs::is_regular_file(from))
      return InvalidArgumentError("report: " + from + " is missing (the report's pages: report/web/ in the source)");
    copies.emplace_back(from, name);
  }
  ASSIGN_OR_RETURN(const Colors colors, ReadColors((fs::path(options.assets.web_dir) / "colors.json").string()));

  // The results files: each read and checked in full.
  ASSIGN_OR_RETURN(const std::vector<ResultsInput> inputs, ParseResultsInputs(options.results));
  std::vector<Run> runs;
  for (const ResultsInput& input : inputs) {
    ASSIGN_OR_RETURN(const FiguresJson json, ReadJsonFile(input.path));
    if (!json.is_object() || !json.contains("schema") || !json["schema"].is_object() ||
        json["schema"].value("name", "") != kResultsSchemaName)
      return InvalidArgumentError(input.path + ": is not a famcbench results file (no schema \"" +
                                  std::string(kResultsSchemaName) +
                                  "\"); famcbench sweep CONFIG -o RESULTS.json writes one");
    ASSIGN_OR_RETURN(ResultsFile file, ResultsFileFromJson(json, input.path, registry));
    Run run{input, std::move(file), {}};
    run.json = ToJson(run.file);
    runs.push_back(std::move(run));
  }
  ASSIGN_OR_RETURN(const ResultsRuns table_runs, ReadResultsRuns(inputs));
  const bool several = runs.size() > 1;

  // BD-rate tables: each file against its config's anchor; with several,
  // every curve against its namesake in the first file.
  const std::pair<ErrorMetric, const char*> metrics[] = {
      {ErrorMetric::kKg, "kg"}, {ErrorMetric::kDaVertex, "da_vertex"}, {ErrorMetric::kDaSurface, "da_surface"}};
  FiguresJson bdrate = FiguresJson::array();
  FiguresJson kg_first;
  for (size_t r = 0; r < runs.size(); ++r) {
    ASSIGN_OR_RETURN(const ResultsRuns one, ReadResultsRuns(std::vector<ResultsInput>{inputs[r]}));
    FiguresJson per = FiguresJson::object();
    for (const auto& [metric, name] : metrics) {
      CompareOptions co;
      co.metric = metric;
      StatusOr<CompareReport> report = CompareRuns(one, co);
      per[name] = report.ok() ? ToJson(*report) : FiguresJson{{"unavailable", report.status().message()}};
      if (r == 0 && metric == ErrorMetric::kKg && report.ok()) kg_first = per[name];
    }
    bdrate.push_back({{"run", inputs[r].name}, {"tables", per}});
  }
  FiguresJson against = nullptr;
  if (several) {
    against = FiguresJson::object();
    for (const auto& [metric, name] : metrics) {
      CompareOptions co;
      co.metric = metric;
      StatusOr<CompareReport> report = CompareRuns(table_runs, co);
      against[name] = report.ok() ? ToJson(*report) : FiguresJson{{"unavailable", report.status().message()}};
    }
  }

  // The players: asked for, then the defaults (without repeats).
  std::vector<ViewerChoice> choices;
  std::set<std::pair<size_t, size_t>> chosen;
  for (const std::string& spec : options.viewers) {
    ASSIGN_OR_RETURN(ViewerChoice c, FindViewer(runs, spec));
    if (chosen.insert({c.run, c.point}).second) choices.push_back(std::move(c));
  }
  if (options.default_viewers)
    for (ViewerChoice& c : DefaultViewers(runs, kg_first))
      if (chosen.insert({c.run, c.point}).second) choices.push_back(std::move(c));

  // Each player's point run again; its figures must be the file's.
  std::vector<SiteFile> files;
  FiguresJson viewers = FiguresJson::array();
  std::map<std::pair<size_t, std::string>, LoadedInput> loaded;  // (run, sequence)
  for (size_t vi = 0; vi < choices.size(); ++vi) {
    const ViewerChoice& c = choices[vi];
    const Run& run = runs[c.run];
    const PointResult& recorded = run.file.points[c.point];
    const std::string what = "report: viewer " + c.name + " (" + run.input.path + ")";
    const auto key = std::make_pair(c.run, recorded.sequence);
    if (!loaded.count(key)) {
      // The original's grid serves the lowest RMSE among the sequence's players.
      double rmse = INFINITY;
      for (const ViewerChoice& o : choices)
        if (o.run == c.run && run.file.points[o.point].sequence == recorded.sequence)
          rmse = std::min(rmse, run.file.points[o.point].distortion.rmse);
      ASSIGN_OR_RETURN(LoadedInput in,
                       LoadInput(run, recorded.sequence, what, kOriginalPageError * rmse, options.data_dir, registry));
      in.file = "viewers/original-" + std::to_string(loaded.size() + 1) + ".js";
      loaded.emplace(key, std::move(in));
    }
    LoadedInput& in = loaded.at(key);
    const PlannedPoint* plan = nullptr;
    for (const PlannedPoint& p : in.plan)
      if (p.sequence == recorded.sequence && p.descriptor == recorded.descriptor) plan = &p;
    if (plan == nullptr)
      return InvalidArgumentError(what + ": its config does not plan the point " + recorded.descriptor +
                                  " (the results file was merged from other configs?)");
    if (options.progress) *options.progress << "report: running " << c.name << " again for its player\n";
    Animation decoded;
    StatusOr<PointResult> rerun = RunPoint(*plan, in.animation, in.config, registry, &decoded);
    if (!rerun.ok()) return InvalidArgumentError(what + ": running it again failed: " + rerun.status().message());
    if (!SameFigures(*rerun, recorded)) {
      std::ostringstream m;
      m.precision(17);
      m << what << ": running it again gave other figures than the results file (" << rerun->rate.bytes
        << " bytes against " << recorded.rate.bytes << ", kg " << rerun->distortion.kg << " against "
        << recorded.distortion.kg
        << "): this build or the data differ from those of the sweep; run the sweep again with this build "
           "(famcbench sweep CONFIG -o RESULTS.json) and report on its results";
      return InvalidArgumentError(m.str());
    }
    FiguresJson j;
    j["id"] = "v" + std::to_string(vi + 1);
    j["name"] = c.name;
    j["run"] = run.input.name;
    j["sequence"] = recorded.sequence;
    j["label"] = CurveName(runs, c.run, recorded.label);
    j["descriptor"] = recorded.descriptor;
    j["point"] = c.point;
    j["default"] = c.by_default;
    j["fps"] = in.config.fps;
    j["rmse"] = recorded.distortion.rmse;
    // What the player shows of the point, so that its page need not load
    // data/report.js: the point as the results file has it, its per-frame
    // series, its colour.
    j["point_json"] = run.json["points"][c.point];
    j["per_frame_rmse"] = run.json["per_frame"][c.point]["per_frame_rmse"];
    j["color"] = ColorOf(colors, recorded.label);
    std::vector<uint8_t> bytes;
    j["decoded"] =
        EncodePositions(decoded.positions(), &in.page, kPageError * recorded.distortion.rmse, nullptr, &bytes, nullptr);
    j["decoded"]["data"] = Base64Chunks(bytes);
    ASSIGN_OR_RETURN(j["error"], ErrorField(in.animation, decoded));
    const std::string file = "viewers/" + j["id"].get<std::string>() + ".js";
    viewers.push_back({{"id", j["id"]},
                       {"name", c.name},
                       {"run", run.input.name},
                       {"sequence", recorded.sequence},
                       {"label", j["label"]},
                       {"point", c.point},
                       {"default", c.by_default},
                       {"file", file},
                       {"original", in.file}});
    files.push_back({file, ScriptCall("famcViewerLoaded", j)});
  }
  for (const auto& [key, in] : loaded) files.push_back({in.file, ScriptCall("famcOriginalLoaded", in.json)});

  FiguresJson color_map = FiguresJson::object();
  FiguresJson run_list = FiguresJson::array();
  for (size_t r = 0; r < runs.size(); ++r) {
    for (const PointResult& p : runs[r].file.points) {
      const std::string curve = CurveName(runs, r, p.label);
      // Keyed by the file's own label: namesakes of several files share it.
      if (!color_map.contains(curve)) color_map[curve] = ColorOf(colors, p.label);
    }
    run_list.push_back({{"name", runs[r].input.name}, {"path", runs[r].input.path}, {"results", runs[r].json}});
  }
  FiguresJson data;
  data["generator"] = "famcbench report";
  data["runs"] = run_list;
  data["colors"] = color_map;
  data["bdrate"] = bdrate;
  data["against"] = against;
  data["viewers"] = viewers;
  files.push_back({"data/report.js", ScriptCall("famcReportLoaded", data)});
  // The players' pages load only this: the sequences and the players.
  std::vector<std::string> sequence_names;  // in order of first appearance
  for (const Run& r : runs)
    for (const SequenceResult& sq : r.file.sequences)
      if (std::find(sequence_names.begin(), sequence_names.end(), sq.name) == sequence_names.end())
        sequence_names.push_back(sq.name);
  FiguresJson nav;
  nav["sequences"] = sequence_names;
  nav["viewers"] = viewers;
  files.push_back({"data/nav.js", ScriptCall("famcNavLoaded", nav)});
  files.push_back({kReportMarker, "famcbench report: this folder is replaced by the next report written here\n"});

  ASSIGN_OR_RETURN(const uint64_t bytes, WriteSite(options.output_dir, files, copies));
  ReportSummary summary;
  summary.runs = runs.size();
  for (const Run& r : runs) summary.points += r.file.points.size();
  summary.sequences = sequence_names.size();
  for (const ViewerChoice& c : choices) summary.viewers.push_back(c.name);
  summary.bytes = bytes;
  return summary;
}

}  // namespace famc
