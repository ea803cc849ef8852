// famcbench convert IN OUT: change the file format of an animation.
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/mesh/refine.h"

namespace famc::cli {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  InputFlags input_flags;
  WriteOptions write_options;
  int subdivide = 0;
  int stretch = 1;
};

Status RunConvert(const ConvertArgs& args) {
  ASSIGN_OR_RETURN(const AnimationFormat out_format, FormatFromPath(args.output));
  if (out_format == AnimationFormat::kFamc)
    return InvalidArgumentError(args.output + ": use `famcbench encode --coder none` to write a .famc stream");
  if (out_format == AnimationFormat::kMd2) return InvalidArgumentError(args.output + ": MD2 is read-only");
  RETURN_IF_ERROR(CheckAnimationOutput(args.output));
  ASSIGN_OR_RETURN(Animation animation, LoadAnimation(args.input, args.input_flags));
  auto refined = RefineAnimation(std::move(animation), args.subdivide, args.stretch);
  if (!refined.ok()) return refined.status().WithPrefix(args.input);
  return WriteAnimation(*refined, args.output, args.write_options);
}

}  // namespace

CommandRunner AddConvertCommand(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd =
      app.add_subcommand("convert", "Convert an animation between formats (positions are written as float32)");
  cmd->add_option(
         "IN", args->input,
         "input animation (.pc2, .mdd, .md2, OBJ or PLY folder/pattern/file, .gltf, .glb, a scene format assimp "
         "reads: .fbx, .dae, .x, ..., or .famc: decoded)")
      ->required();
  cmd->add_option("OUT", args->output,
                  "output: .pc2, .mdd, .glb (a morph-target animation at the input's fps), or an OBJ / PLY printf "
                  "pattern such as out/f_%04d.obj (written atomically; a symlink is written through)")
      ->required();
  AddInputFlags(cmd, &args->input_flags);
  AddWriteFlags(cmd, &args->write_options);
  cmd->add_flag("--ply-ascii", args->write_options.ply_ascii,
                "PLY output: ASCII with exact doubles (default: off, binary little-endian float32)");
  cmd->add_option("--subdivide", args->subdivide,
                  "split every triangle into four at its edge midpoints this many times, for scaling measurements "
                  "(about 4x the vertices per level; a midpoint moves as the mean of its edge's ends; "
                  "codec/mesh/refine.h), count in [0, 6] (default: 0)")
      ->check(CLI::Range(0, kMaxSubdivideLevels));
  cmd->add_option("--stretch", args->stretch,
                  "after --subdivide: (F - 1) x this + 1 frames, linearly interpolated between the input's "
                  "(each kept exactly), factor in [1, 64] (default: 1)")
      ->check(CLI::Range(1, kMaxStretchFactor));
  AddDecodeLimitFlag(cmd, &args->input_flags.limits);
  return [args] { return RunCommand([&] { return RunConvert(*args); }); };
}

}  // namespace famc::cli
