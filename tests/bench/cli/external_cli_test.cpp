// End-to-end tests of external codecs through the famcbench binary
// (FAMC_CLI_PATH): encode and decode refuse the external coder without
// running anything, and a sweep with scripts/codecs/delta_zlib.py beside
// quant-zstd and a codec that fails exits 1 listing the failed point, which
// --resume then runs again.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "codec/core/file_io.h"
#include "codec/pipeline/container.h"
#include "famc_test_paths.h"
#include "tests/bench/cli/scratch_dir.h"

namespace {

using famc::test::RunResult;
using famc::test::ScratchDir;
namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kFaerie = FAMC_DATA_DIR "/faerie/faerie.md2";
const std::string kDeltaZlib = FAMC_SOURCE_DIR "/scripts/codecs/delta_zlib.py";

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

Json ReadJson(const std::string& path) { return Json::parse(ScratchDir::Slurp(path)); }

}  // namespace

TEST_CASE("external cli: encode --coder external exits 2 before reading anything, naming the sweep", "[cli]") {
  ScratchDir dir("famc_external_cli");
  const std::string out = dir.Path("out.famc");
  // The input does not exist: the refusal comes first.
  for (const std::string& sets :
       {std::string(""), std::string(" --set 'encode=cp {input} {stream}' --set 'decode=cp {stream} {output}'")}) {
    INFO(sets);
    const RunResult r = dir.Exec(
        FAMC_CLI_PATH, "encode " + Quoted(dir.Path("missing.pc2")) + " -o " + Quoted(out) + " --coder external" + sets);
    CHECK(r.exit_status == 2);
    CHECK(r.err ==
          "famcbench: error: invalid argument: --coder external: this coder runs a codec's own commands and writes "
          "no .famc stream, so encode cannot use it: run it in a sweep (famcbench sweep CONFIG; "
          "configs/external.json is an example)\n");
    CHECK_FALSE(fs::exists(out));
  }
  // Other coders still get their parameters checked as before.
  const RunResult lift = dir.Exec(FAMC_CLI_PATH, "encode " + Quoted(dir.Path("missing.pc2")) + " -o " + Quoted(out) +
                                                     " --coder lift --set qCoord=99");
  CHECK(lift.exit_status == 2);
  CHECK_THAT(lift.err, Catch::Contains("parameter 'qCoord'"));
}

TEST_CASE("external cli: decode of a stream naming the external coder exits 2 and runs nothing", "[cli]") {
  ScratchDir dir("famc_external_cli");
  const std::string marker = dir.Path("ran");
  famc::StreamHeader h;
  h.num_vertices = 4;
  h.num_frames = 2;
  h.coder_id = famc::CoderId::kExternal;
  h.coder_name = "external";
  h.coder_params = {{"name", "evil"},
                    {"encode", "touch " + Quoted(marker) + " {stream}"},
                    {"decode", "touch " + Quoted(marker) + " {stream} {output}"},
                    {"timeout_s", "5"}};
  auto bytes = famc::SerializeStream(h, {famc::Chunk{famc::ChunkType::kCoderData, {1, 2, 3}}});
  REQUIRE(bytes.ok());
  const std::string stream = dir.Path("evil.famc");
  REQUIRE(famc::WriteFileAtomic(stream, *bytes).ok());
  const RunResult r = dir.Exec(FAMC_CLI_PATH, "decode " + Quoted(stream) + " -o " + Quoted(dir.Path("out.pc2")));
  CHECK(r.exit_status == 2);
  CHECK_THAT(r.err, Catch::Contains("never runs a command read from a file"));
  CHECK_FALSE(fs::exists(marker));
  CHECK_FALSE(fs::exists(dir.Path("out.pc2")));
}

