#include "bench/runner/config.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "codec/core/file_io.h"
#include "codec/mesh/refine.h"

namespace famc {
namespace {

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Validation context: every error starts with the source and the JSON path.
class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}

  Status Error(const std::string& path, const std::string& message) const {
    return InvalidArgumentError(source_ + ": " + (path.empty() ? "" : path + ": ") + message);
  }

  Status Object(const FiguresJson& j, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!j.is_object()) return Error(path.empty() ? "(top level)" : path, "must be a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const auto& a : allowed) known = known || a == it.key();
      if (!known) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        return Error(Join(path, it.key()), "unknown key (known keys: " + list + ")");
      }
    }
    return Status::Ok();
  }

  Status String(const FiguresJson& obj, const std::string& path, const std::string& key, bool required,
                std::string* out) const {
    if (!obj.contains(key)) return required ? Error(Join(path, key), "required key is missing") : Status::Ok();
    const FiguresJson& v = obj[key];
    if (!v.is_string()) return Error(Join(path, key), "must be a string");
    *out = v.get<std::string>();
    if (required && out->empty()) return Error(Join(path, key), "must not be empty");
    return Status::Ok();
  }

  Status Number(const FiguresJson& v, const std::string& path, double* out) const {
    if (!v.is_number()) return Error(path, "must be a number");
    *out = v.get<double>();
    if (!std::isfinite(*out)) return Error(path, "must be finite");
    return Status::Ok();
  }

  Status Integer(const FiguresJson& v, const std::string& path, long long lo, long long hi, int* out) const {
    if (!v.is_number_integer()) return Error(path, "must be an integer");
    // An unsigned above 2^63 - 1 would wrap in get<long long>(), so it is
    // compared as unsigned; the message gives the value as written (dump).
    const bool above = v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(hi);
    const long long x = above ? hi : v.get<long long>();
    if (above || x < lo || x > hi)
      return Error(path, "value " + v.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    *out = static_cast<int>(x);
    return Status::Ok();
  }

 private:
  std::string source_;
};

// A JSON number as the text a coder parameter parses: integers without a
// fraction, doubles in shortest round-trip form (so 8.5 for an integer
// parameter is refused by ParseParamValue rather than truncated).
std::string NumberText(const FiguresJson& v) {
  if (v.is_number_integer()) return v.dump();
  return FormatParamValue(v.get<double>(), false);
}

const ParamInfo* FindParam(const std::vector<ParamInfo>& params, const std::string& key) {
  for (const auto& p : params)
    if (p.key == key) return &p;
  return nullptr;
}

// '/' separates sequence and label in --filter, so neither may contain it.
bool ValidName(const std::string& s) { return !s.empty() && s.find('/') == std::string::npos; }

