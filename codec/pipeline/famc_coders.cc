// The registry entries of the FAMC coders: one line per residual coder. A
// residual coder is a spec (famc_coder.h) in its own files; its stream id is
// in stream_ids.h. Order = the order of `famcbench encode --help`.
#include "codec/ld/ld_coder.h"
#include "codec/pipeline/builtin_coders.h"
#include "codec/pipeline/famc_coder.h"
#include "codec/residual/dct_coder.h"
#include "codec/residual/lift_coder.h"
#include "codec/residual/lift_opt_coder.h"
#include "codec/residual/pca_coder.h"

namespace famc {

std::vector<CoderFactory> FamcCoderFactories() {
  return {
      [] { return MakeFamcCoder<DctCoderSpec>(CoderId::kDct); },
      [] { return MakeFamcCoder<LiftCoderSpec>(CoderId::kLift); },
      [] { return MakeFamcCoder<PcaCoderSpec>(CoderId::kPca); },
      [] { return MakeFamcCoder<LiftOptCoderSpec>(CoderId::kLiftOpt); },
      [] { return MakeFamcCoder<LdCoderSpec>(CoderId::kLd); },
  };
}

}  // namespace famc
