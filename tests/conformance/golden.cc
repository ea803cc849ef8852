#include "tests/conformance/golden.h"

#include <bit>
#include <cstring>

#include "codec/pipeline/stream_ids.h"

namespace famc::testing {
namespace {

void Append(std::vector<uint8_t>* out, const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  out->insert(out->end(), b, b + n);
}

}  // namespace

std::string DecodedSha256(const Animation& animation) {
  static_assert(std::endian::native == std::endian::little, "the hash layout is little-endian");
  std::vector<uint8_t> bytes;
  const auto& p = animation.positions();
  Append(&bytes, p.data(), sizeof(double) * static_cast<size_t>(p.size()));
  const auto& t = animation.triangles();
  for (Eigen::Index r = 0; r < t.rows(); ++r)
    for (Eigen::Index c = 0; c < t.cols(); ++c) {
      const int32_t v = static_cast<int32_t>(t(r, c));
      Append(&bytes, &v, sizeof v);
    }
  return famc::Sha256Hex(bytes);
}

std::string GoldenDir(const std::string& source_dir) {
  return source_dir + "/tests/golden/v" + std::to_string(kFormatVersion);
}

}  // namespace famc::testing
