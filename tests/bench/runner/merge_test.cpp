// famcbench merge (bench/runner/merge.h) and the failed points of its
// inputs: a point that failed in one shard and ran in another is a point; one
// that failed everywhere stays failed, once, with its message.
#include "bench/runner/merge.h"

#include <string>

#include <catch2/catch.hpp>

#include "tests/bench/cli/scratch_dir.h"
#include "tests/bench/runner/results_test_util.h"

namespace famc {
namespace {

using famc::testing::MakePoint;

// A results file of config "m" (cow100, lift over qCoord 4..7) with the
// points and failed points of lift at the given qCoords.
ResultsFile Shard(const std::vector<int>& points, const std::vector<std::pair<int, std::string>>& failed) {
  ResultsFile r;
  r.provenance.git_commit = std::string(40, 'a');
  r.provenance.config_sha256 = std::string(64, 'b');
  r.provenance.date = "2026-12-13T18:00:00Z";
  r.config = FiguresJson::parse(R"({"name": "m", "sequences": [{"name": "cow100", "data": "cow"}],
    "coders": [{"coder": "lift", "ladder": {"qCoord": [4, 5, 6, 7]}}]})");
  SequenceResult s;
  s.name = "cow100";
  s.data = "cow";
  s.input_sha256 = std::string(64, 'c');
  s.facts.num_vertices = 2904;
  s.facts.num_frames = 100;
  r.sequences.push_back(s);
  for (int q : points) r.points.push_back(MakePoint("cow100", "lift", q));
  for (const auto& [q, message] : failed) {
    const PointResult like = MakePoint("cow100", "lift", q);
    r.failed.push_back({like.sequence, like.label, like.coder, like.descriptor, like.swept, message});
  }
  return r;
}

TEST_CASE("merge: failed points stay failed only where no input has them as points", "[runner]") {
  test::ScratchDir dir("famc_merge");
  // Shard 1 ran 4 and failed 5 and 7; shard 2 ran 5 and failed 6 and 7.
  REQUIRE(WriteResultsFile(dir.Path("s1.json"), Shard({4}, {{5, "lift: boom"}, {7, "lift: seven, first"}})).ok());
  REQUIRE(WriteResultsFile(dir.Path("s2.json"), Shard({5}, {{6, "lift: six"}, {7, "lift: seven, second"}})).ok());
  MergeOptions m;
  m.inputs = {dir.Path("s1.json"), dir.Path("s2.json")};
  m.output_path = dir.Path("merged.json");
  auto merged = MergeResultsFiles(m);
  INFO(merged.status().ToString());
  REQUIRE(merged.ok());
  auto back = ReadResultsFile(m.output_path);
  REQUIRE(back.ok());
  REQUIRE(back->points.size() == 2);
  CHECK(back->points[0].descriptor == "lift:qCoord=4,qAT=12");
  CHECK(back->points[1].descriptor == "lift:qCoord=5,qAT=12");
  // 5 ran in shard 2: not failed; 7 failed in both: once, the first file's.
  REQUIRE(back->failed.size() == 2);
  CHECK(back->failed[0].descriptor == "lift:qCoord=6,qAT=12");
  CHECK(back->failed[0].message == "lift: six");
  CHECK(back->failed[1].descriptor == "lift:qCoord=7,qAT=12");
  CHECK(back->failed[1].message == "lift: seven, first");
  REQUIRE(back->failed[1].swept.has_value());
  CHECK(back->failed[1].swept->integer == 7);
}

}  // namespace
}  // namespace famc