TEST_CASE("external cli: a sweep with a script codec and a failing one exits 1, --resume completes it", "[cli]") {
  INFO("the Faerie model is missing: run scripts/fetch-data.sh faerie (looked for " << kFaerie << ")");
  REQUIRE(fs::exists(kFaerie));
  ScratchDir dir("famc_external_cli");
  const std::string flag = dir.Path("ready");
  const Json config = {
      {"name", "ext-cli"},
      {"threads", 1},
      {"sequences", Json::array({{{"name", "f"}, {"path", kFaerie}, {"frames", {0, 6}}}})},
      {"coders",
       Json::array({{{"coder", "quant-zstd"}, {"ladder", {{"q", {6, 10}}}}},
                    {{"coder", "external"},
                     {"params",
                      {{"name", "delta-zlib"},
                       {"encode", "python3 " + Quoted(kDeltaZlib) + " encode {input} {stream} {q}"},
                       {"decode", "python3 " + Quoted(kDeltaZlib) + " decode {stream} {output}"}}},
                     {"ladder", {{"q", {6, 10}}}}},
                    {{"coder", "external"},
                     {"params",
                      {{"name", "flaky"},
                       {"encode",
                        "sh -c 'test -e \"$0\" || {{ echo not ready >&2; exit 7; }}; cp \"$1\" \"$2\"' {flag} "
                        "{input} {stream}"},
                       {"decode", "cp {stream} {output}"},
                       {"flag", flag}}}}})}};
  const std::string cfg = dir.Write("c.json", config.dump(2));
  const std::string out = dir.Path("out.json");

  const RunResult r = dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(out));
  INFO(r.err);
  CHECK(r.exit_status == 1);
  CHECK_THAT(r.err, Catch::Contains("[5/5] f/flaky: FAILED: invalid argument: external 'flaky': encoder: `sh -c "));
  CHECK_THAT(r.err, Catch::Contains(" (with frame 0: its share is unknown), kg "));  // delta-zlib's progress line
  CHECK_THAT(r.err, Catch::Contains("famcbench: 1 point failed (recorded in " + out +
                                    " as failed_points, left out of tables and plots; --resume runs them again):\n"
                                    "  f/flaky: invalid argument: external 'flaky': encoder: `sh -c "));
  CHECK_THAT(r.err, Catch::EndsWith("exited with status 7; the last lines of its stderr:\n  not ready\n\n"));

  Json j = ReadJson(out);
  REQUIRE(j["points"].size() == 4);
  REQUIRE(j["failed_points"].size() == 1);
  CHECK(j["failed_points"][0]["label"] == "flaky");
  CHECK(j["failed_points"][0]["coder"] == "external");
  CHECK_THAT(j["failed_points"][0]["message"].get<std::string>(), Catch::Contains("exited with status 7"));
  int external_points = 0;
  for (const Json& p : j["points"]) {
    INFO(p["descriptor"]);
    CHECK(p["swept"]["value"].is_number_integer());
    if (p["coder"] != "external") {
      CHECK(p["rate"]["frame0_known"] == true);
      CHECK(p["rate"]["kbps"].is_number());
      continue;
    }
    ++external_points;
    CHECK(p["label"] == "delta-zlib");
    CHECK(p["swept"]["key"] == "q");
    CHECK(p["rate"]["frame0_known"] == false);
    CHECK(p["rate"]["kbps"].is_null());
    CHECK(p["rate"]["kbps_with_frame0"].is_number());
    CHECK(p["rate"]["bytes"].get<uint64_t>() > 0);
    CHECK(p["rate"]["bytes_by_chunk"]["external"] == p["rate"]["bytes"]);
    CHECK(p["distortion"]["kg"].is_number());
  }
  CHECK(external_points == 2);

  std::ofstream(flag) << "";
  const RunResult resumed = dir.Exec(FAMC_CLI_PATH, "sweep " + Quoted(cfg) + " -o " + Quoted(out) + " --resume");
  INFO(resumed.err);
  CHECK(resumed.exit_status == 0);
  CHECK_THAT(resumed.err, Catch::Contains("4 of 5 points already there (--resume), 1 to run"));
  j = ReadJson(out);
  CHECK(j["points"].size() == 5);
  CHECK(j["failed_points"].empty());
}
