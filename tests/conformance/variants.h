// The settings beyond a coder's TestSettings() that the conformance suite and
// the golden streams cover: one variant per non-default value of every enum
// parameter added after streams were written (ParamInfo::recorded_only_when_set,
// e.g. the FAMC coders' motion=rdo, pca's prediction=levels), labelled
// "<coder>-<value>" ("pca-rdo", "pca-levels"). A parameter of that kind added
// later is covered without editing any test.
#pragma once

#include <string>
#include <vector>

#include "codec/pipeline/coder.h"

namespace famc::testing {

struct CoderVariant {
  std::string suffix;  // "-rdo"
  std::string key;     // "motion"
  std::string value;   // "rdo"
};

// The motion parameter's variants come first (the order of the streams and
// seeds written before other variants existed), then the others in
// parameter order.
inline std::vector<CoderVariant> CoderVariants(const Coder& coder) {
  std::vector<CoderVariant> out;
  for (const bool motion : {true, false})
    for (const ParamInfo& p : coder.Params()) {
      if (p.kind != ParamKind::kEnum || !p.recorded_only_when_set || (p.key == "motion") != motion) continue;
      for (const EnumName& e : p.enum_names)
        if (e.code != static_cast<int>(p.default_value.number)) out.push_back({"-" + e.name, p.key, e.name});
    }
  return out;
}

}  // namespace famc::testing
