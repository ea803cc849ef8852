#include "codec/pipeline/coder.h"

namespace famc {

Status UnknownParamError(const std::string& coder, std::string_view key, const std::vector<ParamInfo>& params) {
  std::string known;
  for (const auto& p : params) known += (known.empty() ? "" : ", ") + p.key;
  return InvalidArgumentError("coder '" + coder + "': unknown parameter '" + std::string(key) + "' (" +
                              (known.empty() ? "this coder has no parameters" : "known parameters: " + known) + ")");
}

std::string Coder::Descriptor() const {
  std::string d = name();
  const auto values = Values();
  for (size_t i = 0; i < values.size(); ++i) d += (i == 0 ? ":" : ",") + values[i].key + "=" + values[i].value;
  return d;
}

}  // namespace famc
