// Reading and writing animations in every supported format (DESIGN.md §3):
// one entry point that dispatches on the path, over the per-format files
// obj_sequence.h, pc2.h, mdd.h, md2.h, ply.h, gltf.h and assimp_scene.h.
//
// Read and write: OBJ sequences, PC2, MDD (PC2/MDD store float32), PLY
// sequences; read: glTF 2.0 (.gltf, .glb) and every scene format assimp
// imports (FBX, Collada, .x, ...), evaluated into frames (scene_rig.h,
// docs/asset_formats.md); write: .glb (morph-target animation); read only:
// MD2; .famc belongs to the pipeline. Every failure is a Status naming the
// file (and frame or line); a failed write leaves the output path as it was.
#pragma once

#include <string>

#include "codec/core/status.h"
#include "codec/io/scene_rig.h"
#include "codec/mesh/animation.h"

namespace famc {

enum class AnimationFormat { kObjSequence, kPc2, kMdd, kMd2, kFamc, kPly, kGltf, kAssimp };

// "obj", "pc2", "mdd", "md2", "famc", "ply", "gltf", "assimp".
const char* AnimationFormatName(AnimationFormat format);

// True for the scene formats evaluated from a rig (kGltf, kAssimp).
bool IsSceneFormat(AnimationFormat format);

// By extension (.pc2 .mdd .md2 .famc .obj .ply .gltf .glb, case-insensitive;
// then any extension assimp imports -> kAssimp) or an existing folder /
// printf pattern (-> kPly when the pattern ends in .ply or the folder holds
// .ply files and no .obj, else kObjSequence). Unknown extension ->
// InvalidArgument naming the path and the known formats.
StatusOr<AnimationFormat> FormatFromPath(const std::string& path);

struct ReadOptions {
  std::string mesh_path;  // companion OBJ giving triangles to PC2/MDD input ("" = none)
  bool mdd_skip_rest_block =
      false;  // accept an MDD with the extra rest-pose block (old Blender exporters) by dropping that block
  // Scene formats (glTF, assimp): frame rate, animation, time range, weld
  // (scene_rig.h). asset.fps also sets metadata.fps of every other format;
  // an animation name or a time range for a format without them is an error.
  AssetOptions asset;
  // mesh_path, when set, must be a .obj file (existence is checked on read);
  // asset.Validate().
  Status Validate() const;
};

// Reads any supported animation format (not .famc: that is the pipeline's).
// Checks magic/size per DESIGN.md §3; every failure is a Status naming the
// file and the frame or line. With options.mesh_path, the triangles of that
// OBJ (its first frame; vertex count must equal the cache's, else an error
// naming both counts) are given to a PC2/MDD animation; for the other formats,
// which have their own connectivity, a mesh_path is an InvalidArgument.
// metadata.source = path. For a scene format, `asset_info` (optional) gets
// what the file holds and what the evaluation produced.
StatusOr<Animation> ReadAnimation(const std::string& path, const ReadOptions& options = {},
                                  AssetInfo* asset_info = nullptr);

// What WriteAnimation may do to files already at the output.
struct WriteOptions {
  // OBJ pattern: remove the stale frames (files the pattern matches with a
  // number outside 1..F) together with the write, instead of refusing them
  // (see WriteObjSequence). Default: refused, the user's files are kept.
  bool remove_stale = false;
  // PLY output: ASCII (exact doubles) instead of binary little-endian float32.
  bool ply_ascii = false;
};

// Writes by extension: .pc2, .mdd, .glb (gltf.h: a morph-target animation
// playing at metadata.fps), or an OBJ / PLY sequence given as a printf
// pattern with one integer conversion ("out/frame_%04d.obj"; frames numbered
// from 1, see WriteObjSequence), or a plain .obj / .ply path for one frame.
// Atomic: nothing is visible at the target names unless every frame was
// written, and after a failure every old file is intact (file_io.h: also the
// policies for symlinks and folders). MD2, .gltf, assimp formats and famc are
// not writable here -> InvalidArgument.
Status WriteAnimation(const Animation& animation, const std::string& path, const WriteOptions& options = {});

// The checks of WriteAnimation that need no animation, for a command to make
// before its work: a folder where a file (or a pattern) is expected, a
// missing folder (CheckOutputPath, CheckObjSequenceOutput).
Status CheckAnimationOutput(const std::string& path);

}  // namespace famc
