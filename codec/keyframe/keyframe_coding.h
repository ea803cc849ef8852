// Internal to codec/keyframe: the residual coding loop both sides run.
#pragma once

#include <array>

#include "codec/entropy/binarization.h"

namespace famc::keyframe_internal {

// Contexts: 3 predictor kinds x 3 axes.
struct ResidualContexts {
  std::array<ValueContexts, 9> values{};
  ValueContexts& at(int kind, int axis) { return values[static_cast<size_t>(3 * kind + axis)]; }
};

inline UegConfig ResidualConfig(int k) {
  UegConfig c;
  c.k = static_cast<uint32_t>(k);
  c.cutoff = 8;
  c.prefix_contexts = 8;
  return c;
}

}  // namespace famc::keyframe_internal
