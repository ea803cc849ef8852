// Reading and writing animations in every supported format (DESIGN.md §3):
// one entry point that dispatches on the path, over the per-format files
// obj_sequence.h, pc2.h, mdd.h and md2.h.
//
// Read and write: OBJ sequences, PC2, MDD (PC2/MDD store float32); read only:
// MD2; .famc belongs to the pipeline. Every failure is a Status naming the
// file (and frame or line); a failed write leaves the output path as it was.
#pragma once

#include <string>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

enum class AnimationFormat { kObjSequence, kPc2, kMdd, kMd2, kFamc };

// "obj", "pc2", "mdd", "md2", "famc".
const char* AnimationFormatName(AnimationFormat format);

// By extension (.pc2 .mdd .md2 .famc .obj, case-insensitive) or an existing
// folder / printf pattern (-> kObjSequence). Unknown extension ->
// InvalidArgument naming the path and the known formats.
StatusOr<AnimationFormat> FormatFromPath(const std::string& path);

struct ReadOptions {
  std::string mesh_path;  // companion OBJ giving triangles to PC2/MDD input ("" = none)
  bool mdd_skip_rest_block =
      false;  // accept an MDD with the extra rest-pose block (old Blender exporters) by dropping that block
  // mesh_path, when set, must be a .obj file (existence is checked on read).
  Status Validate() const;
};

// Reads any supported animation format (not .famc: that is the pipeline's).
// Checks magic/size per DESIGN.md §3; every failure is a Status naming the
// file and the frame or line. With options.mesh_path, the triangles of that
// OBJ (its first frame; vertex count must equal the cache's, else an error
// naming both counts) are given to a PC2/MDD animation; for the other formats,
// which have their own connectivity, a mesh_path is an InvalidArgument.
// metadata.source = path.
StatusOr<Animation> ReadAnimation(const std::string& path, const ReadOptions& options = {});

// What WriteAnimation may do to files already at the output.
struct WriteOptions {
  // OBJ pattern: remove the stale frames (files the pattern matches with a
  // number outside 1..F) together with the write, instead of refusing them
  // (see WriteObjSequence). Default: refused, the user's files are kept.
  bool remove_stale = false;
};

// Writes by extension: .pc2, .mdd, or an OBJ sequence given as a printf
// pattern with one integer conversion ("out/frame_%04d.obj"; frames numbered
// from 1, see WriteObjSequence), or a plain .obj path for one frame.
// Atomic: nothing is visible at the target names unless every frame was
// written, and after a failure every old file is intact (file_io.h: also the
// policies for symlinks and folders). MD2 and famc are not writable here ->
// InvalidArgument.
Status WriteAnimation(const Animation& animation, const std::string& path, const WriteOptions& options = {});

// The checks of WriteAnimation that need no animation, for a command to make
// before its work: a folder where a file (or a pattern) is expected, a
// missing folder (CheckOutputPath, CheckObjSequenceOutput).
Status CheckAnimationOutput(const std::string& path);

}  // namespace famc
