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
#include "famc_test_paths.h"

namespace famc::test {

inline const std::string kFixture = FAMC_SOURCE_DIR "/tests/bench/runner/testdata/results_small.json";

// The fixture as JSON, to doctor.
inline nlohmann::json FixtureJson() {
  std::ifstream f(kFixture);
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

// Makes every point of `label` an external coder's whose encoder did not
// report its frame-0 bytes, as the runner writes it (codec/metrics/rate.h):
// coder "external", label `new_label`, rate.frame0_known false,
// bytes_frame0 0, every byte in the "external" chunk category, the figures
// without frame 0 null; bytes and the *_with_frame0 figures stay as they were.
inline void MakeFrame0Unknown(nlohmann::json& j, const std::string& label, const std::string& new_label) {
  for (auto& p : j["points"]) {
    if (p["label"] != label) continue;
    p["coder"] = "external";
    p["label"] = new_label;
    nlohmann::json& rate = p["rate"];
    rate["frame0_known"] = false;
    rate["bytes_frame0"] = 0;
    for (auto& [name, bytes] : rate["bytes_by_chunk"].items()) bytes = 0;
    rate["bytes_by_chunk"]["external"] = rate["bytes"];
    for (const char* figure : {"bpvf", "kbps", "kbps_1000"}) rate[figure] = nullptr;
  }
}

// A "failed_points" entry of the fixture's kind: `label`'s coder at qCoord `q`.
inline nlohmann::json FailedPointJson(const std::string& sequence, const std::string& label, int q,
                                      const std::string& message) {
  return {{"sequence", sequence},
          {"label", label},
          {"coder", label},
          {"descriptor", label + ":qCoord=" + std::to_string(q) + ",qAT=12"},
          {"swept", {{"key", "qCoord"}, {"value", q}}},
          {"message", message}};
}

// `j` parsed as a results file named `name` (REQUIREd to parse).
inline ResultsTable Table(const nlohmann::json& j, const std::string& name) {
  auto t = ParseResults(j.dump(), name);
  INFO(t.status().ToString());
  REQUIRE(t.ok());
  return *t;
}

}  // namespace famc::test
