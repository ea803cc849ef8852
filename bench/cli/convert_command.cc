// famcbench convert IN OUT: change the file format of an animation.
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"

namespace famc::cli {
namespace {

struct ConvertArgs {
  std::string input;
  std::string output;
  InputFlags input_flags;
  WriteOptions write_options;
};

Status RunConvert(const ConvertArgs& args) {
  ASSIGN_OR_RETURN(const AnimationFormat out_format, FormatFromPath(args.output));
  if (out_format == AnimationFormat::kFamc)
    return InvalidArgumentError(args.output + ": use `famcbench encode --coder none` to write a .famc stream");
  if (out_format == AnimationFormat::kMd2) return InvalidArgumentError(args.output + ": MD2 is read-only");
  RETURN_IF_ERROR(CheckAnimationOutput(args.output));
  ASSIGN_OR_RETURN(const Animation animation, LoadAnimation(args.input, args.input_flags));
  return WriteAnimation(animation, args.output, args.write_options);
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
  AddDecodeLimitFlag(cmd, &args->input_flags.limits);
  return [args] { return RunCommand([&] { return RunConvert(*args); }); };
}

}  // namespace famc::cli
