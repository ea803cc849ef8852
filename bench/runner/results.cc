#include "bench/runner/results.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "bench/runner/json_text.h"
#include "codec/core/file_io.h"

namespace famc {
namespace {

using Json = FiguresJson;

Json Pooled(const PooledSeconds& p) { return {{"median", p.median}, {"min", p.min}, {"max", p.max}}; }

Json Frames(const std::optional<std::pair<int, int>>& f) {
  return f ? Json::array({f->first, f->second}) : Json(nullptr);
}

// Typed access to a JSON tree (the reading side of ToJson below; the writing
// side is figures_json.h, and the round-trip test keeps the two in step); every error names the source and the path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  Status Error(const std::string& path, const std::string& what) const {
    return InvalidArgumentError(source_ + ": " + path + ": " + what);
  }
  static std::string Key(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  StatusOr<const Json*> Field(const Json& obj, const std::string& path, const std::string& key) const {
    if (!obj.is_object()) return Error(path.empty() ? "(top level)" : path, "must be a JSON object");
    auto it = obj.find(key);
    if (it == obj.end()) return Error(Key(path, key), "missing");
    return &*it;
  }
  Status Object(const Json& obj, const std::string& path, const std::string& key, const Json** out) const {
    ASSIGN_OR_RETURN(*out, Field(obj, path, key));
    if (!(*out)->is_object()) return Error(Key(path, key), "must be a JSON object");
    return Status::Ok();
  }
  Status Array(const Json& obj, const std::string& path, const std::string& key, const Json** out) const {
    ASSIGN_OR_RETURN(*out, Field(obj, path, key));
    if (!(*out)->is_array()) return Error(Key(path, key), "must be a list");
    return Status::Ok();
  }
  // null reads as NaN (how NaN is written).
  Status Number(const Json& v, const std::string& path, double* out) const {
    if (v.is_null())
      *out = std::numeric_limits<double>::quiet_NaN();
    else if (v.is_number())
      *out = v.get<double>();
    else
      return Error(path, "must be a number or null");
    return Status::Ok();
  }
  Status Number(const Json& obj, const std::string& path, const std::string& key, double* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    return Number(*v, Key(path, key), out);
  }
  Status Unsigned(const Json& obj, const std::string& path, const std::string& key, uint64_t* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<long long>() >= 0))
      return Error(Key(path, key), "must be a non-negative integer");
    *out = v->get<uint64_t>();
    return Status::Ok();
  }
  Status Int(const Json& obj, const std::string& path, const std::string& key, int* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    return Int(*v, Key(path, key), out);
  }
  // In int range: get<int>() of anything larger would wrap silently.
  Status Int(const Json& v, const std::string& path, int* out) const {
    if (!v.is_number_integer()) return Error(path, "must be an integer");
    const bool fits = v.is_number_unsigned()
                          ? v.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int>::max())
                          : v.get<int64_t>() >= std::numeric_limits<int>::min() &&
                                v.get<int64_t>() <= std::numeric_limits<int>::max();
    if (!fits) return Error(path, "value " + v.dump() + " is outside the range of a 32-bit integer");
    *out = v.get<int>();
    return Status::Ok();
  }
  // An integer, or "unknown" (a machine that does not say).
  Status IntOrUnknown(const Json& obj, const std::string& path, const std::string& key, std::optional<int>* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    if (v->is_string() && v->get<std::string>() == kUnknown) return Status::Ok();
    if (!v->is_number_integer()) return Error(Key(path, key), "must be an integer or \"unknown\"");
    int n = 0;
    RETURN_IF_ERROR(Int(*v, Key(path, key), &n));
    *out = n;
    return Status::Ok();
  }
  Status UnsignedOrUnknown(const Json& obj, const std::string& path, const std::string& key,
                           std::optional<uint64_t>* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    if (v->is_string() && v->get<std::string>() == kUnknown) return Status::Ok();
    uint64_t n = 0;
    if (!v->is_number_integer()) return Error(Key(path, key), "must be a non-negative integer or \"unknown\"");
    RETURN_IF_ERROR(Unsigned(obj, path, key, &n));
    *out = n;
    return Status::Ok();
  }
  // A parameter value: a JSON integer, number or string, typed as written.
  Status Param(const Json& v, const std::string& path, std::string key, PointParam* out) const {
    if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      return Error(path, "value " + v.dump() + " is outside the range of a 64-bit integer");
    if (v.is_number_integer())
      *out = PointParam::Integer(std::move(key), v.get<int64_t>());
    else if (v.is_number_float())
      *out = PointParam::Real(std::move(key), v.get<double>());
    else if (v.is_string())
      *out = PointParam::String(std::move(key), v.get<std::string>());
    else
      return Error(path, "must be a number or a string");
    return Status::Ok();
  }
  Status String(const Json& obj, const std::string& path, const std::string& key, std::string* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    if (!v->is_string()) return Error(Key(path, key), "must be a string");
    *out = v->get<std::string>();
    return Status::Ok();
  }
  Status Bool(const Json& obj, const std::string& path, const std::string& key, bool* out) const {
    ASSIGN_OR_RETURN(const Json* v, Field(obj, path, key));
    if (!v->is_boolean()) return Error(Key(path, key), "must be true or false");
    *out = v->get<bool>();
    return Status::Ok();
  }
  Status Numbers(const Json& obj, const std::string& path, const std::string& key, std::vector<double>* out) const {
    const Json* a = nullptr;
    RETURN_IF_ERROR(Array(obj, path, key, &a));
    out->assign(a->size(), 0.0);
    for (size_t i = 0; i < a->size(); ++i)
      RETURN_IF_ERROR(Number((*a)[i], Key(path, key) + "[" + std::to_string(i) + "]", &(*out)[i]));
    return Status::Ok();
  }
  Status Vector3(const Json& obj, const std::string& path, const std::string& key, Eigen::Vector3d* out) const {
    std::vector<double> v;
    RETURN_IF_ERROR(Numbers(obj, path, key, &v));
    if (v.size() != 3) return Error(Key(path, key), "must be [x, y, z]");
    *out = Eigen::Vector3d(v[0], v[1], v[2]);
    return Status::Ok();
  }
  Status Box(const Json& obj, const std::string& path, const std::string& key, BoundingBox* out) const {
    const Json* b = nullptr;
    RETURN_IF_ERROR(Object(obj, path, key, &b));
    RETURN_IF_ERROR(Vector3(*b, Key(path, key), "min", &out->min));
    return Vector3(*b, Key(path, key), "max", &out->max);
  }
  Status Pooled(const Json& obj, const std::string& path, const std::string& key, PooledSeconds* out) const {
    const Json* p = nullptr;
    RETURN_IF_ERROR(Object(obj, path, key, &p));
    const std::string at = Key(path, key);
    RETURN_IF_ERROR(Number(*p, at, "median", &out->median));
    RETURN_IF_ERROR(Number(*p, at, "min", &out->min));
    return Number(*p, at, "max", &out->max);
  }
  Status Frames(const Json& obj, const std::string& path, std::optional<std::pair<int, int>>* out) const {
    auto it = obj.find("frames");
    if (it == obj.end() || it->is_null()) return Status::Ok();
    if (!it->is_array() || it->size() != 2) return Error(Key(path, "frames"), "must be null or [first, end]");
    std::pair<int, int> frames;
    RETURN_IF_ERROR(Int((*it)[0], Key(path, "frames") + "[0]", &frames.first));
    RETURN_IF_ERROR(Int((*it)[1], Key(path, "frames") + "[1]", &frames.second));
    *out = frames;
    return Status::Ok();
  }

 private:
  std::string source_;
};

