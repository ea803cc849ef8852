#include "codec/residual/dct_decoder.h"

#include <cstdlib>
#include <vector>

#include "codec/core/byte_io.h"
#include "codec/signal/coefficient_coding.h"
#include "codec/signal/dct_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {

StatusOr<SignalBlock> DecodeDctResidual(std::span<const uint8_t> bytes, int rows, int cols, const std::string& name,
                                        const CsrAdjacency* spatial) {
  if (rows < 1 || cols < 3 || cols % 3 != 0) return InternalError(name + ": dct residual: bad block shape");
  ByteReader r(bytes, name);
  uint8_t bits = 0;
  RETURN_IF_ERROR(r.GetU8(&bits));
  if (bits < kMinDctBits || bits > kMaxDctBits)
    return CorruptStreamError(name + ": byte 0: dct bits " + std::to_string(bits) + " outside [" +
                              std::to_string(kMinDctBits) + ", " + std::to_string(kMaxDctBits) + "]");
  std::vector<FamcDctQuantizer> quant;
  for (int j = 0; j < 3; ++j) {
    double max_abs = 0;
    RETURN_IF_ERROR(r.GetF64LE(&max_abs));
    auto q = FamcDctQuantizer::FromParameters(max_abs, bits);
    if (!q.ok()) return CorruptStreamError(name + ": component " + std::to_string(j) + ": " + q.status().message());
    quant.push_back(*q);
  }
  RETURN_IF_ERROR(CheckCoefficientCount(bytes, rows, cols, name));
  IntSignalBlock q;
  RETURN_IF_ERROR(DecodeCoefficients(bytes.subspan(r.position()), DctBands(rows), cols, name, &q, spatial));
  SignalBlock out(rows, cols);
  for (int j = 0; j < 3; ++j) {
    const FamcDctQuantizer& qu = quant[static_cast<size_t>(j)];
    for (Eigen::Index t = 0; t < rows; ++t)
      for (Eigen::Index c = j; c < cols; c += 3) {
        if (std::abs(int64_t{q(t, c)}) > qu.max_level())
          return CorruptStreamError(name + ": frequency " + std::to_string(t) + ", signal " + std::to_string(c) +
                                    ": level " + std::to_string(q(t, c)) + " beyond +-" +
                                    std::to_string(qu.max_level()));
        out(t, c) = qu.DequantizeValue(q(t, c));
      }
  }
  ASSIGN_OR_RETURN(const DctPlan plan, DctPlan::Create(rows));
  RETURN_IF_ERROR(plan.Inverse(out));
  return out;
}

}  // namespace famc
