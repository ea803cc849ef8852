#include "bench/cli/cli_util.h"

#include <iostream>

#include "bench/cli/commands.h"
#include "bench/runner/json_text.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {

void AddInputFlags(CLI::App* cmd, InputFlags* flags) {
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
                  "decoding a .famc: the most vertex positions (V x F) and triangles its header may declare; "
                  "a larger stream is refused before anything is allocated (default " +
                      std::to_string(DecodeLimits::kDefaultMaxVertexFrames) +
                      " = 2^25, about 800 MB decoded; "
                      "range [1, " +
                      std::to_string(kMaxStreamVertexFrames) + "])")
      ->check(CLI::Range(int64_t{1}, kMaxStreamVertexFrames));
}

StatusOr<Animation> LoadAnimation(const std::string& path, const InputFlags& flags) {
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
  return ReadAnimation(path, options);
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

}  // namespace famc::cli
