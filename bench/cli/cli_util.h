// Helpers shared by the famcbench subcommands: the input flags every reading
// command has, loading any input (a .famc is decoded), printing figures, the
// --quiet/--verbose levels of the long commands, and the "did you mean"
// suggestions of the top-level parser.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/runner/figures_json.h"
#include "codec/core/status.h"
#include "codec/io/animation_io.h"
#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"

namespace famc::cli {

// Flags of every command that reads an animation.
struct InputFlags {
  std::string mesh;                  // companion OBJ with the triangles of a PC2/MDD input
  bool mdd_skip_rest_block = false;  // accept an MDD with the old extra rest-pose block
  DecodeLimits limits;               // a .famc input's decoded-size limit (AddDecodeLimitFlag)
  AssetOptions asset;                // scene assets: --fps, --animation, --weld / --no-weld
  std::string time;                  // --time START:END in seconds (either side may be empty)
};

// Adds --mesh, --mdd-skip-rest-block and the scene-asset flags (--fps unless
// `with_fps` is false, for a command with an --fps of its own that sets
// flags->asset.fps itself; --animation, --time, --weld / --no-weld) to `cmd`,
// bound to `flags` (which must outlive the parse).
void AddInputFlags(CLI::App* cmd, InputFlags* flags, bool with_fps = true);

// Parses "START:END" (seconds; an empty side keeps the animation's own end)
// into options->time_start / time_end. Errors name --time.
Status ParseTimeRange(const std::string& text, AssetOptions* options);

// Adds --remove-stale (WriteOptions::remove_stale) to a command that writes
// an animation; `options` must outlive the parse.
void AddWriteFlags(CLI::App* cmd, WriteOptions* options);

// Adds --max-vertex-frames (DecodeLimits::max_vertex_frames) to a command
// that decodes a .famc file, bound to `limits` (which must outlive the parse).
void AddDecodeLimitFlag(CLI::App* cmd, DecodeLimits* limits);

// Reads `path` with ReadAnimation, or, for a .famc stream, decodes it within
// flags.limits (then --mesh is refused: a stream carries its own triangles).
// Errors name the file. `asset_info` as in ReadAnimation.
// The folder of the "data" sequence names: `given` (--data-dir) when not
// empty, else $FAMC_DATA_DIR when set and not empty, else `fallback`.
std::string DataDirOr(const std::string& given, const std::string& fallback);

StatusOr<Animation> LoadAnimation(const std::string& path, const InputFlags& flags, AssetInfo* asset_info = nullptr);

// The format name of `path` ("obj", "pc2", ...) for the figures.
std::string FormatName(const std::string& path);

// Prints `figures` to stdout: pretty JSON, or FiguresText lines.
void PrintFigures(const FiguresJson& figures, bool as_json);

// Help text listing every registered coder with its parameters (key, unit,
// default, range, help), for --coder / --set.
std::string CoderHelp();

// Runs `body`; returns 0 on OK, else ReportError's exit status.
int RunCommand(const std::function<Status()>& body);

// How much a long command (sweep, merge) writes to stderr besides errors.
// Its real output (stdout, the files it writes) is the same at every level.
enum class Verbosity {
  kQuiet,    // -q/--quiet: errors only
  kNormal,   // progress and a closing summary line (the default)
  kVerbose,  // -v/--verbose: also the settings used and per-item detail
};

// Adds -q,--quiet and -v,--verbose (exclusive) to `cmd`, bound to
// `verbosity` (which must outlive the parse); `detail` completes the
// --verbose help with what that command adds, e.g. "each point's stage timings".
void AddVerbosityFlags(CLI::App* cmd, Verbosity* verbosity, const std::string& detail);

// std::cerr when `verbosity` is at least `level`, else a stream that drops
// everything written to it.
std::ostream& Notes(Verbosity verbosity, Verbosity level = Verbosity::kNormal);

// Levenshtein distance (insertions, deletions, substitutions; cost 1 each).
size_t EditDistance(const std::string& a, const std::string& b);

// The candidate nearest to `word` by EditDistance (the first on ties), or ""
// when none is within max(2, word.size() / 3) edits (a guess that far off
// would mislead more than help).
std::string ClosestName(const std::string& word, const std::vector<std::string>& candidates);

// After a failed parse of argv by `app` (the top-level parser): "unknown
// command 'sweeep'; did you mean 'sweep'?" when the first word that is not an
// option names no subcommand, "sweep: unknown option '--jbos'; did you mean
// '--jobs'?" for a long option that the chosen command (or the top level)
// lacks, and without a near name the list of valid ones; "" when neither is
// the cause (the parser's own message then says what is wrong).
std::string UnknownNameMessage(const CLI::App& app, int argc, const char* const* argv);

// CLI11's failure message for a usage error, prefixed "famcbench: error: "
// like every other error, pointing at the chosen command's --help.
std::string UsageFailureMessage(const CLI::App* app, const CLI::Error& error);

// What `famcbench --version` prints: famcbench's version (CMake project
// version), the git commit of its source tree (read at run time, as in the
// results' provenance), the stream format version and the compiler.
std::string VersionText();

}  // namespace famc::cli
