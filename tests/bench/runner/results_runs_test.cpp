// Results files side by side (bench/runner/results_runs.h): the NAME=PATH
// words and reading several runs as one table, on the hand-made fixture
// testdata/results_small.json and doctored copies of it.
#include "bench/runner/results_runs.h"

#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/results_fixture.h"

namespace famc {
namespace {

using test::FixtureJson;
using test::kFixture;

std::vector<ResultsInput> Inputs(const std::vector<std::string>& words) {
  auto in = ParseResultsInputs(words);
  INFO(in.status().ToString());
  REQUIRE(in.ok());
  return *in;
}

std::string Refusal(const std::vector<std::string>& words) {
  auto in = ParseResultsInputs(words);
  REQUIRE_FALSE(in.ok());
  CHECK(in.status().code() == StatusCode::kInvalidArgument);
  return in.status().message();
}

TEST_CASE("results_runs: NAME=PATH and plain paths named by their stem", "[runner]") {
  const auto in = Inputs({"before=results/reference/ci.json", "out/new.json", "./x=y.json", "d/a=b.json", "n_2.x-y=z"});
  REQUIRE(in.size() == 5);
  CHECK((in[0].name == "before" && in[0].path == "results/reference/ci.json" && in[0].named));
  CHECK((in[1].name == "new" && in[1].path == "out/new.json" && !in[1].named));
  // A '/' before the '=' makes the whole word a path.
  CHECK((in[2].name == "x=y" && in[2].path == "./x=y.json" && !in[2].named));
  CHECK((in[3].name == "a=b" && in[3].path == "d/a=b.json"));
  CHECK((in[4].name == "n_2.x-y" && in[4].path == "z"));
  // One file under two names: a file against itself.
  const auto twice = Inputs({"a=r.json", "b=r.json"});
  CHECK((twice[0].path == twice[1].path && twice[0].name != twice[1].name));
}

TEST_CASE("results_runs: a word without a name or a file, bad names and collisions are refused", "[runner]") {
  CHECK_THAT(Refusal({"=r.json"}), Catch::Contains("\"=r.json\": '=' without a name"));
  CHECK_THAT(Refusal({"a=r.json", "b="}), Catch::Contains("\"b=\": no file after \"b=\""));
  CHECK_THAT(Refusal({"a b=r.json"}), Catch::Contains("name \"a b\" may hold only letters"));
  CHECK_THAT(Refusal({"x=a.json", "x=b.json"}),
             Catch::Contains("\"a.json\" and \"b.json\" have the same name \"x\"") && !Catch::Contains("file stem"));
  // Two plain paths with one stem: the message says where the name came from.
  CHECK_THAT(
      Refusal({"old/ci.json", "new/ci.json"}),
      Catch::Contains("same name \"ci\" (a plain path is named by its file stem)") && Catch::Contains("NAME=PATH"));
  CHECK_THAT(Refusal({"ci=a.json", "b/ci.json"}), Catch::Contains("same name \"ci\""));
  CHECK_THAT(Refusal({}), Catch::Contains("no results file"));
}

TEST_CASE("results_runs: one file is read as it is", "[runner]") {
  const auto runs = ReadResultsRuns(Inputs({"mine=" + kFixture}));
  REQUIRE(runs.ok());
  const auto plain = ReadResults(kFixture);
  REQUIRE(plain.ok());
  CHECK(runs->table.labels == plain->labels);
  CHECK(runs->table.source == plain->source);
  CHECK(runs->table.anchor == plain->anchor);
  CHECK(runs->table.points.size() == plain->points.size());
  CHECK(runs->CurveLabel(0, "lift") == "lift");
  REQUIRE(runs->runs.size() == 1);
  CHECK(runs->runs[0].input.name == "mine");
}

TEST_CASE("results_runs: several files are runs whose curves are NAME/label", "[runner]") {
  const test::ScratchDir scratch("famc_results_runs");
  nlohmann::json other = FixtureJson();
  other["points"].erase(other["points"].begin());  // still unique identities
  other["sequences"][1]["input_sha256"] = std::string(64, 'f');
  const std::string changed = scratch.Write("changed.json", other.dump());
  const auto runs = ReadResultsRuns(Inputs({"before=" + kFixture, "after=" + changed}));
  INFO(runs.status().ToString());
  REQUIRE(runs.ok());
  const ResultsTable& t = runs->table;
  CHECK(t.labels == std::vector<std::string>{"before/lift", "before/dct", "before/pca", "before/none", "after/lift",
                                             "after/dct", "after/pca", "after/none"});
  CHECK(t.sequences == std::vector<std::string>{"cow100", "chicken40"});
  CHECK(t.points.size() == 32 + 31);
  CHECK_FALSE(t.anchor.has_value());
  CHECK(t.source == "before=" + kFixture + ", after=" + changed);
  // One identity in two runs: two points of two curves.
  CHECK(t.CurvePoints("cow100", "before/lift").size() == 5);
  CHECK(t.CurvePoints("cow100", "after/lift").size() == 4);
  CHECK(t.CurvePoints("cow100", "lift").empty());
  CHECK(t.CurvePoints("cow100", "after/lift")[0]->source == "after=" + changed + ": points[0]");
  CHECK(runs->CurveLabel(1, "dct") == "after/dct");
  CHECK(runs->Find("after") == 1);
  CHECK(runs->Find("nosuch") == 2);
  CHECK(runs->runs[1].labels == std::vector<std::string>{"lift", "dct", "pca", "none"});
  // Different input data is said, not refused.
  REQUIRE(runs->notes.size() == 1);
  CHECK_THAT(runs->notes[0], Catch::Contains("\"chicken40\": input_sha256 differs between before and after"));
}

TEST_CASE("results_runs: a missing file or one that is not a results file is refused naming it", "[runner]") {
  const test::ScratchDir scratch("famc_results_runs");
  const std::string missing = scratch.Write("present.json", "{}") + ".gone";
  auto r = ReadResultsRuns(Inputs({"a=" + kFixture, "b=" + missing}));
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == StatusCode::kIoError);
  CHECK_THAT(r.status().message(), Catch::Contains(missing));
  const std::string config = scratch.Write("config.json", R"({"name": "ci", "sequences": [], "coders": []})");
  r = ReadResultsRuns(Inputs({"a=" + kFixture, "b=" + config}));
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == StatusCode::kInvalidArgument);
  CHECK_THAT(r.status().message(), Catch::Contains(config + ": schema: missing"));
}

}  // namespace
}  // namespace famc
