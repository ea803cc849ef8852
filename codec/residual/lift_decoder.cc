#include "codec/residual/lift_decoder.h"

#include <vector>

#include "codec/core/byte_io.h"
#include "codec/signal/coefficient_coding.h"
#include "codec/signal/lifting_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {

StatusOr<SignalBlock> DecodeLiftResidual(std::span<const uint8_t> bytes, int rows, int cols, const std::string& name,
                                         const CsrAdjacency* spatial) {
  if (rows < 1 || cols < 3 || cols % 3 != 0) return InternalError(name + ": lift residual: bad block shape");
  if (spatial && 3 * spatial->size() != cols) return InternalError(name + ": lift residual: adjacency size");
  ByteReader r(bytes, name);
  uint8_t bits = 0;
  RETURN_IF_ERROR(r.GetU8(&bits));
  if (bits < kMinLiftBits || bits > kMaxLiftBits)
    return CorruptStreamError(name + ": byte 0: lift bits " + std::to_string(bits) + " outside [" +
                              std::to_string(kMinLiftBits) + ", " + std::to_string(kMaxLiftBits) + "]");
  std::vector<FamcLiftQuantizer> quant;
  for (int j = 0; j < 3; ++j) {
    double lo = 0, hi = 0;
    RETURN_IF_ERROR(r.GetF64LE(&lo));
    RETURN_IF_ERROR(r.GetF64LE(&hi));
    auto q = FamcLiftQuantizer::FromParameters(lo, hi, bits);
    if (!q.ok()) return CorruptStreamError(name + ": component " + std::to_string(j) + ": " + q.status().message());
    quant.push_back(*q);
  }
  RETURN_IF_ERROR(CheckCoefficientCount(bytes, rows, cols, name));
  IntSignalBlock q;
  RETURN_IF_ERROR(DecodeCoefficients(bytes.subspan(r.position()), LiftingBands(rows), cols, name, &q, spatial));
  {
    Status s = InverseLiftingInt(q);
    if (!s.ok()) return CorruptStreamError(name + ": " + s.message());
  }
  SignalBlock out(rows, cols);
  for (int j = 0; j < 3; ++j) {
    const FamcLiftQuantizer& qu = quant[static_cast<size_t>(j)];
    const int64_t zero = qu.QuantizeValue(0.0);
    for (Eigen::Index t = 0; t < rows; ++t)
      for (Eigen::Index c = j; c < cols; c += 3) {
        const int64_t level = int64_t{q(t, c)} + zero;
        if (level < 0 || level > qu.max_level())
          return CorruptStreamError(name + ": frame row " + std::to_string(t) + ", signal " + std::to_string(c) +
                                    ": level " + std::to_string(level) + " outside [0, " +
                                    std::to_string(qu.max_level()) + "]");
        out(t, c) = qu.DequantizeValue(static_cast<int32_t>(level));
      }
  }
  return out;
}

}  // namespace famc
