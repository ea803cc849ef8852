// The golden streams (tests/golden/v<format version>/): one small .famc per
// registered coder, encoded from ConformanceClip() with the coder's
// TestSettings(), and a manifest with the sha256 of each stream and of what
// it decodes to. scripts/make-goldens.sh writes them (make_goldens.cc); the
// conformance suite checks that every registered coder has one, that it
// decodes to the recorded hash, and that encoding the clip again gives the
// same bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bench/runner/sha256.h"  // Sha256Hex
#include "codec/mesh/animation.h"

namespace famc::testing {

// The decoded animation's hash: sha256 of its positions as little-endian
// IEEE float64, frame by frame (x0 y0 z0 x1 ...), then its triangles as
// little-endian int32.
std::string DecodedSha256(const Animation& animation);
// tests/golden/v<kFormatVersion> in the source tree.
std::string GoldenDir(const std::string& source_dir);

}  // namespace famc::testing