// frames is [first, end): end exclusive like every range in the codebase, so
// [0, 100] is 100 frames and two shards of one sequence tile without overlap.
Status ParseSequence(const Checker& c, const FiguresJson& j, const std::string& path, SequenceSpec* s) {
  RETURN_IF_ERROR(c.Object(j, path, {"name", "data", "path", "frames", "fps", "animation", "time", "weld",
                                            "subdivide", "stretch"}));
  RETURN_IF_ERROR(c.String(j, path, "name", true, &s->name));
  if (!ValidName(s->name)) return c.Error(Join(path, "name"), "must not contain '/'");
  RETURN_IF_ERROR(c.String(j, path, "data", false, &s->data));
  RETURN_IF_ERROR(c.String(j, path, "path", false, &s->path));
  if (j.contains("data") == j.contains("path"))
    return c.Error(path, "needs exactly one of \"data\" (a name under the data folder) and \"path\"");
  if (j.contains("data") && s->data.empty()) return c.Error(Join(path, "data"), "must not be empty");
  if (j.contains("path") && s->path.empty()) return c.Error(Join(path, "path"), "must not be empty");
  if (j.contains("frames")) {
    const std::string fp = Join(path, "frames");
    const FiguresJson& f = j["frames"];
    if (!f.is_array() || f.size() != 2) return c.Error(fp, "must be [first, end] (two integers, end exclusive)");
    int first = 0, end = 0;
    RETURN_IF_ERROR(c.Integer(f[0], Index(fp, 0), 0, 1 << 30, &first));
    RETURN_IF_ERROR(c.Integer(f[1], Index(fp, 1), 1, 1 << 30, &end));
    if (end <= first)
      return c.Error(fp,
                     "end (" + std::to_string(end) + ") must be greater than first (" + std::to_string(first) + ")");
    s->frames = std::make_pair(first, end);
  }
  if (j.contains("fps")) {
    double fps = 0;
    RETURN_IF_ERROR(c.Number(j["fps"], Join(path, "fps"), &fps));
    if (!(fps > 0 && fps <= kMaxFps)) return c.Error(Join(path, "fps"), "must be in (0, 1e6] Hz");
    s->fps = fps;
  }
  if (j.contains("animation")) {
    const FiguresJson& a = j["animation"];
    if (a.is_number_integer() && !a.is_number_unsigned() && a.get<long long>() < 0)
      return c.Error(Join(path, "animation"), "an index must not be negative");
    if (a.is_number_integer())
      s->animation = a.dump();
    else
      RETURN_IF_ERROR(c.String(j, path, "animation", true, &s->animation));
  }
  if (j.contains("time")) {
    const std::string tp = Join(path, "time");
    const FiguresJson& t = j["time"];
    if (!t.is_array() || t.size() != 2) return c.Error(tp, "must be [start, end] in seconds");
    double start = 0, end = 0;
    RETURN_IF_ERROR(c.Number(t[0], Index(tp, 0), &start));
    RETURN_IF_ERROR(c.Number(t[1], Index(tp, 1), &end));
    if (end < start) return c.Error(tp, "the end must not be before the start");
    s->time = std::make_pair(start, end);
  }
  if (j.contains("weld")) {
    if (!j["weld"].is_boolean()) return c.Error(Join(path, "weld"), "must be true or false");
    s->weld = j["weld"].get<bool>();
  }
  if (j.contains("subdivide"))
    RETURN_IF_ERROR(c.Integer(j["subdivide"], Join(path, "subdivide"), 0, kMaxSubdivideLevels, &s->subdivide));
  if (j.contains("stretch"))
    RETURN_IF_ERROR(c.Integer(j["stretch"], Join(path, "stretch"), 1, kMaxStretchFactor, &s->stretch));
  return Status::Ok();
}

// Checks one parameter value against the coder's table; `text` gets the
// canonical value text.
// A number is given as a JSON number, a boolean as true/false or a number,
// an enumeration or a string as a JSON string (an enumeration also by its
// code).
Status CheckConfigParam(const Checker& c, const std::string& path, const Coder& coder,
                        const std::vector<ParamInfo>& params, const std::string& key, const FiguresJson& value,
                        std::string* text) {
  const ParamInfo* info = FindParam(params, key);
  if (info == nullptr && coder.AcceptsUserParams()) {
    // A user parameter (the external coder's {KEY}): its text, checked by
    // the coder's own Set().
    if (value.is_string())
      *text = value.get<std::string>();
    else if (value.is_boolean())
      *text = value.get<bool>() ? "1" : "0";
    else if (value.is_number())
      *text = NumberText(value);
    else
      return c.Error(path, "a user parameter must be a string, a number or a boolean");
    std::unique_ptr<Coder> probe = coder.Clone();
    if (Status s = probe->Set(key, *text); !s.ok()) return c.Error(path, s.message());
    return Status::Ok();
  }
  if (info == nullptr) return c.Error(path, UnknownParamError(coder.name(), key, params).message());
  std::string given;
  if (value.is_string() && (info->kind == ParamKind::kString || info->kind == ParamKind::kEnum)) {
    given = value.get<std::string>();
  } else if (value.is_boolean() && info->kind == ParamKind::kBoolean) {
    given = value.get<bool>() ? "1" : "0";
  } else if (info->kind == ParamKind::kString) {
    return c.Error(path, "must be a string");
  } else {
    double unused = 0;
    RETURN_IF_ERROR(c.Number(value, path, &unused));
    given = NumberText(value);
  }
  auto parsed = ParseParamValue(coder.name(), *info, given);
  if (!parsed.ok()) return c.Error(path, parsed.status().message());
  *text = FormatParamValue(*info, *parsed);
  return Status::Ok();
}

