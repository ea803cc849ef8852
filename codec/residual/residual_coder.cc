#include "codec/residual/residual_coder.h"

namespace famc {

StatusOr<ResidualEncoder::CodedOrShortfall> ResidualEncoder::EncodeAt(const ResidualContext& ctx, int qat,
                                                                      MotionCandidates& motion) const {
  ASSIGN_OR_RETURN(ResidualChoice choice, Encode(ctx, qat, motion));
  return CodedOrShortfall(std::move(choice));
}

StatusOr<ResidualChoice> QuantizedResidualEncoder::Encode(const ResidualContext& ctx, int qat_option,
                                                          MotionCandidates& motion) const {
  const int qat = qat_option != 0 ? qat_option : MatchedQat();
  ASSIGN_OR_RETURN(MotionCandidate * candidate, motion.At(qat));
  ResidualChoice choice;
  choice.qat = qat;
  if (ctx.num_frames > 1) {
    if (ctx.reconstruction) {
      ASSIGN_OR_RETURN(choice.encoding, EncodeBlock(candidate->residual, ctx));
    } else {
      ASSIGN_OR_RETURN(choice.encoding, EncodeBlockInPlace(candidate->residual, ctx));
      candidate->residual = SignalBlock();  // nothing reads what the coder left of it
    }
  }
  return choice;
}

}  // namespace famc