// Unknown keys are tolerated on reading (a newer writer may add figures);
// every key this schema version defines is required.
Status ReadRate(const Reader& r, const Json& j, const std::string& at, RateFigures* rate) {
  RETURN_IF_ERROR(r.Unsigned(j, at, "bytes", &rate->bytes));
  RETURN_IF_ERROR(r.Unsigned(j, at, "bytes_frame0", &rate->bytes_frame0));
  const Json* chunks = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "bytes_by_chunk", &chunks));
  for (int c = 0; c < kNumRateCategories; ++c) {
    const char* name = RateCategoryName(static_cast<RateCategory>(c));
    // "external" came with the external coder: older files have none.
    if (static_cast<RateCategory>(c) == RateCategory::kExternal && !chunks->contains(name)) continue;
    RETURN_IF_ERROR(r.Unsigned(*chunks, Reader::Key(at, "bytes_by_chunk"), name, &rate->bytes_by_chunk[c]));
  }
  // "frame0_known" too (older files: every point's frame 0 was known).
  if (j.contains("frame0_known")) {
    if (!j["frame0_known"].is_boolean()) return r.Error(Reader::Key(at, "frame0_known"), "must be true or false");
    rate->frame0_known = j["frame0_known"].get<bool>();
  }
  const std::pair<const char*, double*> numbers[] = {{"bpvf", &rate->bpvf},
                                                     {"kbps", &rate->kbps},
                                                     {"kbps_1000", &rate->kbps_1000},
                                                     {"bpvf_with_frame0", &rate->bpvf_with_frame0},
                                                     {"kbps_with_frame0", &rate->kbps_with_frame0},
                                                     {"kbps_1000_with_frame0", &rate->kbps_1000_with_frame0},
                                                     {"fps", &rate->fps}};
  for (const auto& [key, out] : numbers) RETURN_IF_ERROR(r.Number(j, at, key, out));
  return Status::Ok();
}

