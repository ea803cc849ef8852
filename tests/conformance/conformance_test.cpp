// The conformance suite: every coder the registry knows, found through the
// registry (conformance_registry.h: the built-in coders plus the test-only
// example coder of this folder), passes the same checks. A coder added to
// the registry is covered without editing this file.
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "bench/runner/json_text.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "famc_test_paths.h"
#include "tests/conformance/conformance_registry.h"
#include "tests/conformance/corruption.h"
#include "tests/conformance/golden.h"
#include "tests/conformance/test_clip.h"

namespace famc {
namespace {

const CoderRegistry& Registry() { return testing::ConformanceRegistry(); }

std::unique_ptr<Coder> Configured(const std::string& name) { return testing::ConfiguredCoder(name); }

const Animation& Clip() {
  static const Animation clip = testing::ConformanceClip();
  return clip;
}

// A value just outside the allowed ones, in text form; empty when none
// exists (a string parameter accepts any text without ',' or '=').
std::vector<std::string> OutsideValues(const ParamInfo& p) {
  switch (p.kind) {
    case ParamKind::kInteger: {
      long long below = static_cast<long long>(p.min_value) - 1, above = static_cast<long long>(p.max_value) + 1;
      if (p.sentinel && below == *p.sentinel) --below;
      if (p.sentinel && above == *p.sentinel) ++above;
      return {std::to_string(below), std::to_string(above)};
    }
    case ParamKind::kReal: {
      const double span = std::max(1.0, p.max_value - p.min_value);
      return {FormatParamValue(p.min_value - span, false), FormatParamValue(p.max_value + span, false), "nan"};
    }
    case ParamKind::kBoolean:
      return {"2", "maybe"};
    case ParamKind::kEnum: {
      int largest = 0;
      for (const EnumName& e : p.enum_names) largest = std::max(largest, e.code);
      return {std::to_string(largest + 1), "no-such-value"};
    }
    case ParamKind::kString:
      return {"a,b", "k=v"};
  }
  return {};
}

}  // namespace

TEST_CASE("conformance: the suite covers every coder of `famcbench encode --help`", "[conformance]") {
  const std::vector<std::string> builtin = CoderRegistry::Builtin().StreamCoderNames();
  REQUIRE(builtin.size() >= 10);  // none, 5 FAMC coders, 4 baselines at the time of writing
  const std::vector<std::string> here = Registry().Names();
  for (const std::string& name : builtin) CHECK(std::find(here.begin(), here.end(), name) != here.end());
}

TEST_CASE("conformance: closed loop, descriptor round trip and thread-independent bytes", "[conformance]") {
  for (const testing::ConformanceCase& c : testing::ConformanceCases()) {
    const std::string& name = c.label;
    INFO("coder " << name);
    const std::unique_ptr<Coder>& coder = c.coder;
    auto enc = Encode(Clip(), *coder);
    REQUIRE(enc.ok());
    // Closed loop: the encoder's reconstruction is what the decoder returns.
    auto dec = Decode(enc->bytes, name + ".famc", Registry());
    REQUIRE(dec.ok());
    CHECK(dec->positions() == enc->reconstruction.positions());
    CHECK(dec->triangles() == Clip().triangles());
    // Descriptor: parse -> format -> parse gives the same coder and stream.
    CHECK(enc->descriptor == coder->Descriptor());
    auto again = Registry().FromDescriptor(enc->descriptor);
    REQUIRE(again.ok());
    CHECK((*again)->Descriptor() == enc->descriptor);
    auto info = InspectStream(enc->bytes, name + ".famc", Registry());
    REQUIRE(info.ok());
    CHECK(info->descriptor == enc->descriptor);
    // 1 and 2 threads: the same bytes.
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    auto one = Encode(Clip(), **again);
    omp_set_num_threads(2);
    auto two = Encode(Clip(), **again);
    omp_set_num_threads(saved);
    REQUIRE(one.ok());
    REQUIRE(two.ok());
    CHECK(one->bytes == enc->bytes);
    CHECK(two->bytes == enc->bytes);
  }
}

TEST_CASE("conformance: every parameter's range is enforced, naming coder, key, value and range", "[conformance]") {
  for (const std::string& name : Registry().Names()) {
    auto coder = Registry().Create(name);
    REQUIRE(coder.ok());
    for (const ParamInfo& p : (*coder)->Params()) {
      // The default is allowed and its canonical text parses back.
      CHECK((*coder)->Set(p.key, FormatParamValue(p, p.default_value)).ok());
      for (const std::string& bad : OutsideValues(p)) {
        INFO("coder " << name << ", " << p.key << "=" << bad);
        auto c = Registry().Create(name, {{p.key, bad}});
        REQUIRE_FALSE(c.ok());
        CHECK(c.status().code() == StatusCode::kInvalidArgument);
        const std::string& m = c.status().message();
        CHECK(m.find("coder '" + name + "'") != std::string::npos);
        CHECK(m.find("parameter '" + p.key + "'") != std::string::npos);
        CHECK(m.find("'" + bad + "'") != std::string::npos);
        CHECK(m.find(p.AllowedText()) != std::string::npos);
      }
    }
  }
}

TEST_CASE("conformance: corrupted payloads are rejected cleanly", "[conformance]") {
  for (const testing::ConformanceCase& c : testing::ConformanceCases()) {
    const std::string& name = c.label;
    INFO("coder " << name);
    const std::unique_ptr<Coder>& coder = c.coder;
    auto enc = Encode(Clip(), *coder);
    REQUIRE(enc.ok());
    testing::ExpectCorruptionsRejected(*coder, enc->bytes, Registry(), name == "none" ? 0.5 : 0.75);
  }
}

TEST_CASE("conformance: every built-in coder's golden stream decodes to its recorded hash", "[conformance]") {
  const std::string dir = testing::GoldenDir(FAMC_SOURCE_DIR);
  auto read = ReadJsonFile(dir + "/manifest.json");
  INFO(read.status().ToString());
  REQUIRE(read.ok());
  const FiguresJson& manifest = *read;
  REQUIRE(manifest.at("format_version").get<int>() == kFormatVersion);
  std::vector<std::string> names;
  for (const std::string& name : CoderRegistry::Builtin().StreamCoderNames()) {
    names.push_back(name);
    for (const testing::CoderVariant& v : testing::CoderVariants(*CoderRegistry::Builtin().Create(name).value()))
      names.push_back(name + v.suffix);
  }
  for (const std::string& name : names) {
    INFO("coder " << name << " (regenerate with scripts/make-goldens.sh, CONTRIBUTING.md)");
    REQUIRE(manifest.at("coders").contains(name));
    const FiguresJson& entry = manifest.at("coders").at(name);
    auto stream = ReadFileBytes(dir + "/" + name + ".famc");
    REQUIRE(stream.ok());
    CHECK(Sha256Hex(*stream) == entry.at("stream_sha256").get<std::string>());
    auto dec = Decode(*stream, name + ".famc");
    REQUIRE(dec.ok());
    CHECK(testing::DecodedSha256(*dec) == entry.at("decoded_sha256").get<std::string>());
    // Encoding the clip again gives the golden bytes: a change to a stream
    // is deliberate (new goldens or a new format version), never silent.
    auto coder = CoderRegistry::Builtin().FromDescriptor(entry.at("descriptor").get<std::string>());
    REQUIRE(coder.ok());
    auto enc = Encode(Clip(), **coder);
    REQUIRE(enc.ok());
    CHECK(enc->bytes == *stream);
  }
}

}  // namespace famc
