#include "codec/residual/lift_encoder.h"

#include <cmath>

#include "codec/core/byte_io.h"
#include "codec/signal/coefficient_coding.h"
#include "codec/signal/lifting_transform.h"
#include "codec/signal/residual_quantizer.h"

namespace famc {

namespace {

// EncodeLiftResidual; when `consumed` is given (it is &residual), the block
// is freed once quantized and no reconstruction is made.
StatusOr<ResidualEncoding> Encode(const SignalBlock& residual, int bits, const CsrAdjacency* spatial,
                                  SignalBlock* consumed) {
  const bool reconstruct = consumed == nullptr;
  if (bits < kMinLiftBits || bits > kMaxLiftBits)
    return InvalidArgumentError("lift residual: bits " + std::to_string(bits) + " outside [" +
                                std::to_string(kMinLiftBits) + ", " + std::to_string(kMaxLiftBits) + "]");
  if (residual.rows() < 1 || residual.cols() < 3 || residual.cols() % 3 != 0)
    return InvalidArgumentError("lift residual: block must be N x 3V with N, V >= 1");
  if (spatial && 3 * spatial->size() != residual.cols())
    return InvalidArgumentError("lift residual: adjacency of " + std::to_string(spatial->size()) +
                                " vertices for a block of " + std::to_string(residual.cols() / 3));
  ByteWriter w;
  w.PutU8(static_cast<uint8_t>(bits));
  IntSignalBlock q(residual.rows(), residual.cols());
  ResidualEncoding out;
  if (reconstruct) out.reconstruction.resize(residual.rows(), residual.cols());
  for (int j = 0; j < 3; ++j) {
    ASSIGN_OR_RETURN(const FamcLiftQuantizer quant,
                     FamcLiftQuantizer::FitZeroOnGrid(ComponentValues(residual, j), bits));
    w.PutF64LE(quant.min());
    w.PutF64LE(quant.max());
    out.step += quant.step() * quant.step() / 3.0;
    const int32_t zero = quant.QuantizeValue(0.0);
    for (Eigen::Index r = 0; r < residual.rows(); ++r)
      for (Eigen::Index c = j; c < residual.cols(); c += 3) {
        const double x = residual(r, c);
        if (!std::isfinite(x))
          return InvalidArgumentError("lift residual: value (" + std::to_string(r) + ", " + std::to_string(c) +
                                      ") is not finite");
        const int32_t level = quant.QuantizeValue(x);
        if (reconstruct) out.reconstruction(r, c) = quant.DequantizeValue(level);
        q(r, c) = level - zero;
      }
  }
  out.step = std::sqrt(out.step);
  const Eigen::Index rows = residual.rows();
  if (consumed != nullptr) *consumed = SignalBlock();  // `residual` is gone from here on
  RETURN_IF_ERROR(ForwardLiftingInt(q));
  const std::vector<uint8_t> coded = EncodeCoefficients(q, LiftingBands(static_cast<int>(rows)), spatial);
  w.PutBytes(coded);
  out.bytes = w.Take();
  return out;
}

}  // namespace

StatusOr<ResidualEncoding> EncodeLiftResidual(const SignalBlock& residual, int bits, const CsrAdjacency* spatial) {
  return Encode(residual, bits, spatial, nullptr);
}

StatusOr<ResidualEncoding> EncodeLiftResidualInPlace(SignalBlock* residual, int bits, const CsrAdjacency* spatial) {
  return Encode(*residual, bits, spatial, residual);
}

}  // namespace famc
