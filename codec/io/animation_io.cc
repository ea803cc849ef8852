#include "codec/io/animation_io.h"

#include <filesystem>

#include "codec/core/file_io.h"
#include "codec/io/assimp_scene.h"
#include "codec/io/gltf.h"
#include "codec/io/io_util.h"
#include "codec/io/md2.h"
#include "codec/io/mdd.h"
#include "codec/io/obj_sequence.h"
#include "codec/io/pc2.h"
#include "codec/io/ply.h"

namespace famc {
namespace {

constexpr const char* kKnownFormats =
    "known formats: .obj (one frame), a folder of .obj frames, an OBJ printf pattern "
    "(frame_%04d.obj), .ply (one frame), a folder of .ply frames or a PLY pattern, .pc2, .mdd, .md2, .gltf, .glb, "
    "the scene formats assimp imports (.fbx, .dae, .x, .smd, .md5mesh, .b3d, .ms3d, ...), .famc";

// A folder holds PLY frames when it has .ply files and no .obj.
bool IsPlyFolder(const std::string& path) {
  std::error_code ec;
  bool ply = false;
  for (const auto& e : std::filesystem::directory_iterator(path, ec)) {
    const std::string ext = io_internal::LowerExtension(e.path().filename().string());
    if (ext == ".obj") return false;
    ply = ply || ext == ".ply";
  }
  return ply;
}

// Gives the triangles of the companion OBJ to a point cache.
// The OBJ's own positions are ignored: only its connectivity is used, and the
// vertex count is the one check that the two files belong together.
Status AttachMesh(const std::string& mesh_path, const std::string& cache_path, Animation* animation) {
  ASSIGN_OR_RETURN(const ObjMesh mesh, ReadObjFile(mesh_path));
  if (mesh.num_vertices() != animation->num_vertices()) {
    return InvalidArgumentError(mesh_path + ": companion mesh has " + std::to_string(mesh.num_vertices()) +
                                " vertices, but " + cache_path + " has " + std::to_string(animation->num_vertices()));
  }
  animation->set_triangles(mesh.ToTriangleMatrix());
  return Status::Ok();
}

}  // namespace

const char* AnimationFormatName(AnimationFormat format) {
  switch (format) {
    case AnimationFormat::kObjSequence:
      return "obj";
    case AnimationFormat::kPc2:
      return "pc2";
    case AnimationFormat::kMdd:
      return "mdd";
    case AnimationFormat::kMd2:
      return "md2";
    case AnimationFormat::kFamc:
      return "famc";
    case AnimationFormat::kPly:
      return "ply";
    case AnimationFormat::kGltf:
      return "gltf";
    case AnimationFormat::kAssimp:
      return "assimp";
  }
  return "unknown";
}

bool IsSceneFormat(AnimationFormat format) {
  return format == AnimationFormat::kGltf || format == AnimationFormat::kAssimp;
}

StatusOr<AnimationFormat> FormatFromPath(const std::string& path) {
  // A folder wins over its name's extension ("clip.obj/" holding frames).
  std::error_code ec;
  const std::string ext = io_internal::LowerExtension(path);
  if (std::filesystem::is_directory(path, ec)) {
    return IsPlyFolder(path) ? AnimationFormat::kPly : AnimationFormat::kObjSequence;
  }
  if (IsFramePattern(path)) return ext == ".ply" ? AnimationFormat::kPly : AnimationFormat::kObjSequence;
  if (ext == ".obj") return AnimationFormat::kObjSequence;
  if (ext == ".ply") return AnimationFormat::kPly;
  if (ext == ".gltf" || ext == ".glb") return AnimationFormat::kGltf;
  if (ext == ".pc2") return AnimationFormat::kPc2;
  if (ext == ".mdd") return AnimationFormat::kMdd;
  if (ext == ".md2") return AnimationFormat::kMd2;
  if (ext == ".famc") return AnimationFormat::kFamc;
  if (AssimpReadsExtension(ext)) return AnimationFormat::kAssimp;
  return InvalidArgumentError(path + ": unknown animation format" +
                              (ext.empty() ? std::string(" (no extension)") : " '" + ext + "'") + "; " + kKnownFormats);
}

Status ReadOptions::Validate() const {
  if (!mesh_path.empty() && io_internal::LowerExtension(mesh_path) != ".obj") {
    return InvalidArgumentError("mesh_path: " + mesh_path + " must be an .obj file");
  }
  return asset.Validate();
}

StatusOr<Animation> ReadAnimation(const std::string& path, const ReadOptions& options, AssetInfo* asset_info) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(path));
  // Only point caches lack triangles; silently replacing an OBJ's or MD2's own
  // faces would hide a user's mistake.
  const bool is_cache = format == AnimationFormat::kPc2 || format == AnimationFormat::kMdd;
  if (!options.mesh_path.empty() && !is_cache) {
    return InvalidArgumentError(path + ": a companion mesh (" + options.mesh_path +
                                ") applies only to .pc2 and .mdd input, which have no triangles");
  }
  if (!IsSceneFormat(format) &&
      (!options.asset.animation.empty() || options.asset.time_start || options.asset.time_end)) {
    return InvalidArgumentError(path +
                                ": an animation name and a time range apply only to scene assets "
                                "(.gltf, .glb, .fbx, .dae, ...)");
  }
  Animation animation;
  switch (format) {
    case AnimationFormat::kObjSequence: {
      ASSIGN_OR_RETURN(animation, ReadObjSequence(path));
      break;
    }
    case AnimationFormat::kPc2: {
      ASSIGN_OR_RETURN(animation, ReadPc2(path));
      break;
    }
    case AnimationFormat::kMdd: {
      ASSIGN_OR_RETURN(animation, ReadMdd(path, options.mdd_skip_rest_block));
      break;
    }
    case AnimationFormat::kMd2: {
      ASSIGN_OR_RETURN(animation, ReadMd2(path));
      break;
    }
    case AnimationFormat::kPly: {
      ASSIGN_OR_RETURN(animation, ReadPlySequence(path));
      break;
    }
    case AnimationFormat::kGltf: {
      ASSIGN_OR_RETURN(animation, ReadGltf(path, options.asset, asset_info));
      break;
    }
    case AnimationFormat::kAssimp: {
      ASSIGN_OR_RETURN(animation, ReadAssimpScene(path, options.asset, asset_info));
      break;
    }
    case AnimationFormat::kFamc:
      return InvalidArgumentError(path +
                                  ": a .famc bitstream is read by the decoder "
                                  "(famcbench decode), not as an input animation");
  }
  // The readers already check what their format can get wrong; Validate is
  // the one place that guarantees the Animation invariants to every stage.
  if (!options.mesh_path.empty()) RETURN_IF_ERROR(AttachMesh(options.mesh_path, path, &animation));
  if (!IsSceneFormat(format) && options.asset.fps > 0) animation.mutable_metadata().fps = options.asset.fps;
  RETURN_IF_ERROR(animation.Validate(path));
  return animation;
}

