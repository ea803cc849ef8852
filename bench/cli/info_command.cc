// famcbench info FILE: facts about an animation, or the header, chunk sizes
// and rate figures of a .famc stream.
#include <memory>

#include "bench/cli/cli_util.h"
#include "bench/cli/commands.h"
#include "codec/core/file_io.h"
#include "codec/pipeline/pipeline.h"

namespace famc::cli {
namespace {

// The file's scene and the evaluation's figures (AssetInfo, scene_rig.h).
FiguresJson AssetJson(const AssetInfo& info) {
  FiguresJson animations = FiguresJson::array();
  for (const AssetAnimationInfo& a : info.animations)
    animations.push_back({{"name", a.name},
                          {"start_seconds", a.start_seconds},
                          {"end_seconds", a.end_seconds},
                          {"duration_seconds", a.end_seconds - a.start_seconds},
                          {"channels", a.channels},
                          {"keys", a.keys}});
  return {{"reader", info.reader},
          {"nodes", info.nodes},
          {"meshes", info.meshes},
          {"mesh_names", info.mesh_names},
          {"primitives", info.primitives},
          {"skins", info.skins},
          {"joints", info.joints},
          {"morph_targets", info.morph_targets},
          {"animations", animations},
          {"evaluation",
           {{"animation", info.animation},
            {"start_seconds", info.start_seconds},
            {"end_seconds", info.end_seconds},
            {"fps", info.fps},
            {"vertices_before_weld", info.vertices_before_weld},
            {"vertices", info.vertices},
            {"frames", info.frames},
            {"triangles", info.triangles}}}};
}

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
    AssetInfo asset;
    ASSIGN_OR_RETURN(const Animation animation, LoadAnimation(args.path, args.input, &asset));
    if (IsSceneFormat(format)) out["asset"] = AssetJson(asset);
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
                         "frames, frame 0's diagonal; for a scene asset also its meshes, primitives, skins, joints, "
                         "morph targets and animations with their durations and key counts, and what the "
                         "evaluation produced) or a .famc stream (header, coder descriptor, bytes per "
                         "chunk and per category, rate figures with and without frame 0)");
  cmd->add_option("FILE", args->path,
                  "animation (.pc2, .mdd, .md2, OBJ or PLY folder/pattern/file, .gltf, .glb, a scene format assimp "
                  "reads: .fbx, .dae, .x, ...) or .famc stream")
      ->required();
  cmd->add_flag("--json", args->json, "print JSON instead of key: value lines (default: off)");
  AddInputFlags(cmd, &args->input);
  return [args] { return RunCommand([&] { return RunInfo(*args); }); };
}

}  // namespace famc::cli
