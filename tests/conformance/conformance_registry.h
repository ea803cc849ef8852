// The registry every conformance test iterates: the built-in coders
// (CoderRegistry::Builtin().StreamCoderNames()) plus the test-only example coder of this
// folder, registered by one line, so that a coder added to the registry is
// covered without editing any test.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "codec/pipeline/famc_coder.h"
#include "codec/pipeline/registry.h"
#include "tests/conformance/variants.h"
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

// What the conformance checks run on: every coder of ConformanceRegistry()
// with its TestSettings() (label = its name), and each of its variants
// (variants.h: motion=rdo as "<name>-rdo", pca's prediction=levels as
// "pca-levels"), so the modes of a coder added later are covered too.
struct ConformanceCase {
  std::string label;
  std::unique_ptr<Coder> coder;
};
inline std::vector<ConformanceCase> ConformanceCases() {
  std::vector<ConformanceCase> out;
  for (const std::string& name : ConformanceRegistry().Names()) {
    std::unique_ptr<Coder> coder = ConfiguredCoder(name);
    const std::vector<CoderVariant> variants = CoderVariants(*coder);
    out.push_back({name, coder->Clone()});
    for (const CoderVariant& v : variants) {
      std::unique_ptr<Coder> variant = coder->Clone();
      REQUIRE(variant->Set(v.key, v.value).ok());
      out.push_back({name + v.suffix, std::move(variant)});
    }
  }
  return out;
}

}  // namespace famc::testing
