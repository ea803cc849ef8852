// Test helper of the analysis tests (compare, check, results runs): the
// hand-made results fixture testdata/results_small.json (made by
// testdata/make_fixtures.py from formulas, not by the runner) and doctored
// copies of it parsed as a table.
#pragma once

#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/runner/rd_table.h"

namespace famc::test {

inline const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

// The fixture as JSON, to doctor.
inline nlohmann::json FixtureJson() {
  std::ifstream f(kFixture);
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

// `j` parsed as a results file named `name` (REQUIREd to parse).
inline ResultsTable Table(const nlohmann::json& j, const std::string& name) {
  auto t = ParseResults(j.dump(), name);
  INFO(t.status().ToString());
  REQUIRE(t.ok());
  return *t;
}

}  // namespace famc::test
