// The coder registry: coder names -> factories (STYLE.md lesson 4).
//
// Names are what users type (`--coder lift`, configs); CoderId
// (stream_ids.h) is what streams store. Both map to the same entry, but the
// registry is the only place that knows names, and an unknown name is an
// error listing the known ones, never a silent fallback.
//
// Coders of one's own (docs/library.md): copy the built-in registry and
// register them in the copy, with the id CoderId::kUnregistered,
//
//   CoderRegistry registry = CoderRegistry::Builtin();  // a copy, built-ins kept
//   RETURN_IF_ERROR(registry.Register(&MakeMyCoder));
//
// then hand `registry` to everything that creates or decodes coders (Decode,
// ReadConfig, RunSweep). Any number of coders may share kUnregistered: a
// stream carrying it is decoded by the coder registered under the name its
// header records, and a registry without that name (the built-in one) refuses
// the stream with kCorruptStream naming it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "codec/core/status.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"
#include "codec/pipeline/stream_ids.h"

namespace famc {

// Makes a default-configured coder.
using CoderFactory = std::function<std::unique_ptr<Coder>()>;

class CoderRegistry {
 public:
  CoderRegistry() = default;  // empty (tests build their own)

  // The registry of every built-in coder ("none", and the FAMC coders as
  // they land). Shared, never modified after construction.
  static const CoderRegistry& Builtin();

  // Copyable: a copy holds the same factories and is independent of the
  // original (registering in it leaves the original as it was).

  // Adds a coder. Fails (kInvalidArgument) if its name is taken, or its id
  // unless the id is CoderId::kUnregistered (which coders registered outside
  // famcbench share, told apart by name).
  Status Register(CoderFactory factory);

  // Registered names, in registration order.
  std::vector<std::string> Names() const;
  // The names of the coders that write .famc streams (Coder::WritesStreams:
  // every built-in coder but `external`), in registration order: what the
  // stream suites (conformance, golden streams, fuzzing) iterate.
  std::vector<std::string> StreamCoderNames() const;

  // A default-configured coder. Unknown name -> kInvalidArgument listing the
  // known names.
  StatusOr<std::unique_ptr<Coder>> Create(std::string_view name) const;
  // Create(name), then Set() every setting in order, then Validate().
  StatusOr<std::unique_ptr<Coder>> Create(std::string_view name, const std::vector<CoderParamValue>& settings) const;
  // The coder that writes `id`, default-configured; kCorruptStream if none,
  // and for kUnregistered, which names no single coder (FromStreamHeader
  // finds those by the recorded name).
  StatusOr<std::unique_ptr<Coder>> CreateById(CoderId id) const;

  // Parses a descriptor "name" or "name:k=v,k=v" (Coder::Descriptor()):
  // Create(name, {k=v...}). Parameters not listed keep their defaults.
  StatusOr<std::unique_ptr<Coder>> FromDescriptor(std::string_view descriptor) const;

  // The coder recorded in a parsed stream header: by id (kUnregistered: by
  // the recorded name among the coders registered with that id), its name
  // must match the recorded one, and the recorded parameters are applied.
  // Errors are kCorruptStream naming the stream.
  StatusOr<std::unique_ptr<Coder>> FromStreamHeader(const ParsedStream& stream) const;

 private:
  struct Entry {
    std::string name;
    CoderId id;
    CoderFactory factory;
  };
  std::vector<Entry> entries_;
};

// Splits "key=value" (the CLI's --set argument). Fails (kInvalidArgument)
// without '=' or with an empty key.
StatusOr<CoderParamValue> ParseKeyValue(std::string_view text);

}  // namespace famc