// "swept": {key, value} (a number) or null.
Status ReadSwept(const Reader& r, const Json& j, const std::string& at, std::optional<PointParam>* out) {
  ASSIGN_OR_RETURN(const Json* swept, r.Field(j, at, "swept"));
  if (swept->is_null()) return Status::Ok();
  const std::string sp = Reader::Key(at, "swept");
  std::string key;
  RETURN_IF_ERROR(r.String(*swept, sp, "key", &key));
  ASSIGN_OR_RETURN(const Json* value, r.Field(*swept, sp, "value"));
  PointParam q;
  RETURN_IF_ERROR(r.Param(*value, Reader::Key(sp, "value"), key, &q));
  if (!q.numeric()) return r.Error(Reader::Key(sp, "value"), "must be a number (a ladder sweeps a numeric parameter)");
  *out = std::move(q);
  return Status::Ok();
}

Status ReadDistortionScalars(const Reader& r, const Json& j, const std::string& at, Distortion* d) {
  const std::pair<const char*, double*> numbers[] = {{"kg", &d->kg},
                                                     {"kg_vertex_mean", &d->kg_vertex_mean},
                                                     {"kg_denominator", &d->kg_denominator},
                                                     {"kg_vertex_mean_denominator", &d->kg_vertex_mean_denominator},
                                                     {"rmse", &d->rmse},
                                                     {"rmse_rel", &d->rmse_rel},
                                                     {"da_vertex", &d->da_vertex},
                                                     {"da_surface", &d->da_surface},
                                                     {"max_err", &d->max_err},
                                                     {"diag0", &d->diag0}};
  for (const auto& [key, out] : numbers) RETURN_IF_ERROR(r.Number(j, at, key, out));
  return Status::Ok();
}

// From a version 2 "per_frame" entry, or a version 1 point's "distortion".
Status ReadPerFrameSeries(const Reader& r, const Json& j, const std::string& at, Distortion* d) {
  RETURN_IF_ERROR(r.Numbers(j, at, "per_frame_rmse", &d->per_frame_rmse));
  return r.Numbers(j, at, "per_frame_surface_rms", &d->per_frame_surface_rms);
}

Status ReadFacts(const Reader& r, const Json& j, const std::string& at, AnimationFacts* f) {
  RETURN_IF_ERROR(r.String(j, at, "source", &f->source));
  RETURN_IF_ERROR(r.String(j, at, "format", &f->format));
  RETURN_IF_ERROR(r.Int(j, at, "num_vertices", &f->num_vertices));
  RETURN_IF_ERROR(r.Int(j, at, "num_frames", &f->num_frames));
  RETURN_IF_ERROR(r.Int(j, at, "num_triangles", &f->num_triangles));
  RETURN_IF_ERROR(r.Number(j, at, "fps", &f->fps));
  RETURN_IF_ERROR(r.Box(j, at, "bbox_frame0", &f->bbox_frame0));
  RETURN_IF_ERROR(r.Box(j, at, "bbox_all_frames", &f->bbox_all_frames));
  return r.Number(j, at, "diag0", &f->diag0);
}

Status ReadMachine(const Reader& r, const Json& j, const std::string& at, Machine* m) {
  const Json* obj = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "machine", &obj));
  const std::string here = Reader::Key(at, "machine");
  const std::pair<const char*, std::string*> strings[] = {
      {"cpu_model", &m->cpu_model}, {"os", &m->os}, {"kernel", &m->kernel}, {"arch", &m->arch}};
  for (const auto& [key, out] : strings) RETURN_IF_ERROR(r.String(*obj, here, key, out));
  RETURN_IF_ERROR(r.IntOrUnknown(*obj, here, "logical_cores", &m->logical_cores));
  RETURN_IF_ERROR(r.IntOrUnknown(*obj, here, "physical_cores", &m->physical_cores));
  return r.UnsignedOrUnknown(*obj, here, "memory_total_bytes", &m->memory_total_bytes);
}

Status ReadVersions(const Reader& r, const Json& j, const std::string& at, Versions* v) {
  const Json* obj = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "versions", &obj));
  const std::string here = Reader::Key(at, "versions");
  const std::pair<const char*, std::string*> strings[] = {
      {"famcbench", &v->famcbench},         {"zstd", &v->zstd},     {"draco", &v->draco}, {"eigen", &v->eigen},
      {"nlohmann_json", &v->nlohmann_json}, {"openmp", &v->openmp}, {"cli11", &v->cli11}};
  for (const auto& [key, out] : strings) RETURN_IF_ERROR(r.String(*obj, here, key, out));
  return r.IntOrUnknown(*obj, here, "stream_format", &v->stream_format);
}

