// Wavefront OBJ files and OBJ sequences (one OBJ per frame; DESIGN.md §3).
//
// What is read from an OBJ file:
//   - `v x y z [w ...]` lines: the first three numbers are the vertex, in file
//     order (parsed as double with std::from_chars; "+1.5", "1e-3", "nan" and
//     "inf" are recognised, and a non-finite value is an error naming the line);
//   - `f` lines: 1-based indices, negative (relative: -1 is the last vertex
//     defined so far) and the `v/vt/vn`, `v//vn`, `v/vt` forms (only v is
//     used); a polygon v0 v1 ... v{n-1} is triangulated as the fan
//     (v0, vi, vi+1), i = 1 .. n-2, in that order;
//   - every other line (vn, vt, vp, #, o, g, s, usemtl, mtllib, l, ...) is
//     ignored.
// Errors name the file and the 1-based line: "<file>: line <n>: <what>".
//
// An OBJ sequence is given as
//   - a folder: every *.obj file in it (extension case-insensitive), in
//     natural order of file names ("2.obj" < "10.obj"; "0001.obj" and
//     "mesh_0000.obj" work), or
//   - a printf pattern with one integer conversion (%d, %i, %u with optional
//     flags and width, e.g. "frames/%d.obj", "out/frame_%04d.obj"; "%%" is a
//     literal '%'): the files of the pattern's folder whose name is exactly
//     the pattern formatted with some number >= 0, in increasing number, or
//   - a single .obj file: a one-frame animation.
// Every frame must have frame 0's vertex count and exactly frame 0's face
// list (after triangulation); frames are parsed in parallel (OpenMP) and
// assembled in frame order, so the result and the error reported (the one of
// the lowest-numbered bad frame) do not depend on the thread count.
#pragma once

#include <cstdint>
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

// Parses OBJ text into `mesh` (cleared first; its capacity is reused, which
// is why this is not a StatusOr). `name` (the file) starts every error. Face
// indices are checked against the file's final vertex count.
Status ParseObj(std::string_view text, const std::string& name, ObjMesh* mesh);

// Reads and parses one OBJ file.
StatusOr<ObjMesh> ReadObjFile(const std::string& path);

// Natural order of file names: runs of digits compare by numeric value
// ("2" < "10"), everything else byte by byte; equal values with different
// zero padding order the shorter run first.
bool NaturalLess(std::string_view a, std::string_view b);

// True when `path`'s file name holds exactly one integer printf conversion
// (and the folder part none).
bool IsFramePattern(const std::string& path);

// The pattern formatted with `number` ("out/frame_%04d.obj", 7 ->
// "out/frame_0007.obj"). InvalidArgument if `pattern` is not a frame pattern.
StatusOr<std::string> FormatFramePath(const std::string& pattern, int64_t number);

// The frame files of a folder or a pattern (see the top of this file), in
// frame order. Empty folder / no match: an error naming the folder.
StatusOr<std::vector<std::string>> ListObjSequence(const std::string& folder_or_pattern);

// Reads the given files as frames 0, 1, ... of one animation. `name` (the
// folder or pattern the user gave) goes into metadata.source.
StatusOr<Animation> ReadObjFrames(const std::vector<std::string>& files, const std::string& name);

// Reads a folder, a pattern or a single .obj file (see the top of this file).
StatusOr<Animation> ReadObjSequence(const std::string& path);

// OBJ text of frame f: "v x y z" lines with the shortest decimal text that
// parses back to the same double (std::to_chars), so a write/read round trip
// is exact, then "f a b c" lines (1-based).
std::string FormatObjFrame(const Animation& animation, int f);

// Writes frame f (0-based) to the pattern formatted with f + 1, so frames are
// numbered from 1 like the Chicken files (metadata.start_frame is not used).
// A plain .obj path (no conversion) is accepted for a one-frame animation.
// The folder must exist. Atomic: every frame goes to a temporary file first;
// the temporaries are renamed to their targets only when all were written, and
// on any failure the temporaries and the targets renamed so far are removed.
Status WriteObjSequence(const Animation& animation, const std::string& pattern);

}  // namespace famc
