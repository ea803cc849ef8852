// Target `partition`: a motion partition file as `--partition` reads it
// (codec/io/partition_file.h). The first byte picks the vertex count the file
// must match (1..256).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "codec/io/partition_file.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int num_vertices = 1 + data[0];
  famc::fuzz::WriteScratchFile("partition.txt", std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  (void)famc::ReadPartitionFile(famc::fuzz::ScratchDir() + "/partition.txt", num_vertices);
  return 0;
}
