// famcbench metrics ORIGINAL DECODED: distortion figures (and rate figures
// when DECODED is a .famc stream).
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {
namespace {

struct MetricsArgs {
  std::string original;
  std::string decoded;
  bool json = false;
  bool no_surface = false;
  double surface_step = DistortionOptions{}.surface_step_fraction;
  InputFlags input_flags;
};

Status RunMetrics(const MetricsArgs& args) {
  DistortionOptions options;
  options.surface = !args.no_surface;
  options.surface_step_fraction = args.surface_step;
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(const AnimationFormat decoded_format, FormatFromPath(args.decoded));

  ASSIGN_OR_RETURN(const Animation original, LoadAnimation(args.original, args.input_flags));
  FiguresJson out;
  out["original"] = ToJson(DescribeAnimation(original, FormatName(args.original)));
  Animation decoded;
  if (decoded_format == AnimationFormat::kFamc) {
    ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(args.decoded));
    ASSIGN_OR_RETURN(const StreamInfo info, InspectStream(bytes, args.decoded));
    DecodeInputs inputs;
    inputs.limits = args.input_flags.limits;
    ASSIGN_OR_RETURN(decoded, Decode(bytes, args.decoded, CoderRegistry::Builtin(), inputs));
    RateOptions rate_options;
    rate_options.fps = info.header.fps;
    // The header's fps is the file's claim: a bad one names the file.
    auto rate = ComputeRate(info.stream_bytes, info.header.num_vertices, info.header.num_frames, rate_options);
    if (!rate.ok()) return rate.status().WithPrefix(args.decoded);
    out["coder"] = info.descriptor;
    out["rate"] = ToJson(*rate);
  } else {
    // --mesh gives the original its triangles; the decoded surface reuses
    // them (constant connectivity), so a decoded cache needs none.
    InputFlags decoded_flags = args.input_flags;
    decoded_flags.mesh.clear();
    ASSIGN_OR_RETURN(decoded, LoadAnimation(args.decoded, decoded_flags));
  }
  auto distortion = ComputeDistortion(original, decoded, options);
  if (!distortion.ok()) return distortion.status().WithPrefix(args.original + " vs " + args.decoded);
  out["distortion"] = ToJson(*distortion);
  PrintFigures(out, args.json);
  return Status::Ok();
}

}  // namespace

CommandRunner AddMetricsCommand(CLI::App& app) {
  auto args = std::make_shared<MetricsArgs>();
  CLI::App* cmd =
      app.add_subcommand("metrics",
                         "Distortion of DECODED against ORIGINAL (KG, RMSE, Da, max error, per frame); when "
                         "DECODED is a .famc stream it is decoded first and its rate figures are printed too");
  cmd->add_option("ORIGINAL", args->original, "original animation")->required();
  cmd->add_option("DECODED", args->decoded, "decoded animation or .famc stream")->required();
  cmd->add_flag("--json", args->json, "print JSON instead of key: value lines (default: off)");
  cmd->add_flag("--no-surface", args->no_surface,
                "skip da_surface, the surface-to-surface distance (default: computed; it needs "
                "triangles, from the original or --mesh)");
  cmd->add_option("--surface-step", args->surface_step,
                  "surface sampling step as a fraction of frame 0's bounding-box diagonal, "
                  "dimensionless, range [1e-4, 1] (default: 0.005)");
  AddInputFlags(cmd, &args->input_flags);
  AddDecodeLimitFlag(cmd, &args->input_flags.limits);
  return [args] { return RunCommand([&] { return RunMetrics(*args); }); };
}

}  // namespace famc::cli
