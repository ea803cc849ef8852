#include "codec/pipeline/registry.h"

#include <cstdlib>

#include "codec/pipeline/builtin_coders.h"

namespace famc {
namespace {

CoderRegistry MakeBuiltin() {
  CoderRegistry r;
  // Built-in registrations cannot collide; a failure here is a programming error.
  for (auto list : {NoneCoderFactories(), FamcCoderFactories(), BaselineCoderFactories(), ExternalCoderFactories()})
    for (CoderFactory& f : list) {
      Status s = r.Register(std::move(f));
      if (!s.ok()) std::abort();
    }
  return r;
}

}  // namespace

const CoderRegistry& CoderRegistry::Builtin() {
  static const CoderRegistry registry = MakeBuiltin();
  return registry;
}

Status CoderRegistry::Register(CoderFactory factory) {
  std::unique_ptr<Coder> probe = factory();
  if (!probe) return InvalidArgumentError("coder registry: factory returned no coder");
  for (const Entry& e : entries_) {
    if (e.name == probe->name()) return InvalidArgumentError("coder registry: name '" + e.name + "' registered twice");
    if (e.id == probe->id() && e.id != CoderId::kUnregistered)
      return InvalidArgumentError("coder registry: coder id " + std::to_string(static_cast<int>(e.id)) + " of '" +
                                  probe->name() + "' already used by '" + e.name + "'");
  }
  entries_.push_back({probe->name(), probe->id(), std::move(factory)});
  return Status::Ok();
}

std::vector<std::string> CoderRegistry::Names() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_) names.push_back(e.name);
  return names;
}

std::vector<std::string> CoderRegistry::StreamCoderNames() const {
  std::vector<std::string> names;
  for (const Entry& e : entries_)
    if (e.factory()->WritesStreams()) names.push_back(e.name);
  return names;
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::Create(std::string_view name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e.factory();
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  return InvalidArgumentError("unknown coder '" + std::string(name) + "' (known coders: " + known + ")");
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::Create(std::string_view name,
                                                       const std::vector<CoderParamValue>& settings) const {
  ASSIGN_OR_RETURN(std::unique_ptr<Coder> coder, Create(name));
  for (const CoderParamValue& s : settings) RETURN_IF_ERROR(coder->Set(s.key, s.value));
  RETURN_IF_ERROR(coder->Validate());
  return coder;
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::CreateById(CoderId id) const {
  if (id == CoderId::kUnregistered)
    return CorruptStreamError(
        "coder id 255 is shared by the coders registered outside famcbench: they are found by "
        "name (FromStreamHeader)");
  for (const Entry& e : entries_)
    if (e.id == id) return e.factory();
  return CorruptStreamError("coder id " + std::to_string(static_cast<int>(id)) +
                            " is reserved but not built in this version");
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::FromDescriptor(std::string_view descriptor) const {
  const size_t colon = descriptor.find(':');
  const std::string_view name = descriptor.substr(0, colon);
  std::vector<CoderParamValue> settings;
  if (colon != std::string_view::npos) {
    std::string_view rest = descriptor.substr(colon + 1);
    while (true) {
      const size_t comma = rest.find(',');
      auto kv = ParseKeyValue(rest.substr(0, comma));
      if (!kv.ok()) return kv.status().WithPrefix("coder descriptor '" + std::string(descriptor) + "'");
      auto value = UnescapeDescriptorValue(kv->value);
      if (!value.ok()) return value.status().WithPrefix("coder descriptor '" + std::string(descriptor) + "'");
      kv->value = std::move(value).value();
      settings.push_back(std::move(kv).value());
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  return Create(name, settings);
}

StatusOr<std::unique_ptr<Coder>> CoderRegistry::FromStreamHeader(const ParsedStream& stream) const {
  const StreamHeader& h = stream.header;
  // Coders registered outside famcbench share one id; the recorded name picks one.
  auto create = [&]() -> StatusOr<std::unique_ptr<Coder>> {
    if (h.coder_id != CoderId::kUnregistered) return CreateById(h.coder_id);
    for (const Entry& e : entries_)
      if (e.id == h.coder_id && e.name == h.coder_name) return e.factory();
    return CorruptStreamError("coder '" + h.coder_name +
                              "' (id 255: a coder registered outside famcbench) is not in this registry; decode the "
                              "stream with a registry that holds it (docs/library.md)");
  };
  auto coder = create();
  if (!coder.ok()) return CorruptStreamError(stream.name + ": header: " + coder.status().message());
  if ((*coder)->name() != h.coder_name)
    return CorruptStreamError(stream.name + ": header: coder id " + std::to_string(static_cast<int>(h.coder_id)) +
                              " is '" + (*coder)->name() + "' but the recorded name is '" + h.coder_name + "'");
  for (const CoderParamValue& p : h.coder_params) {
    const Status s = (*coder)->Set(p.key, p.value);
    if (!s.ok()) return CorruptStreamError(stream.name + ": header: " + s.message());
  }
  const Status s = (*coder)->Validate();
  if (!s.ok()) return CorruptStreamError(stream.name + ": header: " + s.message());
  return std::move(coder).value();
}

StatusOr<CoderParamValue> ParseKeyValue(std::string_view text) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return InvalidArgumentError("setting '" + std::string(text) + "' is not of the form key=value");
  return CoderParamValue{std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

}  // namespace famc
