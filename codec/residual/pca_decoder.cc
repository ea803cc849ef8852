#include "codec/residual/pca_decoder.h"

#include <algorithm>
#include <vector>

#include "codec/core/byte_io.h"
#include "codec/entropy/arithmetic_decoder.h"
#include "codec/signal/coefficient_coding.h"

namespace famc {
namespace {

// Where the arithmetic decoder is, for error messages (offset in the payload).
std::string Where(const ArithmeticDecoder& dec, int k, int i) {
  return ": cluster " + std::to_string(k) + (i >= 0 ? ", component " + std::to_string(i) : std::string()) +
         " (near byte " + std::to_string(kPcaHeaderBytes + dec.bytes_read()) + ")";
}

// Decodes one level array into `levels` (sized by the caller).
void DecodeLevels(ArithmeticDecoder& dec, PcaContexts& ctx, int kind, int component, int rice,
                  std::vector<int32_t>& levels) {
  const UegConfig cfg = RiceLevelConfig(rice);
  for (size_t j = 0; j < levels.size(); ++j) {
    levels[j] = DecodeSigned(dec, PcaLevelContext(ctx, kind, component, rice, levels, j), cfg);
    if (dec.overrun()) return;  // a cut stream: stop early, Finish() reports it
  }
}

}  // namespace

StatusOr<SignalBlock> DecodePcaResidual(std::span<const uint8_t> bytes, int rows, int cols,
                                        std::span<const int32_t> cluster_of_vertex, int num_clusters,
                                        const std::string& name, const CsrAdjacency* adjacency) {
  if (rows < 1) return InvalidArgumentError(name + ": pca residual: " + std::to_string(rows) + " rows, need >= 1");
  ASSIGN_OR_RETURN(const std::vector<std::vector<int>> columns,
                   PcaClusterColumns(cluster_of_vertex, num_clusters, cols, name + ": pca residual"));
  ByteReader r(bytes, name);
  uint8_t version = 0;
  uint32_t length = 0;
  RETURN_IF_ERROR(r.GetU8(&version));
  if (version != kPcaFormatVersion && version != kPcaPredictedFormatVersion)
    return CorruptStreamError(name + ": byte 0: pca residual version " + std::to_string(version) + ", expected " +
                              std::to_string(kPcaFormatVersion) + " or " + std::to_string(kPcaPredictedFormatVersion));
  const bool predicted = version == kPcaPredictedFormatVersion;
  std::vector<PcaEarlierNeighbours> neighbours;
  if (predicted && adjacency != nullptr) {
    ASSIGN_OR_RETURN(neighbours, PcaClusterNeighbours(columns, *adjacency, name + ": pca residual"));
  }
  RETURN_IF_ERROR(r.GetU32LE(&length));
  if (length != r.remaining())
    return CorruptStreamError(name + ": byte 1: pca residual announces " + std::to_string(length) + " coded bytes, " +
                              std::to_string(r.remaining()) + " follow (truncated or padded)");
  // Counts, steps and splits are checked as they arrive, before anything is
  // allocated from them: a hostile count is bounded by min(3V_k, N).
  ArithmeticDecoder dec(bytes.subspan(kPcaHeaderBytes), name);
  PcaContexts ctx;
  const UegConfig side = PcaSideConfig();
  int64_t prev_eigen = kPcaInitialEigenStep, prev_coef = kPcaInitialCoefStep;
  std::vector<PcaClusterCode> codes(static_cast<size_t>(num_clusters));
  // Levels the components declared so far hold, each at least one bin.
  int64_t levels = 0;
  for (int k = 0; k < num_clusters && !dec.overrun(); ++k) {
    const size_t dim = columns[static_cast<size_t>(k)].size();
    const uint32_t count = DecodeUeg(dec, ctx.count, side);
    const size_t max_count = std::min(dim, static_cast<size_t>(rows));
    if (dec.overrun()) break;
    if (count > max_count)
      return CorruptStreamError(name + Where(dec, k, -1) + ": " + std::to_string(count) +
                                " components, more than min(3V_k, N) = " + std::to_string(max_count));
    levels += int64_t{count} * static_cast<int64_t>(dim + static_cast<size_t>(rows));
    RETURN_IF_ERROR(CheckCodedCount(levels, bytes.size() - kPcaHeaderBytes, name + Where(dec, k, -1),
                                    "levels (" + std::to_string(count) + " components of " + std::to_string(dim) +
                                        " + " + std::to_string(rows) + ", with the clusters before)"));
    PcaClusterCode& code = codes[static_cast<size_t>(k)];
    code.components.resize(count);
    for (int i = 0; i < static_cast<int>(count) && !dec.overrun(); ++i) {
      PcaComponentCode& c = code.components[static_cast<size_t>(i)];
      const int64_t eigen = prev_eigen + DecodeSigned(dec, ctx.step, side);
      const int64_t coef = prev_coef + DecodeSigned(dec, ctx.step, side);
      if (!PcaStepIndexValid(eigen) || !PcaStepIndexValid(coef))
        return CorruptStreamError(name + Where(dec, k, i) + ": step index (" + std::to_string(eigen) + ", " +
                                  std::to_string(coef) + ") outside [" + std::to_string(kPcaMinStepIndex) + ", " +
                                  std::to_string(kPcaMaxStepIndex) + "]");
      const uint32_t eigen_rice = DecodeUeg(dec, ctx.rice, side), coef_rice = DecodeUeg(dec, ctx.rice, side);
      if (eigen_rice > kPcaMaxRiceBits || coef_rice > kPcaMaxRiceBits)
        return CorruptStreamError(name + Where(dec, k, i) + ": Rice split above " + std::to_string(kPcaMaxRiceBits));
      c.eigen_step = static_cast<int>(eigen);
      c.coef_step = static_cast<int>(coef);
      c.eigen_rice = static_cast<int>(eigen_rice);
      c.coef_rice = static_cast<int>(coef_rice);
      prev_eigen = eigen;
      prev_coef = coef;
      if (predicted) {
        const uint32_t eigen_predictor = DecodeUeg(dec, ctx.predictor, side);
        const uint32_t coef_predictor = DecodeUeg(dec, ctx.predictor, side);
        if (dec.overrun()) break;
        if (eigen_predictor > kPcaMaxEigenPredictor || coef_predictor > kPcaMaxCoefPredictor)
          return CorruptStreamError(name + Where(dec, k, i) + ": predictor orders (" + std::to_string(eigen_predictor) +
                                    ", " + std::to_string(coef_predictor) + ") above (" +
                                    std::to_string(kPcaMaxEigenPredictor) + ", " +
                                    std::to_string(kPcaMaxCoefPredictor) + ")");
        c.eigen_predictor = static_cast<int>(eigen_predictor);
        c.coef_predictor = static_cast<int>(coef_predictor);
      }
      c.eigen_levels.resize(dim);
      c.coef_levels.resize(static_cast<size_t>(rows));
      DecodeLevels(dec, ctx, 0, i, c.eigen_rice, c.eigen_levels);
      DecodeLevels(dec, ctx, 1, i, c.coef_rice, c.coef_levels);
      if (predicted && !dec.overrun()) {
        if (c.eigen_predictor == 2 && neighbours.empty())
          return CorruptStreamError(name + Where(dec, k, i) +
                                    ": the eigenvector's neighbour predictor without the mesh adjacency");
        if (!PcaUndoEigenPrediction(c.eigen_levels, c.eigen_predictor,
                                    neighbours.empty() ? nullptr : &neighbours[static_cast<size_t>(k)]) ||
            !PcaUndoCoefPrediction(c.coef_levels, c.coef_predictor))
          return CorruptStreamError(name + Where(dec, k, i) + ": a predicted level leaves int32");
      }
    }
  }
  RETURN_IF_ERROR(dec.Finish());
  // Reconstruct only a fully valid stream; clusters own disjoint columns, so
  // the parallel loop writes each value once and the result is the encoder's.
  SignalBlock out(rows, cols);
  bool finite = true;
#pragma omp parallel for schedule(dynamic) reduction(&& : finite)
  for (int k = 0; k < num_clusters; ++k)
    finite = ReconstructPcaCluster(codes[static_cast<size_t>(k)], columns[static_cast<size_t>(k)], &out) && finite;
  if (!finite) return CorruptStreamError(name + ": pca residual: reconstruction is not finite");
  return out;
}

}  // namespace famc
