#include "codec/io/animation_io.h"

#include <filesystem>

#include "codec/core/file_io.h"
#include "codec/io/io_util.h"
#include "codec/io/md2.h"
#include "codec/io/mdd.h"
#include "codec/io/obj_sequence.h"
#include "codec/io/pc2.h"

namespace famc {
namespace {

constexpr const char* kKnownFormats =
    "known formats: .obj (one frame), a folder of .obj frames, an OBJ printf pattern "
    "(frame_%04d.obj), .pc2, .mdd, .md2, .famc";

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
  }
  return "unknown";
}

StatusOr<AnimationFormat> FormatFromPath(const std::string& path) {
  // A folder wins over its name's extension ("clip.obj/" holding frames).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) || IsFramePattern(path)) {
    return AnimationFormat::kObjSequence;
  }
  const std::string ext = io_internal::LowerExtension(path);
  if (ext == ".obj") return AnimationFormat::kObjSequence;
  if (ext == ".pc2") return AnimationFormat::kPc2;
  if (ext == ".mdd") return AnimationFormat::kMdd;
  if (ext == ".md2") return AnimationFormat::kMd2;
  if (ext == ".famc") return AnimationFormat::kFamc;
  return InvalidArgumentError(path + ": unknown animation format" +
                              (ext.empty() ? std::string(" (no extension)") : " '" + ext + "'") + "; " + kKnownFormats);
}

Status ReadOptions::Validate() const {
  if (!mesh_path.empty() && io_internal::LowerExtension(mesh_path) != ".obj") {
    return InvalidArgumentError("mesh_path: " + mesh_path + " must be an .obj file");
  }
  return Status::Ok();
}

StatusOr<Animation> ReadAnimation(const std::string& path, const ReadOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(const AnimationFormat format, FormatFromPath(path));
  // Only point caches lack triangles; silently replacing an OBJ's or MD2's own
  // faces would hide a user's mistake.
  const bool is_cache = format == AnimationFormat::kPc2 || format == AnimationFormat::kMdd;
  if (!options.mesh_path.empty() && !is_cache) {
    return InvalidArgumentError(path + ": a companion mesh (" + options.mesh_path +
                                ") applies only to .pc2 and .mdd input, which have no triangles");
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
    case AnimationFormat::kFamc:
      return InvalidArgumentError(path +
                                  ": a .famc bitstream is read by the decoder "
                                  "(famcbench decode), not as an input animation");
  }
  // The readers already check what their format can get wrong; Validate is
  // the one place that guarantees the Animation invariants to every stage.
  if (!options.mesh_path.empty()) RETURN_IF_ERROR(AttachMesh(options.mesh_path, path, &animation));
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
  if (format == AnimationFormat::kObjSequence) return CheckObjSequenceOutput(path);
  return CheckOutputPath(path);
}

}  // namespace famc
