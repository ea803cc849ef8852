#include "codec/baselines/kg_pca_decoder.h"

#include <algorithm>
#include <cmath>

#include "codec/core/byte_io.h"

namespace famc {
namespace {

Status ReadStep(ByteReader& reader, const char* what, double* step) {
  RETURN_IF_ERROR(reader.GetF64LE(step));
  if (!std::isfinite(*step) || !(*step > 0))
    return reader.Error(std::string(what) + " " + std::to_string(*step) + " is not a finite step > 0");
  return Status::Ok();
}

// A u32 length and that many bytes; `last`: they must end the payload.
Status GetStream(ByteReader& reader, bool last, std::span<const uint8_t>* out) {
  uint32_t size = 0;
  RETURN_IF_ERROR(reader.GetU32LE(&size));
  RETURN_IF_ERROR(reader.GetSpan(size, out));
  if (last && !reader.AtEnd())
    return reader.Error(std::to_string(reader.remaining()) + " trailing bytes after the arithmetic stream");
  return Status::Ok();
}

}  // namespace

StatusOr<Animation> DecodeKgPca(const BaselineChunks& chunks, const KgPcaOptions& options) {
  RETURN_IF_ERROR(options.Validate());
  ASSIGN_OR_RETURN(TriangleMatrix triangles, DecodeBaselineConnectivity(chunks, "kg-pca"));
  const int f_count = chunks.num_frames, v_count = chunks.num_vertices;
  const int n = f_count - 1, d = 3 * v_count;

  // Frame 0.
  ByteReader reader(chunks.frame0, chunks.where_frame0);
  double origin[3], step_q = 0;
  for (double& o : origin) {
    RETURN_IF_ERROR(reader.GetF64LE(&o));
    if (!std::isfinite(o)) return reader.Error("frame-0 box corner is not finite");
  }
  RETURN_IF_ERROR(ReadStep(reader, "frame-0 step", &step_q));
  std::span<const uint8_t> body;
  RETURN_IF_ERROR(GetStream(reader, true, &body));
  RETURN_IF_ERROR(CheckCodedCount(d, body.size(), chunks.where_frame0, "frame-0 values"));
  // The values come from the stream size check above, so these allocations
  // are bounded by the bytes actually received.
  ASSIGN_OR_RETURN(const CsrAdjacency adjacency, BuildVertexAdjacency(triangles, v_count));
  std::vector<int64_t> k0(d);
  {
    ArithmeticDecoder dec(body, chunks.where_frame0);
    KgPcaContexts ctx;
    DecodeKgPcaSeries(dec, ctx, KgPcaContexts::kFrame0, k0);
    RETURN_IF_ERROR(dec.Finish());
  }
  if (!UndoMeshDeltas(k0, adjacency)) return CorruptStreamError(chunks.where_frame0 + ": a frame-0 level exceeds 2^30");

  // The residual chunk's header and sizes, all checked before any allocation
  // of F's size.
  double step_c = 0;
  uint32_t r = 0;
  uint8_t order = 0, mean_mode = 0;
  std::span<const uint8_t> mean_bytes, comp_bytes;
  if (n > 0) {
    ByteReader res(chunks.residual, chunks.where_residual);
    RETURN_IF_ERROR(ReadStep(res, "coefficient step", &step_c));
    RETURN_IF_ERROR(res.GetU32LE(&r));
    if (r > static_cast<uint32_t>(std::min(n, d)))
      return res.Error("component count " + std::to_string(r) +
                       " above min(F−1, 3V) = " + std::to_string(std::min(n, d)));
    RETURN_IF_ERROR(res.GetU8(&order));
    if (order > kKgPcaMaxOrder) return res.Error("LPC order " + std::to_string(order) + " above 8");
    RETURN_IF_ERROR(res.GetU8(&mean_mode));
    if (mean_mode > 1) return res.Error("unknown mean mode " + std::to_string(mean_mode));
    RETURN_IF_ERROR(GetStream(res, false, &mean_bytes));
    RETURN_IF_ERROR(GetStream(res, true, &comp_bytes));
    RETURN_IF_ERROR(CheckCodedCount(d, mean_bytes.size(), chunks.where_residual, "mean values"));
    RETURN_IF_ERROR(CheckCodedCount(int64_t{r} * (d + n + order + 1), comp_bytes.size(), chunks.where_residual,
                                    "component values"));
  }

  Animation out(f_count, v_count);
  double* x0 = out.frame(0).data();
  for (int j = 0; j < d; ++j) x0[j] = KgPcaSample(origin[j % 3], k0[j], step_q);
  if (n > 0) {
    const double step_m = KgPcaMeanStep(step_c, n);
    std::vector<int64_t> k(d);
    {
      ArithmeticDecoder dec(mean_bytes, chunks.where_residual + " (mean)");
      KgPcaContexts ctx;
      DecodeKgPcaSeries(dec, ctx, KgPcaContexts::kMean, k);
      RETURN_IF_ERROR(dec.Finish());
    }
    if (mean_mode == 0 && !UndoMeshDeltas(k, adjacency))
      return CorruptStreamError(chunks.where_residual + ": a mean-shape level exceeds 2^30");
    std::vector<double> mean_hat(d);
    for (int j = 0; j < d; ++j) mean_hat[j] = KgPcaSample(mean_mode == 0 ? origin[j % 3] : x0[j], k[j], step_m);

    // r·(D + N) was checked against the component stream's size above.
    std::vector<double> basis(static_cast<size_t>(r) * d), coefs(static_cast<size_t>(r) * n);
    ArithmeticDecoder dec(comp_bytes, chunks.where_residual + " (components)");
    KgPcaContexts ctx;
    // Only components need it (r = 0 codes no coefficient series at all).
    std::vector<int64_t> levels(r > 0 ? std::max(d, n) : 0);
    std::vector<int32_t> lpc(order);
    int64_t g = 0;
    for (uint32_t i = 0; i < r; ++i) {
      g += DecodeSigned(dec, ctx.step, KgPcaUeg(0));
      if (std::abs(g) > kKgPcaMaxStepIndex) {
        dec.ReportCorrupt("kg-pca: basis step index outside [-800, 800]");
        g = 0;
      }
      for (int32_t& a : lpc) {
        a = DecodeSigned(dec, ctx.lpc, KgPcaUeg(8));
        if (std::abs(int64_t{a}) > kKgPcaMaxLpc) {
          dec.ReportCorrupt("kg-pca: LPC coefficient above 16 in magnitude");
          a = 0;
        }
      }
      const int c = static_cast<int>(i);
      const double step = KgPcaBasisStep(static_cast<int>(g));
      const bool differenced = dec.DecodeBin(ctx.basis_delta);
      const std::span<int64_t> basis_levels = std::span(levels).first(d);
      DecodeKgPcaSeries(dec, ctx, KgPcaKind(differenced ? KgPcaContexts::kBasisDelta : KgPcaContexts::kBasis, c),
                        basis_levels);
      if (differenced && !UndoMeshDeltas(basis_levels, adjacency))
        dec.ReportCorrupt("kg-pca: a basis level exceeds 2^30");
      for (int j = 0; j < d; ++j) basis[static_cast<size_t>(i) * d + j] = KgPcaSample(0.0, levels[j], step);
      DecodeKgPcaSeries(dec, ctx, KgPcaKind(KgPcaContexts::kCoef, c), std::span(levels).first(n));
      double* hat = coefs.data() + static_cast<size_t>(i) * n;
      for (int t = 0; t < n; ++t) hat[t] = KgPcaSample(KgPcaPredict(hat, t, lpc), levels[t], step_c);
      // A hostile stream fails at the latest here, before more work.
      if (dec.overrun() || dec.corrupt()) break;
    }
    RETURN_IF_ERROR(dec.Finish());
    KgPcaReconstruct(mean_hat, basis, coefs, n, d, static_cast<int>(r), out.mutable_positions().row(1).data());
  }
  if (!out.positions().allFinite())
    return CorruptStreamError(chunks.where_residual + ": decoded positions are not finite");
  out.set_triangles(std::move(triangles));
  out.mutable_metadata().fps = chunks.fps;
  return out;
}

}  // namespace famc