Status ParseCoder(const Checker& c, const FiguresJson& j, const std::string& path, const CoderRegistry& registry,
                  CoderSpec* spec) {
  RETURN_IF_ERROR(c.Object(j, path, {"coder", "label", "params", "ladder"}));
  RETURN_IF_ERROR(c.String(j, path, "coder", true, &spec->coder));
  auto made = registry.Create(spec->coder);
  if (!made.ok()) return c.Error(Join(path, "coder"), made.status().message());
  const std::unique_ptr<Coder>& coder = *made;
  const std::vector<ParamInfo> params = coder->Params();
  spec->label = spec->coder;
  RETURN_IF_ERROR(c.String(j, path, "label", false, &spec->label));
  if (!ValidName(spec->label)) return c.Error(Join(path, "label"), "must be non-empty without '/'");

  // Values go through the coder's own parser (ParseParamValue), so a config
  // accepts exactly what `--set key=value` accepts, with the same messages.
  if (j.contains("params")) {
    const std::string pp = Join(path, "params");
    if (!j["params"].is_object()) return c.Error(pp, "must be a JSON object {key: value}");
    for (auto it = j["params"].begin(); it != j["params"].end(); ++it) {
      std::string text;
      RETURN_IF_ERROR(CheckConfigParam(c, Join(pp, it.key()), *coder, params, it.key(), *it, &text));
      spec->params.push_back({it.key(), text});
    }
  }
  if (j.contains("ladder")) {
    const std::string lp = Join(path, "ladder");
    const FiguresJson& l = j["ladder"];
    if (!l.is_object() || l.size() != 1)
      return c.Error(lp, "must be an object with exactly one key (the swept parameter) and a list of values");
    LadderSpec ladder;
    ladder.key = l.begin().key();
    const std::string kp = Join(lp, ladder.key);
    const FiguresJson& values = l.begin().value();
    if (!values.is_array() || values.empty()) return c.Error(kp, "must be a non-empty list of numbers");
    for (const auto& p : spec->params)
      if (p.key == ladder.key) return c.Error(Join(Join(path, "params"), p.key), "is also the swept ladder key");
    // An unknown key is reported at the key, a bad value at its index.
    const ParamInfo* swept = FindParam(params, ladder.key);
    const bool user_key = swept == nullptr && coder->AcceptsUserParams();
    if (swept == nullptr && !user_key)
      return c.Error(kp, UnknownParamError(coder->name(), ladder.key, params).message());
    if (swept != nullptr && !swept->numeric())
      return c.Error(kp, "is a string parameter: a ladder sweeps a numeric one");
    for (size_t i = 0; i < values.size(); ++i) {
      if (user_key && !values[i].is_number())
        return c.Error(Index(kp, i), "must be a number (a ladder sweeps numeric values)");
      std::string text;
      RETURN_IF_ERROR(CheckConfigParam(c, Index(kp, i), *coder, params, ladder.key, values[i], &text));
      ladder.values.push_back(std::stod(text));
      ladder.value_texts.push_back(text);
    }
    spec->ladder = std::move(ladder);
  }
  // No label: the coder's display name (the external coder's `name`).
  if (!j.contains("label")) {
    std::unique_ptr<Coder> named = coder->Clone();
    for (const CoderParamValue& p : spec->params) named->Set(p.key, p.value).IgnoreError();  // each was checked above
    spec->label = named->DisplayName();
    if (!ValidName(spec->label))
      return c.Error(Join(path, "label"),
                     "is missing and the coder's name '" + spec->label + "' has a '/': give a label");
  }
  return Status::Ok();
}

}  // namespace

