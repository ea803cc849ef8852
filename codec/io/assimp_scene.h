// Scene assets read through Debian's assimp (FBX, Collada, DirectX .x, SMD,
// MD5, B3D, MS3D, ... every extension assimp imports that famcbench has no
// reader of its own for; docs/asset_formats.md).
//
// Imported with aiProcess_Triangulate | aiProcess_SortByPType |
// aiProcess_ValidateDataStructure and nothing that reorders vertices; then
// converted into a rig (scene_rig.h) and baked by rig::EvaluateRig:
//   - nodes: the aiNode tree, depth first, a node before its children;
//   - primitives: every triangle aiMesh of every node in that order, vertices
//     in the mesh's order (the vertex order of the output, before the weld);
//   - skins: an aiMesh's bones, joints found by node name, aiBone::mOffsetMatrix
//     as the inverse bind matrix (world = sum w · G_bone(t) · offset · v, the
//     mesh node's own transform ignored as in glTF); every vertex of a skinned
//     mesh needs weights that sum to more than zero (normalized to 1);
//   - animation: an aiAnimation's node channels, times = key ticks /
//     mTicksPerSecond (25 when the file gives 0); position and scale keys
//     linear, rotation keys slerp (assimp's own interpolation). A channel
//     replaces its node's whole transform. Morph-mesh channels are refused
//     (read such glTF files with the glTF reader).
#pragma once

#include <string>

#include "codec/core/status.h"
#include "codec/io/scene_rig.h"
#include "codec/mesh/animation.h"

namespace famc {

// True when assimp imports files with this lower-case extension (".fbx").
bool AssimpReadsExtension(const std::string& extension);

// Reads `path` through assimp; an import failure is assimp's message
// prefixed with the file. `info` (optional) describes the scene and the
// evaluation.
StatusOr<Animation> ReadAssimpScene(const std::string& path, const AssetOptions& options, AssetInfo* info = nullptr);

}  // namespace famc
