// The built-in coders, by job (private to codec/pipeline): registry.cc
// registers them in this order: none, the FAMC coders, the baselines, external.
#pragma once

#include <vector>

#include "codec/pipeline/registry.h"

namespace famc {

std::vector<CoderFactory> NoneCoderFactories();      // baseline_coders.cc
std::vector<CoderFactory> FamcCoderFactories();      // famc_coders.cc
std::vector<CoderFactory> BaselineCoderFactories();  // baseline_coders.cc
std::vector<CoderFactory> ExternalCoderFactories();  // external_coder.cc

}  // namespace famc