// Version 1 provenance has no machine and no versions (left unknown).
Status ReadProvenance(const Reader& r, const Json& j, const std::string& at, int version, Provenance* p) {
  const std::pair<const char*, std::string*> strings[] = {
      {"git_commit", &p->git_commit},       {"compiler", &p->compiler}, {"flags", &p->flags},
      {"build_type", &p->build_type},       {"date", &p->date},         {"config_path", &p->config_path},
      {"config_sha256", &p->config_sha256}, {"shard", &p->shard}};
  for (const auto& [key, out] : strings) RETURN_IF_ERROR(r.String(j, at, key, out));
  RETURN_IF_ERROR(r.Bool(j, at, "git_dirty", &p->git_dirty));
  RETURN_IF_ERROR(r.Int(j, at, "threads", &p->threads));
  if (j.contains("shard_plan_sha256")) RETURN_IF_ERROR(r.String(j, at, "shard_plan_sha256", &p->shard_plan_sha256));
  if (version >= 2) {
    RETURN_IF_ERROR(ReadMachine(r, j, at, &p->machine));
    RETURN_IF_ERROR(ReadVersions(r, j, at, &p->versions));
  }
  if (!j.contains("merged_from")) return Status::Ok();
  const Json* list = nullptr;
  RETURN_IF_ERROR(r.Array(j, at, "merged_from", &list));
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string e = Reader::Key(at, "merged_from") + "[" + std::to_string(i) + "]";
    MergedFrom m;
    const std::pair<const char*, std::string*> fields[] = {
        {"file", &m.file}, {"git_commit", &m.git_commit}, {"config_sha256", &m.config_sha256}, {"shard", &m.shard}};
    for (const auto& [key, out] : fields) RETURN_IF_ERROR(r.String((*list)[i], e, key, out));
    RETURN_IF_ERROR(r.Bool((*list)[i], e, "git_dirty", &m.git_dirty));
    if ((*list)[i].contains("shard_plan_sha256"))
      RETURN_IF_ERROR(r.String((*list)[i], e, "shard_plan_sha256", &m.shard_plan_sha256));
    if (version >= 2) RETURN_IF_ERROR(ReadMachine(r, (*list)[i], e, &m.machine));
    p->merged_from.push_back(std::move(m));
  }
  return Status::Ok();
}

// Stage order is kept as written: it is the order the encoder ran them.
Status ReadTimings(const Reader& r, const Json& j, const std::string& at, PointTimings* t) {
  RETURN_IF_ERROR(r.Int(j, at, "repetitions", &t->repetitions));
  RETURN_IF_ERROR(r.Pooled(j, at, "encode_seconds", &t->encode_seconds));
  RETURN_IF_ERROR(r.Pooled(j, at, "decode_seconds", &t->decode_seconds));
  RETURN_IF_ERROR(r.Pooled(j, at, "metrics_seconds", &t->metrics_seconds));
  const Json* stages = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "stages", &stages));
  for (auto it = stages->begin(); it != stages->end(); ++it) {
    StageSeconds s;
    s.name = it.key();
    RETURN_IF_ERROR(r.Pooled(*stages, Reader::Key(at, "stages"), it.key(), &s.seconds));
    t->stages.push_back(std::move(s));
  }
  return Status::Ok();
}

Status ReadPoint(const Reader& r, const Json& j, const std::string& at, int version, PointResult* p) {
  RETURN_IF_ERROR(r.String(j, at, "sequence", &p->sequence));
  RETURN_IF_ERROR(r.String(j, at, "label", &p->label));
  RETURN_IF_ERROR(r.String(j, at, "coder", &p->coder));
  RETURN_IF_ERROR(r.String(j, at, "descriptor", &p->descriptor));
  const Json* params = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "params", &params));
  for (auto it = params->begin(); it != params->end(); ++it) {
    PointParam q;
    RETURN_IF_ERROR(r.Param(*it, Reader::Key(Reader::Key(at, "params"), it.key()), it.key(), &q));
    p->params.push_back(std::move(q));
  }
  RETURN_IF_ERROR(ReadSwept(r, j, at, &p->swept));
  const Json* part = nullptr;
  RETURN_IF_ERROR(r.Object(j, at, "rate", &part));
  RETURN_IF_ERROR(ReadRate(r, *part, Reader::Key(at, "rate"), &p->rate));
  RETURN_IF_ERROR(r.Object(j, at, "distortion", &part));
  RETURN_IF_ERROR(ReadDistortionScalars(r, *part, Reader::Key(at, "distortion"), &p->distortion));
  if (version == 1) RETURN_IF_ERROR(ReadPerFrameSeries(r, *part, Reader::Key(at, "distortion"), &p->distortion));
  RETURN_IF_ERROR(r.Object(j, at, "timings", &part));
  RETURN_IF_ERROR(ReadTimings(r, *part, Reader::Key(at, "timings"), &p->timings));
  return r.Unsigned(j, at, "peak_rss_bytes", &p->peak_rss_bytes);
}

