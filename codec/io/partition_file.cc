#include "codec/io/partition_file.h"

#include <charconv>
#include <cstring>
#include <limits>
#include <vector>

#include "codec/core/file_io.h"

namespace famc {

StatusOr<Partition> ReadPartitionFile(const std::string& path, int num_vertices) {
  if (num_vertices <= 0) {
    return InvalidArgumentError(path + ": num_vertices " + std::to_string(num_vertices) + " must be > 0");
  }
  // One pass over the bytes; line numbers count every line, blank or not,
  // so they match what an editor shows.
  ASSIGN_OR_RETURN(const auto bytes, ReadFileBytes(path));
  const char* p = reinterpret_cast<const char*>(bytes.data());
  const char* end = p + bytes.size();
  std::vector<int32_t> labels;
  labels.reserve(static_cast<size_t>(num_vertices));
  int line = 0;
  int first_blank = 0;  // a blank line is fine only if nothing follows it
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (eol == nullptr) eol = end;
    const char* b = p;
    const char* e = eol;
    while (b < e && (*b == ' ' || *b == '\t')) ++b;
    while (e > b && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) --e;
    p = eol < end ? eol + 1 : end;
    if (b == e) {
      if (first_blank == 0) first_blank = line;
      continue;
    }
    const std::string where = path + ": line " + std::to_string(line);
    if (first_blank != 0) {
      return CorruptStreamError(path + ": line " + std::to_string(first_blank) +
                                ": blank line before the end of the file");
    }
    int64_t value = 0;
    const auto [next, ec] = std::from_chars(b, e, value);
    if (ec != std::errc() || next != e) {
      return CorruptStreamError(where + ": '" + std::string(b, e) + "' is not an integer cluster id");
    }
    if (value < 0) {
      return CorruptStreamError(where + ": negative cluster id " + std::to_string(value));
    }
    if (value > std::numeric_limits<int32_t>::max() || value >= num_vertices) {
      return CorruptStreamError(where + ": cluster id " + std::to_string(value) + " is not below the vertex count " +
                                std::to_string(num_vertices));
    }
    if (static_cast<int>(labels.size()) == num_vertices) {
      return CorruptStreamError(where + ": more ids than the " + std::to_string(num_vertices) + " vertices");
    }
    labels.push_back(static_cast<int32_t>(value));
  }
  if (static_cast<int>(labels.size()) != num_vertices) {
    return CorruptStreamError(path + ": line " + std::to_string(labels.size() + 1) + ": file ends after " +
                              std::to_string(labels.size()) + " ids, expected " + std::to_string(num_vertices) +
                              " (one per vertex)");
  }
  auto partition = MakePartition(labels);
  if (!partition.ok()) return partition.status().WithPrefix(path);
  return partition;
}

Status WritePartitionFile(const Partition& partition, const std::string& path) {
  RETURN_IF_ERROR(partition.Validate(path));
  std::string text;
  text.reserve(static_cast<size_t>(partition.num_vertices()) * 4);
  for (int32_t k : partition.cluster_of_vertex) {
    text += std::to_string(k);
    text += '\n';
  }
  return WriteFileAtomic(path, text);
}

}  // namespace famc
