// A test-only coder with a parameter of every kind (integer, real, boolean,
// enumeration, string): none's chunks, positions scaled by `scale` on both
// sides (so the closed loop only holds when the decoder really received the
// recorded parameters). Used by the registry tests and by the runner's tests
// of typed parameters in results files.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "codec/pipeline/coder.h"
#include "codec/pipeline/none_decoder.h"
#include "codec/pipeline/none_encoder.h"

namespace famc::testing {

enum class FakeMode { kPlain = 0, kFancy = 3 };
struct FakeOptions {
  int bits = 8;        // bits, [1, 16]
  double scale = 1.0;  // dimensionless, [0.125, 4]
  bool flag = true;
  FakeMode mode = FakeMode::kPlain;
  std::string label = "x";
  Status Validate() const {
    if (bits == 13) return InvalidArgumentError("fake: bits must not be 13");
    return Status::Ok();
  }
};

inline Animation Scaled(Animation a, double s) {
  a.mutable_positions() *= s;
  return a;
}

// The fake coder under another name and id (coders from outside famcbench
// share CoderId::kUnregistered: registry_test.cpp).
inline std::unique_ptr<Coder> MakeNamedFakeCoder(const std::string& name, CoderId id) {
  CoderDefinition<FakeOptions> def;
  def.name = name;
  def.id = id;
  def.summary = "test coder";
  using O = FakeOptions;
  def.params = {IntParam<O>("bits", "bits", "quantization bits", 1, 16, &O::bits),
                RealParam<O>("scale", "", "position scale", 0.125, 4, &O::scale),
                BoolParam<O>("flag", "a flag", &O::flag),
                EnumParam<O>("mode", "a mode", {{"plain", 0}, {"fancy", 3}}, &O::mode),
                StringParam<O>("label", "a label", &O::label)};
  def.encode = [](const Animation& a, const FakeOptions& o, const EncodeInputs&) -> StatusOr<EncoderOutput> {
    ASSIGN_OR_RETURN(EncoderOutput out, EncodeNone(a, NoneOptions{}));
    out.reconstruction = Scaled(std::move(out.reconstruction), o.scale);
    return out;
  };
  def.decode = [](const ParsedStream& s, const FakeOptions& o) -> StatusOr<Animation> {
    ASSIGN_OR_RETURN(Animation a, DecodeNone(s, NoneOptions{}));
    return Scaled(std::move(a), o.scale);
  };
  return MakeCoder(std::move(def));
}

// Registered as "fake" under CoderId::kDct: only in a registry of its own.
inline std::unique_ptr<Coder> MakeFakeCoder() { return MakeNamedFakeCoder("fake", CoderId::kDct); }

}  // namespace famc::testing
