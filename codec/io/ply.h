// PLY meshes and PLY sequences (one .ply per frame, as scanners and research
// code write them; docs/asset_formats.md), read and written.
//
// Read: "ply", a format line (ascii, binary_little_endian or
// binary_big_endian 1.0), comment / obj_info lines, elements with scalar
// properties (char uchar short ushort int uint float double and the int8 ..
// float64 aliases) and list properties. The element "vertex" gives x y z (as
// double, in file order; other properties skipped), the element "face" its
// list property vertex_indices (or vertex_index), polygons fan-triangulated
// as (v0, vi, vi+1); other elements are skipped. Before anything is allocated
// every element count is checked against the bytes left (a binary record
// takes at least its fixed size, an ASCII value at least 2 bytes). Errors
// name the file and the element, and the line for ASCII.
//
// A sequence is a folder of .ply files (natural order), a printf pattern
// ("scan/f_%04d.ply") or one .ply file; every frame must have frame 0's
// vertex count and triangles (else an error naming the frame).
//
// Write: binary little-endian float32 x y z (the default), or ASCII with the
// shortest decimal text of each double ("property double": a write/read
// round trip is exact), then the triangles as "list uchar int vertex_indices".
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

struct PlyMesh {
  std::vector<double> positions;   // 3V
  std::vector<int32_t> triangles;  // 3T, 0-based
};

// Parses one PLY file's bytes; `name` starts every error.
Status ParsePly(std::span<const uint8_t> bytes, const std::string& name, PlyMesh* mesh);

// Reads a .ply file, a folder of them or a pattern (see above).
StatusOr<Animation> ReadPlySequence(const std::string& path);

// The bytes of frame f as a PLY file (ASCII or binary little-endian).
std::string FormatPlyFrame(const Animation& animation, int f, bool ascii);

// Writes every frame through a printf pattern (frames numbered from 1), or a
// one-frame animation to a plain .ply path; atomic over the sequence with
// the stale-frame policy of WriteObjSequence (obj_sequence.h). Binary frames
// need float32-range coordinates.
Status WritePlySequence(const Animation& animation, const std::string& pattern, bool ascii, bool remove_stale);

}  // namespace famc
