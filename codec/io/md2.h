// Quake II MD2 models (DESIGN.md §3; header per ../shared/data/README.md),
// read only.
//
// Layout, little-endian: "IDP2", int32 version (= 8), then 15 int32:
// skinwidth, skinheight, framesize, num_skins, num_xyz, num_st, num_tris,
// num_glcmds, num_frames, ofs_skins, ofs_st, ofs_tris, ofs_frames, ofs_glcmds,
// ofs_end (68 header bytes in all). A triangle is uint16 xyz[3] (0-based
// vertex indices) + uint16 st[3] (texture, ignored). A frame is float32
// scale[3], float32 translate[3], char name[16], then num_xyz x (uint8 x, y, z,
// normal_index); vertex = byte·scale + translate (computed in double).
//
// The animation has F = num_frames, V = num_xyz and the triangles from the
// xyz indices. The clips (stand, run, ...) are kept back to back in file
// order. metadata.fps stays 25 (MD2 stores no rate).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

inline constexpr int kMd2HeaderBytes = 68;

// Decodes MD2 bytes. `name` starts every error message. Checks the magic,
// version 8, num_xyz > 0, num_frames > 0, num_tris >= 0, framesize >=
// 40 + 4·num_xyz, and every section (triangles, frames, ofs_end) against the
// file size with overflow-safe arithmetic before allocating; triangle indices
// < num_xyz (the error names the triangle).
StatusOr<Animation> ParseMd2(std::span<const uint8_t> bytes, const std::string& name);

// Reads a .md2 file (ParseMd2 on its bytes; metadata.source = path).
StatusOr<Animation> ReadMd2(const std::string& path);

}  // namespace famc
