// The `external` coder (docs/external_codecs.md): an encoder and a decoder
// that are commands the user gives (codec/external/external_codec.h), in the
// registry like every coder, so that configs, descriptors, --set, sweeps,
// tables and the RD gate treat it as one.
//
// Parameters: name, encode, decode (strings), timeout_s (seconds), and any
// other key=value as a user parameter, substituted as {KEY} (so it can be
// swept by a ladder). The descriptor lists name, encode, decode, timeout_s,
// then the user parameters in key order.
//
// Its stream is the file its encoder writes, not a .famc stream: the sweep
// runs it (bench/runner/point_runner.cc) and measures that file. Encode()
// and Decode() of the .famc pipeline refuse it with a message saying so;
// famcbench never runs a command read from a file.
#pragma once

#include <memory>
#include <vector>

#include "codec/external/external_codec.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/registry.h"

namespace famc {

class ExternalCoder final : public Coder {
 public:
  ExternalCoder();

  const std::string& name() const override;
  CoderId id() const override { return CoderId::kExternal; }
  const std::string& summary() const override;
  // The four fixed parameters, then the user parameters set so far.
  std::vector<ParamInfo> Params() const override;
  // A key that is not a fixed parameter becomes a user parameter (its text
  // kept as given); it must be a placeholder name (command_line.h).
  Status Set(std::string_view key, std::string_view value) override;
  std::vector<CoderParamValue> Values() const override;
  Status Validate() const override;
  StatusOr<EncoderOutput> Encode(const Animation& animation, const EncodeInputs& inputs = {}) const override;
  StatusOr<Animation> Decode(const ParsedStream& stream, const PartialDecode& partial = {}) const override;
  std::unique_ptr<Coder> Clone() const override { return std::make_unique<ExternalCoder>(*this); }
  bool UsesPartition() const override { return false; }
  std::vector<CoderParamValue> TestSettings() const override { return {}; }
  bool AcceptsUserParams() const override { return true; }
  bool WritesStreams() const override { return false; }
  std::string DisplayName() const override { return options_.name; }

  const ExternalCodecOptions& options() const { return options_; }

 private:
  ExternalCodecOptions options_;
};

}  // namespace famc
