// glTF 2.0 assets (.gltf with its buffers, .glb), read through Debian's
// tinygltf and written as .glb (docs/asset_formats.md).
//
// Read: every triangle primitive (modes TRIANGLES, TRIANGLE_STRIP,
// TRIANGLE_FAN; points and lines are skipped) of every mesh node of the scene
// (`scene`, else scene 0, else every root node), baked by rig::EvaluateRig
// (scene_rig.h): node TRS animation (LINEAR, STEP, CUBICSPLINE), skins
// (JOINTS_n / WEIGHTS_n, all sets, weights normalized; a skinned mesh node's
// own transform is ignored, glTF 3.7.3), morph targets with animated weights.
// Vertex order: the scene's root nodes in order, each node before its
// children (depth first, children in order), a node's primitives in order,
// each primitive's vertices in accessor order; then the weld (scene_rig.h).
//
// Checked before use, each error naming the file and the mesh / primitive /
// accessor / animation: every accessor's count x stride against its buffer
// view and the view against the buffer (tinygltf loads the buffers), indices
// and joints in range, weights that sum to zero, non-finite values, morph
// target counts that differ between a mesh's primitives, required extensions
// (only KHR_mesh_quantization, KHR_texture_transform, KHR_materials_* and
// KHR_texture_basisu, which change no position, are accepted), node cycles.
// Images are never decoded or read.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/io/scene_rig.h"
#include "codec/mesh/animation.h"

namespace famc {

// Reads a .gltf (its external buffers from its folder) or .glb file.
// `info` (optional) describes the file and the evaluation. A .glb of the
// usual layout (a JSON chunk, then a BIN chunk that holds buffer 0) has its
// BIN chunk read into the buffer without a second copy; any other file is
// read whole, with the same result and the same errors as ParseGltf.
StatusOr<Animation> ReadGltf(const std::string& path, const AssetOptions& options, AssetInfo* info = nullptr);

// The same from bytes (a .glb when they start with "glTF", else glTF JSON);
// external files are refused (only data: URIs and the GLB chunk). For the
// fuzzer and tests.
StatusOr<Animation> ParseGltf(std::span<const uint8_t> bytes, const std::string& name, const AssetOptions& options,
                              AssetInfo* info = nullptr);

// The animation as a .glb: one mesh (frame 0's positions, float32; the
// triangles, uint32; POINTS when it has none), one morph target per frame
// 1..F-1 (its offsets from frame 0), and an animation of the morph weights
// that plays frame f at time f / fps (LINEAR, so a viewer interpolates
// between frames; weights one-hot at the keys). Fails on a coordinate outside
// float32's range, naming `name`.
StatusOr<std::vector<uint8_t>> EncodeGlb(const Animation& animation, const std::string& name);

// EncodeGlb, then an atomic write.
Status WriteGlb(const Animation& animation, const std::string& path);

namespace gltf_internal {

// Whether ReadGltf reads `path`'s BIN chunk apart (above), for the tests.
bool ReadsBinChunkApart(const std::string& path);

}  // namespace gltf_internal

}  // namespace famc
