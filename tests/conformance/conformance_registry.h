// The registry every conformance test iterates: the built-in coders
// (CoderRegistry::Builtin().StreamCoderNames()) plus the test-only example coder of this
// folder, registered by one line, so that a coder added to the registry is
// covered without editing any test.
#pragma once

#include <memory>
#include <string>

#include <catch2/catch.hpp>

#include "codec/pipeline/famc_coder.h"
#include "codec/pipeline/registry.h"
#include "tests/conformance/zero_residual_coder.h"

namespace famc::testing {

inline const CoderRegistry& ConformanceRegistry() {
  static const CoderRegistry registry = [] {
    CoderRegistry r;
    for (const std::string& name : CoderRegistry::Builtin().StreamCoderNames())
      REQUIRE(r.Register([name] { return CoderRegistry::Builtin().Create(name).value(); }).ok());
    REQUIRE(r.Register([] { return MakeFamcCoder<ZeroResidualCoderSpec>(CoderId::kUnregistered); }).ok());
    return r;
  }();
  return registry;
}

// The coder `name` of ConformanceRegistry() with its TestSettings().
inline std::unique_ptr<Coder> ConfiguredCoder(const std::string& name) {
  auto probe = ConformanceRegistry().Create(name);
  REQUIRE(probe.ok());
  auto coder = ConformanceRegistry().Create(name, (*probe)->TestSettings());
  REQUIRE(coder.ok());
  return std::move(coder).value();
}

}  // namespace famc::testing