// The "per_frame" section: exactly one entry per point, found by identity.
Status ReadPerFrameSection(const Reader& r, const Json& root, std::vector<PointResult>* points) {
  std::map<std::string, size_t> index;  // identity -> point
  for (size_t k = 0; k < points->size(); ++k) {
    const PointResult& p = (*points)[k];
    const auto [it, fresh] = index.emplace(PointIdentity(p.sequence, p.descriptor), k);
    if (!fresh)
      return r.Error("points[" + std::to_string(k) + "]", "the same (sequence, descriptor) as points[" +
                                                              std::to_string(it->second) + "]: " + p.sequence + ", " +
                                                              p.descriptor);
  }
  const Json* list = nullptr;
  RETURN_IF_ERROR(r.Array(root, "", "per_frame", &list));
  std::vector<bool> seen(points->size(), false);
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string at = "per_frame[" + std::to_string(i) + "]";
    std::string sequence, descriptor;
    RETURN_IF_ERROR(r.String((*list)[i], at, "sequence", &sequence));
    RETURN_IF_ERROR(r.String((*list)[i], at, "descriptor", &descriptor));
    const auto it = index.find(PointIdentity(sequence, descriptor));
    if (it == index.end()) return r.Error(at, "(" + sequence + ", " + descriptor + ") is not a point of the file");
    if (seen[it->second])
      return r.Error(
          at, "a second entry for points[" + std::to_string(it->second) + "] (" + sequence + ", " + descriptor + ")");
    seen[it->second] = true;
    RETURN_IF_ERROR(ReadPerFrameSeries(r, (*list)[i], at, &(*points)[it->second].distortion));
  }
  for (size_t k = 0; k < points->size(); ++k)
    if (!seen[k])
      return r.Error("per_frame", "no entry for points[" + std::to_string(k) + "] (" + (*points)[k].sequence + ", " +
                                      (*points)[k].descriptor + ")");
  return Status::Ok();
}

// Version 1 wrote every parameter as a real: those the coder's table types
// as integers (kInteger, kBoolean, kEnum) become integers again. A coder
// the registry does not know keeps its reals (they still compare equal).
void TypeVersion1Params(const CoderRegistry& registry, std::vector<PointResult>* points) {
  std::map<std::string, std::vector<ParamInfo>> tables;  // coder -> its table
  for (PointResult& p : *points) {
    auto table = tables.find(p.coder);
    if (table == tables.end()) {
      auto coder = registry.Create(p.coder);
      table = tables.emplace(p.coder, coder.ok() ? (*coder)->Params() : std::vector<ParamInfo>{}).first;
    }
    auto retype = [&](PointParam* q) {
      // Exactly representable integers only (parameters are 32-bit).
      constexpr double kExact = 9007199254740992.0;  // 2^53
      if (q->type != PointParam::Type::kReal || std::trunc(q->real) != q->real || std::fabs(q->real) > kExact) return;
      for (const ParamInfo& info : table->second)
        if (info.key == q->key && info.integer()) *q = PointParam::Integer(q->key, static_cast<int64_t>(q->real));
    };
    for (PointParam& q : p.params) retype(&q);
    if (p.swept) retype(&*p.swept);
  }
}

Status ReadSequence(const Reader& r, const Json& j, const std::string& at, SequenceResult* s) {
  RETURN_IF_ERROR(r.String(j, at, "name", &s->name));
  if (j.contains("data")) RETURN_IF_ERROR(r.String(j, at, "data", &s->data));
  if (j.contains("path")) RETURN_IF_ERROR(r.String(j, at, "path", &s->path));
  RETURN_IF_ERROR(r.Frames(j, at, &s->frames));
  RETURN_IF_ERROR(r.String(j, at, "input_sha256", &s->input_sha256));
  return ReadFacts(r, j, at, &s->facts);
}

}  // namespace

// Median, not mean: one slow run (page cache, another process) must not move
// the figure.
PooledSeconds Pool(std::vector<double> samples) {
  std::sort(samples.begin(), samples.end());
  const size_t n = samples.size();
  PooledSeconds p;
  if (n == 0) return p;
  p.min = samples.front();
  p.max = samples.back();
  p.median = n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
  return p;
}

