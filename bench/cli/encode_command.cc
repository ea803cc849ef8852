// famcbench encode IN -o OUT.famc --coder NAME [--set key=value ...]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/core/file_io.h"
#include "codec/io/partition_file.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {
namespace {

struct EncodeArgs {
  std::string input;
  std::string output;
  std::string coder;
  std::vector<std::string> settings;
  double fps = 0;         // 0: the input's own (25 unless the format records one)
  std::string partition;  // --partition FILE; empty: the coder segments
  InputFlags input_flags;
};

Status RunEncode(const EncodeArgs& args) {
  RETURN_IF_ERROR(CheckOutputPath(args.output));
  ASSIGN_OR_RETURN(const AnimationFormat out_format, FormatFromPath(args.output));
  if (out_format != AnimationFormat::kFamc)
    return InvalidArgumentError(args.output + ": the output of encode must be a .famc file");
  // Options before input: a typo in --coder/--set fails fast.
  std::vector<CoderParamValue> settings;
  for (const std::string& s : args.settings) {
    ASSIGN_OR_RETURN(CoderParamValue kv, ParseKeyValue(s));
    settings.push_back(std::move(kv));
  }
  // Before its settings: checking those would ask for the commands of a
  // coder (external) that encode cannot run at all.
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> probe, CoderRegistry::Builtin().Create(args.coder));
  if (!probe->WritesStreams())
    return InvalidArgumentError("--coder " + args.coder +
                                ": this coder runs a codec's own commands and writes no .famc stream, so encode "
                                "cannot use it: run it in a sweep (famcbench sweep CONFIG; configs/external.json is "
                                "an example)");
  ASSIGN_OR_RETURN(const std::unique_ptr<Coder> coder, CoderRegistry::Builtin().Create(args.coder, settings));
  if (args.fps < 0 || !std::isfinite(args.fps) || args.fps > kMaxFps)
    return InvalidArgumentError("--fps " + std::to_string(args.fps) + ": must be in (0, 1e6] Hz");

  if (!args.partition.empty() && !coder->UsesPartition())
    return InvalidArgumentError("--partition " + args.partition + ": coder '" + coder->name() +
                                "' has no motion partition");

  InputFlags input_flags = args.input_flags;
  input_flags.asset.fps = args.fps;  // a scene asset is sampled at the stream's rate
  ASSIGN_OR_RETURN(Animation animation, LoadAnimation(args.input, input_flags));
  if (args.fps > 0) animation.mutable_metadata().fps = args.fps;
  Partition partition;
  EncodeInputs inputs;
  inputs.reconstruction = false;  // only the bytes are written
  if (!args.partition.empty()) {
    ASSIGN_OR_RETURN(partition, ReadPartitionFile(args.partition, animation.num_vertices()));
    inputs.partition = &partition;
  }
  const int num_vertices = animation.num_vertices(), num_frames = animation.num_frames();
  RateOptions rate_options;
  rate_options.fps = animation.metadata().fps;
  const auto start = std::chrono::steady_clock::now();
  // Given up: the encoder may use the animation's storage (peak memory).
  ASSIGN_OR_RETURN(const EncodedStream encoded, Encode(std::move(animation), *coder, inputs));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto rate = ComputeRate(encoded.stream_bytes, num_vertices, num_frames, rate_options);
  if (!rate.ok()) return rate.status().WithPrefix(args.input);
  RETURN_IF_ERROR(WriteFileAtomic(args.output, encoded.bytes));
  char line[512];
  std::snprintf(line, sizeof(line),
                "%s: %llu bytes, %.3f kbps (%.3f with frame 0), %.4f bpvf, coder %s, "
                "encode %.3f s\n",
                args.output.c_str(), static_cast<unsigned long long>(rate->bytes), rate->kbps, rate->kbps_with_frame0,
                rate->bpvf, encoded.descriptor.c_str(), seconds);
  std::cout << line;
  return Status::Ok();
}

}  // namespace

CommandRunner AddEncodeCommand(CLI::App& app) {
  auto args = std::make_shared<EncodeArgs>();
  CLI::App* cmd =
      app.add_subcommand("encode", "Encode an animation into a .famc stream and print bytes, kbps and encode time");
  cmd->add_option(
         "IN", args->input,
         "input animation (.pc2, .mdd, .md2, OBJ or PLY folder/pattern/file, .gltf, .glb, or a scene format assimp "
         "reads: .fbx, .dae, .x, ...)")
      ->required();
  cmd->add_option("-o,--output", args->output, "output .famc stream (written atomically; a symlink is written through)")
      ->required();
  cmd->add_option("--coder", args->coder, "coder name (required); the coders and their parameters:" + CoderHelp())
      ->required();
  cmd->add_option("--set", args->settings,
                  "coder parameter key=value, repeatable (units, defaults and ranges: the "
                  "coder's parameter table; unknown keys are errors)")
      ->allow_extra_args(false);
  cmd->add_option("--fps", args->fps,
                  "frames per second recorded in the stream and used for kbps, Hz; a scene asset (.gltf, .glb, "
                  ".fbx, ...) is sampled at it (default: the input's, 25 when the format has none; a scene "
                  "asset's key spacing)");
  cmd->add_option("--partition", args->partition,
                  "motion partition to use instead of segmenting: one cluster id per line, one "
                  "line per vertex (the reference software's format; every FAMC coder with a motion model)");
  AddInputFlags(cmd, &args->input_flags, /*with_fps=*/false);
  AddDecodeLimitFlag(cmd, &args->input_flags.limits);
  return [args] { return RunCommand([&] { return RunEncode(*args); }); };
}

}  // namespace famc::cli
