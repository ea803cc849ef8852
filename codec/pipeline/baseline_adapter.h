// Where the baselines (codec/baselines) meet the container: they hand over
// plain payloads (baselines/baseline_stream.h), so that famc_baselines needs
// nothing of famc_pipeline; these functions turn those into chunks and back.
#pragma once

#include "codec/baselines/baseline_stream.h"
#include "codec/pipeline/coder.h"
#include "codec/pipeline/container.h"

namespace famc {

// The connectivity, frame-0 and (F > 1) residual chunks of an encoding.
StatusOr<EncoderOutput> BaselineOutput(StatusOr<BaselineEncoded> encoded);
// The same chunks of a parsed stream, checked (no other chunk; the residual
// present exactly when F > 1).
StatusOr<BaselineChunks> BaselineInput(const ParsedStream& stream);

// A baseline coder from its definition and its plain-type encode/decode.
template <class Options>
std::unique_ptr<Coder> MakeBaselineCoder(CoderDefinition<Options> def,
                                         StatusOr<BaselineEncoded> (*encode)(const Animation&, const Options&),
                                         StatusOr<Animation> (*decode)(const BaselineChunks&, const Options&)) {
  def.encode = [encode](const Animation& a, const Options& o, const EncodeInputs&) {
    return BaselineOutput(encode(a, o));
  };
  def.decode = [decode](const ParsedStream& s, const Options& o) -> StatusOr<Animation> {
    ASSIGN_OR_RETURN(const BaselineChunks c, BaselineInput(s));
    return decode(c, o);
  };
  return MakeCoder(std::move(def));
}

}  // namespace famc
