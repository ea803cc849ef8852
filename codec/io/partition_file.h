// The reference software's motion-partition file (`--partition`).
#pragma once

#include <string>

#include "codec/core/status.h"
#include "codec/mesh/partition.h"

namespace famc {

// The reference software's partition file: one cluster id per line, one line
// per vertex (blank lines and a final newline are tolerated only at the end).
// Ids may be any non-negative integers below the vertex count (so a
// hostile id cannot make us allocate); they are renumbered compactly in order
// of first vertex. Errors name the file and the line (wrong count,
// non-integer, negative).
StatusOr<Partition> ReadPartitionFile(const std::string& path, int num_vertices);
// Writes the same format atomically (one id per line, '\n').
Status WritePartitionFile(const Partition& partition, const std::string& path);

}  // namespace famc
