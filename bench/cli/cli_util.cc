#include "bench/cli/cli_util.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numeric>

#include "bench/cli/commands.h"
#include "bench/runner/json_text.h"
#include "bench/runner/provenance.h"
#include "codec/core/file_io.h"
#include "codec/core/memory.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/stream_ids.h"

namespace famc::cli {
namespace {

std::vector<std::string> LongOptionNames(const CLI::App& cmd) {
  std::vector<std::string> names;
  for (const CLI::Option* option : cmd.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  return names;
}

// "unknown <what> '<word>'" with the nearest valid name, or all of them.
std::string UnknownName(const std::string& what, const std::string& word, const std::vector<std::string>& valid) {
  std::string text = "unknown " + what + " '" + word + "'";
  if (const std::string near = ClosestName(word, valid); !near.empty()) return text + "; did you mean '" + near + "'?";
  text += " (valid: ";
  for (size_t i = 0; i < valid.size(); ++i) text += (i > 0 ? ", " : "") + valid[i];
  return text + ")";
}

}  // namespace

void AddInputFlags(CLI::App* cmd, InputFlags* flags, bool with_fps) {
  if (with_fps)
    cmd->add_option("--fps", flags->asset.fps,
                    "scene assets (.gltf, .glb, .fbx, ...): sampling rate, Hz (default: the animation's key spacing "
                    "when it lies in [1, 240] Hz, else 25); other formats: the frame rate recorded for kbps");
  cmd->add_option("--animation", flags->asset.animation,
                  "scene assets: the animation to evaluate, by name or 0-based index (default: the first; an "
                  "unknown one is an error listing them)");
  cmd->add_option("--time", flags->time,
                  "scene assets: time range START:END in seconds, either side may be empty (default: the "
                  "animation's first to last key)");
  cmd->add_flag("--weld,!--no-weld", flags->asset.weld,
                "scene assets: weld vertices split for normals / UVs back by bind-pose position when their "
                "trajectories agree (default: on; docs/asset_formats.md)");
  cmd->add_option("--mesh", flags->mesh,
                  "OBJ file whose faces give the triangles of a .pc2/.mdd input (default: none; "
                  "its vertex count must equal the cache's)");
  cmd->add_flag("--mdd-skip-rest-block", flags->mdd_skip_rest_block,
                "accept an .mdd input that has the extra rest-pose block of old Blender "
                "exporters, dropping that block (default: off, such a file is an error)");
}

void AddWriteFlags(CLI::App* cmd, WriteOptions* options) {
  cmd->add_flag("--remove-stale", options->remove_stale,
                "OBJ pattern output: remove the older frame files the pattern matches beyond the frames written "
                "(with the write, atomically); default: off, such files are an error naming them, since a reader "
                "of the pattern or the folder would take them for frames of the new sequence");
}

void AddDecodeLimitFlag(CLI::App* cmd, DecodeLimits* limits) {
  cmd->add_option("--max-vertex-frames", limits->max_vertex_frames,
                  "decoding a .famc or evaluating a scene asset (.gltf, .glb, .fbx, ...): the most vertex "
                  "positions (V x F) (and, for a .famc, triangles) its header or animation may declare; a larger "
                  "one is refused before anything is allocated (default " +
                      std::to_string(DecodeLimits::kDefaultMaxVertexFrames) +
                      " = 2^25, about 800 MB decoded; "
                      "range [1, " +
                      std::to_string(kMaxStreamVertexFrames) + "])")
      ->check(CLI::Range(int64_t{1}, kMaxStreamVertexFrames));
}

Status ParseTimeRange(const std::string& text, AssetOptions* options) {
  if (text.empty()) return Status::Ok();
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return InvalidArgumentError("--time " + text + ": must be START:END in seconds");
  auto parse = [&](const std::string& part, std::optional<double>* out) -> Status {
    if (part.empty()) return Status::Ok();
    double v = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), v);
    if (r.ec != std::errc() || r.ptr != part.data() + part.size() || !std::isfinite(v))
      return InvalidArgumentError("--time " + text + ": '" + part + "' is not a number of seconds");
    *out = v;
    return Status::Ok();
  };
  RETURN_IF_ERROR(parse(text.substr(0, colon), &options->time_start));
  RETURN_IF_ERROR(parse(text.substr(colon + 1), &options->time_end));
  return options->Validate().WithPrefix("--time");
}

std::string DataDirOr(const std::string& given, const std::string& fallback) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("FAMC_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return fallback;
}

