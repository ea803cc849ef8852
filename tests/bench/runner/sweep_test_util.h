// Test helper of the sweep tests: run a sweep and read its results, each
// required to succeed (the message shown when not).
#pragma once

#include <string>

#include <catch2/catch.hpp>

#include "bench/runner/results.h"
#include "bench/runner/sweep.h"

namespace famc::testing {

inline SweepOptions SweepOptionsFor(const std::string& config, const std::string& output) {
  SweepOptions o;
  o.config_path = config;
  o.output_path = output;
  return o;
}

inline SweepSummary MustRunSweep(const SweepOptions& o) {
  auto s = RunSweep(o);
  INFO(s.status().ToString());
  REQUIRE(s.ok());
  return *s;
}

inline ResultsFile MustReadResults(const std::string& path) {
  auto r = ReadResultsFile(path);
  INFO(r.status().ToString());
  REQUIRE(r.ok());
  return *r;
}

}  // namespace famc::testing