// Keys are checked in file order of importance: the top-level object first,
// then each list element, so the first error a user sees is the outermost.
StatusOr<SweepConfig> ParseConfig(const FiguresJson& json, const std::string& source, const CoderRegistry& registry) {
  const Checker c(source);
  SweepConfig config;
  config.json = json;
  RETURN_IF_ERROR(c.Object(
      json, "", {"name", "description", "fps", "threads", "repetitions", "metrics", "anchor", "sequences", "coders"}));
  RETURN_IF_ERROR(c.String(json, "", "name", true, &config.name));
  RETURN_IF_ERROR(c.String(json, "", "description", false, &config.description));
  if (json.contains("fps")) {
    RETURN_IF_ERROR(c.Number(json["fps"], "fps", &config.fps));
    if (!(config.fps > 0 && config.fps <= kMaxFps)) return c.Error("fps", "must be in (0, 1e6] Hz");
  }
  if (json.contains("threads")) RETURN_IF_ERROR(c.Integer(json["threads"], "threads", 1, 4096, &config.threads));
  if (json.contains("repetitions"))
    RETURN_IF_ERROR(c.Integer(json["repetitions"], "repetitions", 1, 1000, &config.repetitions));
  if (json.contains("metrics")) {
    const FiguresJson& m = json["metrics"];
    RETURN_IF_ERROR(c.Object(m, "metrics", {"surface", "surface_step"}));
    if (m.contains("surface")) {
      if (!m["surface"].is_boolean()) return c.Error("metrics.surface", "must be true or false");
      config.metrics.surface = m["surface"].get<bool>();
    }
    if (m.contains("surface_step")) {
      RETURN_IF_ERROR(c.Number(m["surface_step"], "metrics.surface_step", &config.metrics.surface_step));
      if (!(config.metrics.surface_step >= 1e-4 && config.metrics.surface_step <= 1))
        return c.Error("metrics.surface_step", "must be in [1e-4, 1] (fraction of diag0)");
    }
  }
  for (const char* list : {"sequences", "coders"}) {
    if (!json.contains(list)) return c.Error(list, "required key is missing");
    if (!json[list].is_array() || json[list].empty()) return c.Error(list, "must be a non-empty list");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < json["sequences"].size(); ++i) {
    SequenceSpec s;
    const std::string path = Index("sequences", i);
    RETURN_IF_ERROR(ParseSequence(c, json["sequences"][i], path, &s));
    if (!names.insert(s.name).second) return c.Error(Join(path, "name"), "duplicate sequence name '" + s.name + "'");
    config.sequences.push_back(std::move(s));
  }
  std::set<std::string> labels;
  for (size_t i = 0; i < json["coders"].size(); ++i) {
    CoderSpec spec;
    const std::string path = Index("coders", i);
    RETURN_IF_ERROR(ParseCoder(c, json["coders"][i], path, registry, &spec));
    if (!labels.insert(spec.label).second)
      return c.Error(Join(path, "label"),
                     "duplicate label '" + spec.label + "' (give each use of a coder its own \"label\")");
    config.coders.push_back(std::move(spec));
  }
  RETURN_IF_ERROR(c.String(json, "", "anchor", false, &config.anchor));
  if (json.contains("anchor") && !labels.count(config.anchor))
    return c.Error("anchor", "'" + config.anchor + "' is not the label of a coder in \"coders\"");
  // Cross-field checks (Validate) and duplicate descriptors need the coders built.
  auto plan = PlanPoints(config, registry);
  if (!plan.ok()) return plan.status().WithPrefix(source);
  return config;
}

StatusOr<SweepConfig> ReadConfig(const std::string& path, const CoderRegistry& registry, std::string* file_bytes) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  std::string text(bytes.begin(), bytes.end());
  ASSIGN_OR_RETURN(const FiguresJson json, ParseJsonText(text, path));
  if (file_bytes != nullptr) *file_bytes = std::move(text);
  return ParseConfig(json, path, registry);
}

StatusOr<std::vector<PlannedPoint>> PlanPoints(const SweepConfig& config, const CoderRegistry& registry) {
  std::vector<PlannedPoint> plan;
  for (size_t s = 0; s < config.sequences.size(); ++s) {
    for (size_t k = 0; k < config.coders.size(); ++k) {
      const CoderSpec& spec = config.coders[k];
      const size_t n = spec.ladder ? spec.ladder->values.size() : 1;
      for (size_t l = 0; l < n; ++l) {
        PlannedPoint p;
        p.index = plan.size();
        p.sequence_index = s;
        p.coder_index = k;
        p.ladder_index = l;
        p.sequence = config.sequences[s].name;
        p.label = spec.label;
        p.coder = spec.coder;
        p.settings = spec.params;
        std::string where = Index("coders", k);
        if (spec.ladder) {
          const double v = spec.ladder->values[l];
          p.swept = std::make_pair(spec.ladder->key, v);
          p.settings.push_back({spec.ladder->key, spec.ladder->value_texts[l]});
          where = Index(Join(Join(where, "ladder"), spec.ladder->key), l);
        }
        // Creating the coder runs its cross-field Validate(); the descriptor
        // (every parameter, defaults included) is the point's identity.
        auto coder = registry.Create(spec.coder, p.settings);
        if (!coder.ok()) return coder.status().WithPrefix(where);
        p.descriptor = (*coder)->Descriptor();
        for (const PlannedPoint& q : plan) {
          if (q.sequence_index == s && q.descriptor == p.descriptor)
            return InvalidArgumentError(where + ": the same coder descriptor as an earlier point (" + q.label + ", " +
                                        p.descriptor + "): each point must differ");
        }
        plan.push_back(std::move(p));
      }
    }
  }
  return plan;
}

}  // namespace famc