StatusOr<Animation> LoadAnimation(const std::string& path, const InputFlags& flags, AssetInfo* asset_info) {
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(path));
  if (format == AnimationFormat::kFamc) {
    if (!flags.mesh.empty())
      return InvalidArgumentError(path + ": --mesh does not apply to a .famc stream (it carries its triangles)");
    ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
    DecodeInputs inputs;
    inputs.limits = flags.limits;
    return Decode(bytes, path, CoderRegistry::Builtin(), inputs);
  }
  ReadOptions options;
  options.mesh_path = flags.mesh;
  options.mdd_skip_rest_block = flags.mdd_skip_rest_block;
  options.asset = flags.asset;
  // One limit for what a small file may expand to: a stream's header or a
  // scene asset's evaluation.
  options.asset.max_vertex_frames = flags.limits.max_vertex_frames;
  RETURN_IF_ERROR(ParseTimeRange(flags.time, &options.asset));
  StatusOr<Animation> animation = ReadAnimation(path, options, asset_info);
  // A reader's temporaries below the mmap threshold (main.cc holds it at 32
  // MiB) came from the heap: a .glb with one morph target per frame holds V
  // x 12 bytes per frame, 1.75 GB at 727k vertices x 200 frames, which
  // stayed resident through the whole encode before (docs/scaling.md).
  ReturnFreedHeap();
  return animation;
}

std::string FormatName(const std::string& path) {
  auto format = FormatFromPath(path);
  return format.ok() ? AnimationFormatName(*format) : "unknown";
}

void PrintFigures(const FiguresJson& figures, bool as_json) {
  if (as_json)
    std::cout << JsonText(figures, 2) << "\n";
  else
    std::cout << FiguresText(figures);
}

std::string CoderHelp() {
  std::string text;
  const CoderRegistry& registry = CoderRegistry::Builtin();
  for (const std::string& name : registry.Names()) {
    const std::unique_ptr<Coder> coder = registry.Create(name).value();
    text += "\n    " + name + ": " + coder->summary();
    const auto params = coder->Params();
    if (params.empty()) text += " (no parameters)";
    for (const ParamInfo& p : params) {
      text += "\n      " + p.key + " (default " + FormatParamValue(p, p.default_value) + ", allowed " +
              p.AllowedText() + "): " + p.help;
    }
  }
  return text;
}

int RunCommand(const std::function<Status()>& body) {
  const Status s = body();
  return s.ok() ? 0 : ReportError(s);
}

void AddVerbosityFlags(CLI::App* cmd, Verbosity* verbosity, const std::string& detail) {
  CLI::Option* quiet = cmd->add_flag_callback(
      "-q,--quiet", [verbosity] { *verbosity = Verbosity::kQuiet; },
      "print nothing on stderr but errors: no progress, no summary (default: off)");
  CLI::Option* verbose = cmd->add_flag_callback(
      "-v,--verbose", [verbosity] { *verbosity = Verbosity::kVerbose; },
      "print more on stderr: the settings used and " + detail + " (default: off)");
  quiet->excludes(verbose);
}

std::ostream& Notes(Verbosity verbosity, Verbosity level) {
  // A stream without a buffer is in the bad state and drops every write.
  static std::ostream discard(nullptr);
  return verbosity >= level ? std::cerr : discard;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time.
  std::vector<size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), size_t{0});
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string ClosestName(const std::string& word, const std::vector<std::string>& candidates) {
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  std::string best;
  size_t best_distance = limit + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

std::string UnknownNameMessage(const CLI::App& app, int argc, const char* const* argv) {
  // The top level has flags only, so its first word that is not an option
  // is the command; after it, words are the command's positionals.
  const CLI::App* cmd = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;  // positionals only from here on
    if (arg.rfind("--", 0) == 0) {
      const std::string name = arg.substr(0, arg.find('='));
      const std::vector<std::string> valid = LongOptionNames(*cmd);
      if (std::find(valid.begin(), valid.end(), name) == valid.end())
        return (cmd == &app ? "" : cmd->get_name() + ": ") + UnknownName("option", name, valid);
    } else if (cmd == &app && !arg.empty() && arg[0] != '-') {
      std::vector<std::string> names;
      for (const CLI::App* sub : app.get_subcommands({})) {
        if (sub->get_name() == arg) cmd = sub;
        names.push_back(sub->get_name());
      }
      if (cmd == &app) return UnknownName("command", arg, names);
    }
  }
  return "";
}

std::string UsageFailureMessage(const CLI::App* app, const CLI::Error& error) {
  std::string help = "famcbench --help";
  for (const CLI::App* sub : app->get_subcommands()) help = "famcbench " + sub->get_name() + " --help";
  return "famcbench: error: " + std::string(error.what()) + "\nRun '" + help + "' for more information.\n";
}

std::string VersionText() {
  // The commit comes from the same run-time git query as a results file's
  // provenance, so --version and the results of this binary agree.
  const Provenance p = CurrentProvenance();
  std::string commit = p.git_commit;
  if (p.git_commit == "unknown")
    commit += " (the source tree this binary was built from is not a git checkout, or git is missing)";
  else if (p.git_dirty)
    commit += " (with uncommitted changes)";
  return std::string("famcbench ") + FAMC_VERSION + "\ngit commit: " + commit +
         "\nstream format version: " + std::to_string(kFormatVersion) + "\ncompiler: " + p.compiler + ", " +
         p.build_type + " build";
}

}  // namespace famc::cli
