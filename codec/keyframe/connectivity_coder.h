// Connectivity (the triangle list, sent once: DESIGN.md §4.7) coded with the
// project's arithmetic coder. Small and simple on purpose: the FAMC-comparable
// rate excludes frame 0 and its connectivity (DESIGN.md §7), so this only
// moves the *_with_frame0 figures.
//
// Payload: varint T, then per triangle t the signed differences
//   i0(t) - i0(t-1),  i1(t) - i0(t),  i2(t) - i0(t)
// each UEG-coded with its own contexts (meshes from OBJ files number their
// vertices along the surface, so these differences are small).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// The most triangles a stream may declare per vertex; a hostile count above
// it is refused before anything is allocated (closed meshes have T ~ 2V).
inline constexpr int64_t kMaxTrianglesPerVertex = 16;

// triangles: T x 3, every index in [0, num_vertices).
std::vector<uint8_t> EncodeConnectivity(const TriangleMatrix& triangles);

// Decodes a triangle list for `num_vertices` vertices; `expected_triangles`
// (from the stream header) must match the payload's count. Errors are
// kCorruptStream prefixed with `name`.
StatusOr<TriangleMatrix> DecodeConnectivity(std::span<const uint8_t> bytes, int num_vertices,
                                            int64_t expected_triangles, const std::string& name);

}  // namespace famc
