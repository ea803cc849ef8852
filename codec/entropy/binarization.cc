#include "codec/entropy/binarization.h"

#include <string>

namespace famc {

// The bounds keep every shift in the UEG-k coders below 64 bits and every
// context index inside ValueContexts::prefix.
Status UegConfig::Validate() const {
  if (k > kMaxUegOrder) {
    return InvalidArgumentError("UegConfig.k = " + std::to_string(k) + " outside 0.." + std::to_string(kMaxUegOrder));
  }
  if (cutoff > kMaxUegCutoff) {
    return InvalidArgumentError("UegConfig.cutoff = " + std::to_string(cutoff) + " outside 0.." +
                                std::to_string(kMaxUegCutoff));
  }
  if (rice_bits > kMaxRiceBits) {
    return InvalidArgumentError("UegConfig.rice_bits = " + std::to_string(rice_bits) + " outside 0.." +
                                std::to_string(kMaxRiceBits));
  }
  if (prefix_contexts < 1 || prefix_contexts > kMaxPrefixContexts) {
    return InvalidArgumentError("UegConfig.prefix_contexts = " + std::to_string(prefix_contexts) + " outside 1.." +
                                std::to_string(kMaxPrefixContexts));
  }
  return Status::Ok();
}

}  // namespace famc
