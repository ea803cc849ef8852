// Target `payload`: a control byte, then a .famc stream whose CRCs the harness
// recomputes before decoding, so that mutations of a chunk's payload reach the
// coder's parsers instead of stopping at the CRC check.
//
// Control byte: bit 0 asks for an I/P-only partial decode, bits 1-3 for the
// first n spatial layers (0: all), as `famcbench decode --ld-layers/--ld-ip-only`.
//
// Environment:
//   FAMC_FUZZ_CODER=NAME   only streams of that registered coder are decoded
//                          (scripts/fuzz.sh runs one such target per coder:
//                          payload-NAME, with that coder's seed corpus)
//   FAMC_FUZZ_LIST_CODERS=1  print the registered coders' names and exit
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "codec/pipeline/container.h"
#include "codec/pipeline/pipeline.h"
#include "codec/pipeline/registry.h"
#include "fuzz/fuzz_util.h"

namespace {

std::optional<famc::CoderId> g_pinned;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const auto& registry = famc::CoderRegistry::Builtin();
  if (std::getenv("FAMC_FUZZ_LIST_CODERS") != nullptr) {
    for (const std::string& name : registry.StreamCoderNames()) std::printf("%s\n", name.c_str());
    std::exit(0);
  }
  if (const char* name = std::getenv("FAMC_FUZZ_CODER"); name != nullptr && *name != '\0') {
    auto coder = registry.Create(name);
    if (!coder.ok()) {
      std::fprintf(stderr, "fuzz_payload: FAMC_FUZZ_CODER: %s\n", coder.status().ToString().c_str());
      std::exit(2);
    }
    g_pinned = (*coder)->id();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  famc::DecodeInputs inputs = famc::fuzz::FuzzDecodeInputs();
  inputs.partial.ld_ip_only = (data[0] & 1) != 0;
  if (const int layers = (data[0] >> 1) & 7; layers != 0) inputs.partial.ld_layers = layers;

  std::vector<uint8_t> stream(data + 1, data + size);
  famc::RefreshStreamCrcs(stream);
  if (g_pinned) {
    auto parsed = famc::ParseStream(stream, "fuzz.famc");
    if (!parsed.ok() || parsed->header.coder_id != *g_pinned) return -1;  // not this target's coder: not kept
  }
  (void)famc::Decode(stream, "fuzz.famc", famc::CoderRegistry::Builtin(), inputs);
  return 0;
}
