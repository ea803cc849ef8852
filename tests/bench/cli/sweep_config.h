// Test helper of the sweep CLI tests: small sweep configs over slices of the
// Faerie MD2 model (scripts/fetch-data.sh faerie), each point a fraction of a
// second.
#pragma once

#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "famc_test_paths.h"

namespace famc::test {

inline const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";

// A config over Faerie frames [0, end): none plus lift with `ladder` (JSON
// list of qCoord values), 1 + ladder size points.
inline std::string FaerieConfig(const std::string& ladder, int end = 24) {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(std::filesystem::exists(kFaerie));
  return R"({"name": "cli", "threads": 1,
    "sequences": [{"name": "faerie", "path": ")" +
         kFaerie + R"(", "frames": [0, )" + std::to_string(end) + R"(]}],
    "coders": [{"coder": "none"}, {"coder": "lift", "params": {"clusters": 4}, "ladder": {"qCoord": )" +
         ladder + "}}]}";
}

}  // namespace famc::test
