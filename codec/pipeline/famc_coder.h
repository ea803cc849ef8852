// A FAMC coder from a residual-coder spec: the shared motion model
// (famc_encoder.h, famc_decoder.h) with the spec's residual coder behind it.
//
// A spec is a struct with
//   using Options = ...;   // the residual coder's typed options, with a
//                          // Status Validate() const for cross-field rules
//   static constexpr const char* kName;     // what users type, "lift"
//   static constexpr const char* kSummary;  // one line for --help
//   static std::vector<ParamField<Options>> Params();  // core/params.h
//   static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options&);
//   static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options&);
//   static std::vector<CoderParamValue> TestSettings();  // Coder::TestSettings
// and registering it is one line in famc_coders.cc:
//   MakeFamcCoder<LiftCoderSpec>(CoderId::kLift)
// The coder's parameters are the spec's, then the motion model's
// (FamcMotionParams), in that order in its descriptor.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "codec/pipeline/coder.h"
#include "codec/pipeline/famc_decoder.h"
#include "codec/pipeline/famc_encoder.h"
#include "codec/pipeline/famc_shared.h"

namespace famc {

// The options of a FAMC coder: its residual coder's and the motion
// model's.
template <class ResidualOptions>
struct FamcCoderOptions {
  ResidualOptions residual;
  FamcMotionOptions motion;
  Status Validate() const {
    RETURN_IF_ERROR(residual.Validate());
    return motion.Validate();
  }
};

template <class Spec>
std::unique_ptr<Coder> MakeFamcCoder(CoderId id) {
  using Options = FamcCoderOptions<typename Spec::Options>;
  CoderDefinition<Options> def;
  def.name = Spec::kName;
  def.id = id;
  def.summary = Spec::kSummary;
  for (auto& f : Spec::Params())
    def.params.push_back(Rebase<Options, typename Spec::Options>(
        std::move(f), [](Options& o) -> typename Spec::Options& { return o.residual; }));
  for (auto& f : FamcMotionParams())
    def.params.push_back(
        Rebase<Options, FamcMotionOptions>(std::move(f), [](Options& o) -> FamcMotionOptions& { return o.motion; }));
  def.uses_partition = true;
  def.test_settings = Spec::TestSettings();
  def.encode = [](const Animation& a, const Options& o, const EncodeInputs& in) {
    const std::unique_ptr<ResidualEncoder> residual = Spec::MakeEncoder(o.residual);
    return EncodeFamc(a, o.motion, *residual, Spec::kName, in);
  };
  def.decode = [](const ParsedStream& s, const Options& o) {
    const std::unique_ptr<ResidualDecoder> residual = Spec::MakeDecoder(o.residual);
    return DecodeFamc(s, *residual, {});
  };
  if (Spec::MakeDecoder(typename Spec::Options{})->DecodesPartially())
    def.decode_partial = [](const ParsedStream& s, const Options& o, const PartialDecode& in) {
      const std::unique_ptr<ResidualDecoder> residual = Spec::MakeDecoder(o.residual);
      return DecodeFamc(s, *residual, in);
    };
  return MakeCoder(std::move(def));
}

}  // namespace famc
