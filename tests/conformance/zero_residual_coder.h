// A test-only FAMC residual coder: it codes no residual at all (an empty
// chunk; the decoder rebuilds zeros), so its stream is the motion model's
// prediction. It is here to show, and to test, that a residual coder is
// one folder's files and one registry line (CONTRIBUTING.md): nothing in
// codec/ knows of it. It asks for the motion at its own qAT.
#pragma once

#include <memory>
#include <vector>

#include "codec/core/params.h"
#include "codec/residual/residual_coder.h"

namespace famc::testing {

struct ZeroResidualOptions {
  int qat = 12;  // the qAT it asks the motion model for, [4, 24] bits
  Status Validate() const { return Status::Ok(); }
};

struct ZeroResidualCoderSpec {
  using Options = ZeroResidualOptions;
  static constexpr const char* kName = "zero-residual";
  static constexpr const char* kSummary = "test only: the motion model's prediction, no residual";
  static std::vector<ParamField<Options>> Params();
  static std::unique_ptr<ResidualEncoder> MakeEncoder(const Options& options);
  static std::unique_ptr<ResidualDecoder> MakeDecoder(const Options& options);
  static std::vector<CoderParamValue> TestSettings() { return {{"clusters", "3"}}; }
};

}  // namespace famc::testing
