// Wavefront OBJ files and OBJ sequences (one OBJ per frame; DESIGN.md §3).
//
// Read: `v x y z [w]` lines (first three numbers, as double, in file order; a
// non-finite value is an error) and `f` lines (1-based, negative = relative,
// `v/vt/vn` forms; polygons fan-triangulated as (v0, vi, vi+1)). Every other
// line is ignored. Errors read "<file>: line <n>: <what>".
//
// A sequence is a folder (its *.obj files in natural order: "2.obj" <
// "10.obj"), a printf pattern with one integer conversion ("frames/%d.obj",
// "out/frame_%04d.obj": the files whose name is exactly the pattern formatted
// with some number, in numeric order), or a single .obj file (one frame).
// Every frame must have frame 0's vertex count and face list. Frames are
// parsed in parallel (OpenMP) into their own rows, so the result and the
// error reported (the lowest bad frame's) do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// One parsed OBJ file.
struct ObjMesh {
  std::vector<double> positions;        // 3V: x0 y0 z0 x1 y1 z1 ... in file order
  std::vector<int32_t> triangles;       // 3T: 0-based vertex indices, fan-triangulated
  std::vector<int32_t> triangle_lines;  // T: 1-based line of the `f` line each triangle comes from

  int num_vertices() const { return static_cast<int>(positions.size() / 3); }
  int num_triangles() const { return static_cast<int>(triangle_lines.size()); }
  // The triangles as a T x 3 matrix (animation.h).
  TriangleMatrix ToTriangleMatrix() const;
};

// Parses OBJ text into `mesh` (cleared first, capacity reused). `name` (the
// file) starts every error. Indices are checked against the final vertex count.
Status ParseObj(std::string_view text, const std::string& name, ObjMesh* mesh);

// Reads and parses one OBJ file.
StatusOr<ObjMesh> ReadObjFile(const std::string& path);

// Natural order: digit runs compare by value ("2" < "10"; on equal values the
// shorter run first), everything else byte by byte.
bool NaturalLess(std::string_view a, std::string_view b);

// True when the file name holds exactly one %d/%i/%u conversion (flags and
// width allowed, "%%" literal) and the folder part none.
bool IsFramePattern(const std::string& path);

// The pattern formatted with `number` ("out/frame_%04d.obj", 7 ->
// "out/frame_0007.obj"). InvalidArgument if `pattern` is not a frame pattern.
StatusOr<std::string> FormatFramePath(const std::string& pattern, int64_t number);

// The frame files of a folder or a pattern (see the top of this file), in
// frame order. Empty folder / no match: an error naming the folder.
StatusOr<std::vector<std::string>> ListObjSequence(const std::string& folder_or_pattern);

// The same for frame files of any lower-case `extension` (".ply").
StatusOr<std::vector<std::string>> ListFrameFiles(const std::string& folder_or_pattern, const std::string& extension);

// Reads the given files as frames 0, 1, ... of one animation. `name` (the
// folder or pattern the user gave) goes into metadata.source.
StatusOr<Animation> ReadObjFrames(const std::vector<std::string>& files, const std::string& name);

// Reads a folder, a pattern or a single .obj file (see the top of this file).
StatusOr<Animation> ReadObjSequence(const std::string& path);

// OBJ text of frame f: "v x y z" lines with the shortest decimal text that
// parses back to the same double (std::to_chars), so a write/read round trip
// is exact, then "f a b c" lines (1-based).
std::string FormatObjFrame(const Animation& animation, int f);

// The checks of WriteObjSequence that need no animation, for a command to
// make before its work: `pattern` is not a folder (the error asks for a
// pattern in it) and its folder exists.
Status CheckObjSequenceOutput(const std::string& pattern);

// Writes frame f to the pattern formatted with f + 1 (numbered from 1 like the
// Chicken files; metadata.start_frame is not used), or a one-frame animation to
// a plain .obj path. The folder must exist; a folder as `pattern` is an error
// asking for a pattern. Atomic over the whole sequence (AtomicFileGroup): all
// frames go to temporaries, and each old frame is kept until every new one is
// in place, so after any failure every old file is intact. Stale frames
// (files the pattern matches with a number outside 1..F, which a reader of
// the pattern or the folder would take for part of the new sequence) are an
// error naming them, before anything is written; with `remove_stale` they
// are removed together with the write (and put back if it fails).
Status WriteObjSequence(const Animation& animation, const std::string& pattern, bool remove_stale = false);

// WriteObjSequence for frame files of any format: `format_frame(f)` gives the
// bytes of frame f (called from several threads at once), `extension` the
// one a plain one-frame path must have.
Status WriteFrameFiles(const Animation& animation, const std::string& pattern, const std::string& extension,
                       bool remove_stale, const std::function<std::string(int)>& format_frame);

}  // namespace famc
