#include "codec/pipeline/stream_ids.h"

namespace famc {

const char* ChunkTypeName(ChunkType type) {
  switch (type) {
    case ChunkType::kConnectivity:
      return "connectivity";
    case ChunkType::kFrame0:
      return "frame0";
    case ChunkType::kGlobalMotion:
      return "global_motion";
    case ChunkType::kPartition:
      return "partition";
    case ChunkType::kAffine:
      return "affine";
    case ChunkType::kWeights:
      return "weights";
    case ChunkType::kResidual:
      return "residual";
    case ChunkType::kRawPositions:
      return "raw_positions";
    case ChunkType::kCoderData:
      return "coder_data";
  }
  return "unknown";
}

RateCategory ChunkRateCategory(ChunkType type) {
  switch (type) {
    case ChunkType::kConnectivity:
    case ChunkType::kFrame0:
      return RateCategory::kFrame0;
    case ChunkType::kGlobalMotion:
      return RateCategory::kGlobalMotion;
    case ChunkType::kPartition:
      return RateCategory::kPartition;
    case ChunkType::kAffine:
      return RateCategory::kAffine;
    case ChunkType::kWeights:
      return RateCategory::kWeights;
    case ChunkType::kResidual:
    case ChunkType::kRawPositions:
      return RateCategory::kResidual;
    case ChunkType::kCoderData:
      return RateCategory::kHeader;
  }
  return RateCategory::kHeader;
}

}  // namespace famc