Status WriteAnimation(const Animation& animation, const std::string& path, const WriteOptions& options) {
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(path));
  switch (format) {
    case AnimationFormat::kObjSequence:
      return WriteObjSequence(animation, path, options.remove_stale);
    case AnimationFormat::kPc2:
      return WritePc2(animation, path);
    case AnimationFormat::kMdd:
      return WriteMdd(animation, path);
    case AnimationFormat::kPly:
      return WritePlySequence(animation, path, options.ply_ascii, options.remove_stale);
    case AnimationFormat::kGltf:
      if (io_internal::LowerExtension(path) == ".glb") return WriteGlb(animation, path);
      return InvalidArgumentError(path + ": glTF output is written as .glb (one file with its buffer)");
    case AnimationFormat::kAssimp:
      return InvalidArgumentError(path + ": " + io_internal::LowerExtension(path) +
                                  " is read through assimp only; write .glb, .pc2, .mdd or an OBJ / PLY pattern");
    // MD2 would quantize every frame to 8 bits: not a faithful output format.
    case AnimationFormat::kMd2:
      return InvalidArgumentError(path + ": MD2 is read-only here; write .pc2, .mdd or an OBJ pattern");
    case AnimationFormat::kFamc:
      return InvalidArgumentError(path +
                                  ": .famc bitstreams are written by the encoder "
                                  "(famcbench encode), not by WriteAnimation");
  }
  return InternalError(path + ": unhandled format");
}

Status CheckAnimationOutput(const std::string& path) {
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(path));
  if (format == AnimationFormat::kObjSequence || format == AnimationFormat::kPly) return CheckObjSequenceOutput(path);
  return CheckOutputPath(path);
}

}  // namespace famc
