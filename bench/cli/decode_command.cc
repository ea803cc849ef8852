// famcbench decode IN.famc -o OUT
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {
namespace {

struct DecodeArgs {
  std::string input;
  std::string output;
  DecodeInputs inputs;  // --ld-layers, --ld-ip-only, --max-vertex-frames
  WriteOptions write_options;
};

Status RunDecode(const DecodeArgs& args) {
  ASSIGN_OR_RETURN(const AnimationFormat in_format, FormatFromPath(args.input));
  if (in_format != AnimationFormat::kFamc)
    return InvalidArgumentError(args.input + ": the input of decode must be a .famc stream");
  ASSIGN_OR_RETURN(const AnimationFormat out_format, FormatFromPath(args.output));
  if (out_format == AnimationFormat::kFamc || out_format == AnimationFormat::kMd2)
    return InvalidArgumentError(args.output + ": decode writes .pc2, .mdd or an OBJ pattern");
  RETURN_IF_ERROR(CheckAnimationOutput(args.output));
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(args.input));
  ASSIGN_OR_RETURN(const Animation animation, Decode(bytes, args.input, CoderRegistry::Builtin(), args.inputs));
  return WriteAnimation(animation, args.output, args.write_options);
}

}  // namespace

CommandRunner AddDecodeCommand(CLI::App& app) {
  auto args = std::make_shared<DecodeArgs>();
  CLI::App* cmd = app.add_subcommand("decode", "Decode a .famc stream from its bytes alone");
  cmd->add_option("IN", args->input, "input .famc stream")->required();
  cmd->add_option(
         "-o,--output", args->output,
         "output animation: .pc2, .mdd, or an OBJ printf pattern such as "
         "out/f_%04d.obj (frames numbered from 1; written atomically: after a failure every old file is intact; a "
         "symlink is written through)")
      ->required();
  cmd->add_option("--ld-layers", args->inputs.partial.ld_layers,
                  "ld streams: decode only the first N spatial layers (1 = the base layer); the "
                  "other vertices are placed at the mean of their ring")
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--ld-ip-only", args->inputs.partial.ld_ip_only,
                "ld streams: decode only the I/P frames; B frames are interpolated in time");
  AddWriteFlags(cmd, &args->write_options);
  AddDecodeLimitFlag(cmd, &args->inputs.limits);
  return [args] { return RunCommand([&] { return RunDecode(*args); }); };
}

}  // namespace famc::cli