double PointParam::number() const {
  switch (type) {
    case Type::kInteger:
      return static_cast<double>(integer);
    case Type::kReal:
      return real;
    case Type::kString:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

bool PointParam::operator==(const PointParam& other) const {
  if (key != other.key || numeric() != other.numeric()) return false;
  if (!numeric()) return text == other.text;
  if (type == Type::kInteger && other.type == Type::kInteger) return integer == other.integer;
  return number() == other.number();
}

StatusOr<PointParam> TypedParam(const std::string& coder, const ParamInfo& info, const std::string& text) {
  // The table's own parser: the canonical text of a boolean or an
  // enumeration is its numeric code, that of a string the string.
  ASSIGN_OR_RETURN(const ParamValue v, ParseParamValue(coder, info, text));
  if (info.kind == ParamKind::kString) return PointParam::String(info.key, v.text);
  if (!info.integer()) return PointParam::Real(info.key, v.number);
  return PointParam::Integer(info.key, static_cast<int64_t>(v.number));
}

StatusOr<TypedPointParams> TypedParams(const Coder& coder, const std::optional<std::string>& swept_key) {
  TypedPointParams out;
  const std::vector<ParamInfo> infos = coder.Params();
  for (const CoderParamValue& v : coder.Values()) {
    const auto info = std::find_if(infos.begin(), infos.end(), [&](const ParamInfo& i) { return i.key == v.key; });
    if (info == infos.end())
      return InternalError("coder '" + coder.name() + "': Values() has '" + v.key + "', which Params() does not list");
    ASSIGN_OR_RETURN(PointParam param, TypedParam(coder.name(), *info, v.value));
    out.params.push_back(std::move(param));
  }
  if (swept_key) {
    const auto swept =
        std::find_if(out.params.begin(), out.params.end(), [&](const PointParam& q) { return q.key == *swept_key; });
    if (swept == out.params.end())
      return InternalError("coder '" + coder.name() + "': the swept key '" + *swept_key + "' is not a parameter");
    out.swept = *swept;
  }
  return out;
}

Json ToJson(const Machine& m) {
  auto or_unknown = [](const auto& v) { return v ? Json(*v) : Json(kUnknown); };
  return {{"cpu_model", m.cpu_model},
          {"logical_cores", or_unknown(m.logical_cores)},
          {"physical_cores", or_unknown(m.physical_cores)},
          {"memory_total_bytes", or_unknown(m.memory_total_bytes)},
          {"os", m.os},
          {"kernel", m.kernel},
          {"arch", m.arch}};
}

Json ToJson(const Versions& v) {
  return {{"famcbench", v.famcbench}, {"stream_format", v.stream_format ? Json(*v.stream_format) : Json(kUnknown)},
          {"zstd", v.zstd},           {"draco", v.draco},
          {"eigen", v.eigen},         {"nlohmann_json", v.nlohmann_json},
          {"openmp", v.openmp},       {"cli11", v.cli11}};
}

Json ToJson(const Provenance& p) {
  Json j = {{"git_commit", p.git_commit},
            {"git_dirty", p.git_dirty},
            {"compiler", p.compiler},
            {"flags", p.flags},
            {"build_type", p.build_type},
            {"threads", p.threads},
            {"date", p.date},
            {"config_path", p.config_path},
            {"config_sha256", p.config_sha256},
            {"shard", p.shard}};
  // Only a planned shard has it: a --shard i/N file keeps its bytes.
  if (!p.shard_plan_sha256.empty()) j["shard_plan_sha256"] = p.shard_plan_sha256;
  j["machine"] = ToJson(p.machine);
  j["versions"] = ToJson(p.versions);
  if (!p.merged_from.empty()) {
    Json list = Json::array();
    for (const MergedFrom& m : p.merged_from) {
      Json e = {{"file", m.file},
                {"git_commit", m.git_commit},
                {"git_dirty", m.git_dirty},
                {"config_sha256", m.config_sha256},
                {"shard", m.shard}};
      if (!m.shard_plan_sha256.empty()) e["shard_plan_sha256"] = m.shard_plan_sha256;
      e["machine"] = ToJson(m.machine);
      list.push_back(std::move(e));
    }
    j["merged_from"] = list;
  }
  return j;
}

Json ToJson(const PointTimings& t) {
  Json stages = Json::object();
  for (const StageSeconds& s : t.stages) stages[s.name] = Pooled(s.seconds);
  return {{"repetitions", t.repetitions},
          {"encode_seconds", Pooled(t.encode_seconds)},
          {"decode_seconds", Pooled(t.decode_seconds)},
          {"metrics_seconds", Pooled(t.metrics_seconds)},
          {"stages", stages}};
}

Json ToJson(const PointParam& q) {
  switch (q.type) {
    case PointParam::Type::kInteger:
      return q.integer;
    case PointParam::Type::kReal:
      return q.real;
    case PointParam::Type::kString:
      break;
  }
  return q.text;
}

namespace {

Json SweptJson(const std::optional<PointParam>& swept) {
  return swept ? Json{{"key", swept->key}, {"value", ToJson(*swept)}} : Json(nullptr);
}

}  // namespace

Json ToJson(const PointResult& p) {
  Json params = Json::object();
  for (const PointParam& q : p.params) params[q.key] = ToJson(q);
  const Json swept = SweptJson(p.swept);
  return {{"sequence", p.sequence},
          {"label", p.label},
          {"coder", p.coder},
          {"descriptor", p.descriptor},
          {"params", params},
          {"swept", swept},
          {"rate", ToJson(p.rate)},
          {"distortion", DistortionScalarsJson(p.distortion)},
          {"timings", ToJson(p.timings)},
          {"peak_rss_bytes", p.peak_rss_bytes}};
}

Json PerFrameJson(const PointResult& p) {
  Json j = {{"sequence", p.sequence}, {"descriptor", p.descriptor}};
  const Json series = DistortionPerFrameJson(p.distortion);
  for (auto it = series.begin(); it != series.end(); ++it) j[it.key()] = *it;
  return j;
}

Json ToJson(const SequenceResult& s) {
  Json j = {{"name", s.name}};
  if (!s.data.empty()) j["data"] = s.data;
  if (!s.path.empty()) j["path"] = s.path;
  j["frames"] = Frames(s.frames);
  j["input_sha256"] = s.input_sha256;
  const Json facts = ToJson(s.facts);
  for (auto it = facts.begin(); it != facts.end(); ++it) j[it.key()] = *it;
  return j;
}

Json UnitsJson(const ResultsFile& r) {
  std::optional<double> fps;
  for (size_t i = 0; i < r.points.size(); ++i) {
    if (i == 0) fps = r.points[i].rate.fps;
    if (fps && r.points[i].rate.fps != *fps) fps.reset();
  }
  if (r.points.empty()) fps.reset();
  const Json seconds = {{"unit", "second"}, {"clock", "wall"}};
  return {{"rate", RateUnitsJson(fps)},
          {"distortion", DistortionScalarUnitsJson()},
          {"per_frame", DistortionPerFrameUnitsJson()},
          {"timings",
           {{"repetitions", {{"unit", "count"}}},
            {"encode_seconds", seconds},
            {"decode_seconds", seconds},
            {"metrics_seconds", seconds},
            {"stages", seconds}}},
          {"peak_rss_bytes", {{"unit", "byte"}}},
          {"sequences", AnimationFactsUnitsJson()}};
}

Json ToJson(const ResultsFile& r) {
  Json sequences = Json::array();
  for (const SequenceResult& s : r.sequences) sequences.push_back(ToJson(s));
  Json points = Json::array();
  Json per_frame = Json::array();
  for (const PointResult& p : r.points) {
    points.push_back(ToJson(p));
    per_frame.push_back(PerFrameJson(p));
  }
  Json failed = Json::array();
  for (const FailedPoint& p : r.failed) failed.push_back(ToJson(p));
  return {{"schema", {{"name", kResultsSchemaName}, {"version", kResultsSchemaVersion}}},
          {"units", UnitsJson(r)},
          {"provenance", ToJson(r.provenance)},
          {"config", r.config},
          {"sequences", sequences},
          {"points", points},
          {"per_frame", per_frame},
          {"failed_points", failed}};
}

Json ToJson(const FailedPoint& p) {
  Json j = {{"sequence", p.sequence}, {"label", p.label}, {"coder", p.coder}, {"descriptor", p.descriptor}};
  j["swept"] = SweptJson(p.swept);
  j["message"] = p.message;
  return j;
}

StatusOr<ResultsFile> ResultsFileFromJson(const Json& json, const std::string& source, const CoderRegistry& registry) {
  const Reader r(source);
  const Json* part = nullptr;
  RETURN_IF_ERROR(r.Object(json, "", "schema", &part));
  std::string name;
  int version = 0;
  RETURN_IF_ERROR(r.String(*part, "schema", "name", &name));
  if (name != kResultsSchemaName)
    return r.Error("schema.name", "'" + name + "' is not a " + kResultsSchemaName + " file");
  RETURN_IF_ERROR(r.Int(*part, "schema", "version", &version));
  if (version < kOldestResultsSchemaVersion || version > kResultsSchemaVersion)
    return Status(StatusCode::kUnsupportedVersion, source + ": schema.version " + std::to_string(version) +
                                                       " (this build reads " +
                                                       std::to_string(kOldestResultsSchemaVersion) + " to " +
                                                       std::to_string(kResultsSchemaVersion) + ")");
  ResultsFile out;
  // "units" is derived from the figures (UnitsJson): checked, not kept.
  if (version >= 2) RETURN_IF_ERROR(r.Object(json, "", "units", &part));
  RETURN_IF_ERROR(r.Object(json, "", "provenance", &part));
  RETURN_IF_ERROR(ReadProvenance(r, *part, "provenance", version, &out.provenance));
  RETURN_IF_ERROR(r.Object(json, "", "config", &part));
  out.config = *part;
  RETURN_IF_ERROR(r.Array(json, "", "sequences", &part));
  for (size_t i = 0; i < part->size(); ++i) {
    SequenceResult s;
    RETURN_IF_ERROR(ReadSequence(r, (*part)[i], "sequences[" + std::to_string(i) + "]", &s));
    out.sequences.push_back(std::move(s));
  }
  RETURN_IF_ERROR(r.Array(json, "", "points", &part));
  for (size_t i = 0; i < part->size(); ++i) {
    PointResult p;
    RETURN_IF_ERROR(ReadPoint(r, (*part)[i], "points[" + std::to_string(i) + "]", version, &p));
    out.points.push_back(std::move(p));
  }
  if (version >= 2)
    RETURN_IF_ERROR(ReadPerFrameSection(r, json, &out.points));
  else
    TypeVersion1Params(registry, &out.points);
  // "failed_points" came with issue 17: older files have none.
  if (json.contains("failed_points")) {
    RETURN_IF_ERROR(r.Array(json, "", "failed_points", &part));
    for (size_t i = 0; i < part->size(); ++i) {
      const std::string at = "failed_points[" + std::to_string(i) + "]";
      const Json& f = (*part)[i];
      FailedPoint p;
      for (const auto& [key, out_field] : {std::pair<const char*, std::string*>{"sequence", &p.sequence},
                                           {"label", &p.label},
                                           {"coder", &p.coder},
                                           {"descriptor", &p.descriptor},
                                           {"message", &p.message}})
        RETURN_IF_ERROR(r.String(f, at, key, out_field));
      RETURN_IF_ERROR(ReadSwept(r, f, at, &p.swept));
      out.failed.push_back(std::move(p));
    }
  }
  return out;
}

StatusOr<ResultsFile> ReadResultsFile(const std::string& path, const CoderRegistry& registry) {
  ASSIGN_OR_RETURN(const Json json, ReadJsonFile(path));
  return ResultsFileFromJson(json, path, registry);
}

Status WriteResultsFile(const std::string& path, const ResultsFile& results) {
  return WriteFileAtomic(path, JsonText(ToJson(results), 1) + "\n");
}

bool SameFigures(const PointResult& a, const PointResult& b) {
  // Through the JSON form: NaN (null) compares equal to NaN, as in the files,
  // and a field added to the point is compared without a change here.
  auto figures = [](const PointResult& p) {
    Json j = ToJson(p);
    j.erase("timings");
    j.erase("peak_rss_bytes");
    j.erase("params");  // by value below: 5 equals 5.0
    j.erase("swept");
    j["per_frame"] = DistortionPerFrameJson(p.distortion);
    return JsonText(j);
  };
  return a.params == b.params && a.swept == b.swept && figures(a) == figures(b);
}

namespace {

template <class Point>
void SortByConfig(const SweepConfig& config, std::vector<Point>* points) {
  // Sorting by config positions rather than by name keeps the order a reader
  // wrote in the config (ladders low to high or high to low, as given).
  constexpr size_t kAfter = std::numeric_limits<size_t>::max();
  auto key = [&](const Point& p) {
    size_t s = kAfter, k = kAfter, l = kAfter;
    for (size_t i = 0; i < config.sequences.size(); ++i)
      if (config.sequences[i].name == p.sequence) s = i;
    for (size_t i = 0; i < config.coders.size(); ++i) {
      if (config.coders[i].label != p.label) continue;
      k = i;
      const auto& ladder = config.coders[i].ladder;
      if (!ladder)
        l = p.swept ? kAfter : 0;
      else if (p.swept && p.swept->key == ladder->key)
        for (size_t v = 0; v < ladder->values.size(); ++v)
          if (ladder->values[v] == p.swept->number()) l = v;
    }
    return std::make_tuple(s, k, l, p.sequence, p.label, p.descriptor);
  };
  std::stable_sort(points->begin(), points->end(), [&](const Point& a, const Point& b) { return key(a) < key(b); });
}

}  // namespace

void SortPoints(const SweepConfig& config, std::vector<PointResult>* points) { SortByConfig(config, points); }
void SortPoints(const SweepConfig& config, std::vector<FailedPoint>* points) { SortByConfig(config, points); }

std::string PointIdentity(const std::string& sequence, const std::string& descriptor) {
  return sequence + "\n" + descriptor;
}

std::vector<SequenceResult> UsedSequences(const SweepConfig& config, const std::map<std::string, SequenceResult>& known,
                                          const std::vector<PointResult>& points) {
  std::set<std::string> used;
  for (const PointResult& p : points) used.insert(p.sequence);
  std::vector<SequenceResult> out;
  for (const SequenceSpec& s : config.sequences) {
    auto it = known.find(s.name);
    if (used.erase(s.name) && it != known.end()) out.push_back(it->second);
  }
  for (const std::string& name : used) {  // not in the config (a forced merge): by name
    auto it = known.find(name);
    if (it != known.end()) out.push_back(it->second);
  }
  return out;
}

}  // namespace famc
