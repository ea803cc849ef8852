// The inputs of a sweep (sweep.h): where a config's sequence is read from,
// the sequence as its points see it (frame range applied, its fps), and
// the hash that ties a results file to that input.
#pragma once

#include <cstddef>
#include <string>

#include "bench/runner/config.h"
#include "bench/runner/results.h"
#include "codec/core/status.h"
#include "codec/mesh/animation.h"

namespace famc {

// SHA-256 of F x V x 3 float64 little-endian positions (frame-major, Animation
// layout), then T x 3 int32 little-endian triangles: the input_sha256 of a sequence.
std::string InputSha256(const Animation& animation);

// The file or folder of a sequence: `path` as given, or for a `data` name the
// folder <data_dir>/<data>, or the only .md2/.pc2/.mdd file in it when the
// folder holds no .obj files (faerie/faerie.md2).
StatusOr<std::string> ResolveSequencePath(const SequenceSpec& spec, const std::string& data_dir);

struct LoadedSequence {
  Animation animation;    // frame range applied, fps = the sequence's (SequenceSpec::fps, else the config's), validated
  SequenceResult result;  // its entry in the results file (input_sha256 of `animation`)
};

// Reads config.sequences[index] (ResolveSequencePath under `data_dir`).
// Errors start with `config_path` and the sequence's place in the config;
// a coded stream or a frame range beyond the file is InvalidArgument.
StatusOr<LoadedSequence> LoadSequence(const SweepConfig& config, size_t index, const std::string& config_path,
                                      const std::string& data_dir);

}  // namespace famc
