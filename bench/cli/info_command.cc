// famcbench info FILE: facts about an animation, or the header, chunk sizes
// and rate figures of a .famc stream.
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {
namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  InputFlags input;
};

Status RunInfo(const InfoArgs& args) {
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(args.path));
  FiguresJson out;
  if (format == AnimationFormat::kFamc) {
    if (!args.input.mesh.empty()) return InvalidArgumentError(args.path + ": --mesh does not apply to a .famc stream");
    ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(args.path));
    ASSIGN_OR_RETURN(const StreamInfo info, InspectStream(bytes, args.path));
    RateOptions rate_options;
    rate_options.fps = info.header.fps;
    // The header's fps is the file's claim: a bad one names the file.
    auto rate = ComputeRate(info.stream_bytes, info.header.num_vertices, info.header.num_frames, rate_options);
    if (!rate.ok()) return rate.status().WithPrefix(args.path);
    out["file"] = args.path;
    out["stream"] = ToJson(info);
    out["rate"] = ToJson(*rate);
  } else {
    ASSIGN_OR_RETURN(const Animation animation, LoadAnimation(args.path, args.input));
    out["animation"] = ToJson(DescribeAnimation(animation, AnimationFormatName(format)));
  }
  PrintFigures(out, args.json);
  return Status::Ok();
}

}  // namespace

CommandRunner AddInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd =
      app.add_subcommand("info",
                         "Describe an animation (format, V, F, triangles, bounding boxes of frame 0 and of all "
                         "frames, frame 0's diagonal) or a .famc stream (header, coder descriptor, bytes per "
                         "chunk and per category, rate figures with and without frame 0)");
  cmd->add_option("FILE", args->path, "animation (.pc2, .mdd, .md2, OBJ folder/pattern/file) or .famc stream")
      ->required();
  cmd->add_flag("--json", args->json, "print JSON instead of key: value lines (default: off)");
  AddInputFlags(cmd, &args->input);
  return [args] { return RunCommand([&] { return RunInfo(*args); }); };
}

}  // namespace famc::cli
