// Helpers shared by the famcbench subcommands: the input flags every reading
// command has, loading any input (a .famc is decoded), and printing figures.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "bench/runner/figures_json.h"
#include "codec/core/status.h"
#include "codec/io/animation_io.h"
#include "codec/mesh/animation.h"
#include "codec/pipeline/coder.h"

namespace famc::cli {

// Flags of every command that reads an animation.
struct InputFlags {
  std::string mesh;                  // companion OBJ with the triangles of a PC2/MDD input
  bool mdd_skip_rest_block = false;  // accept an MDD with the old extra rest-pose block
  DecodeLimits limits;               // a .famc input's decoded-size limit (AddDecodeLimitFlag)
};

// Adds --mesh and --mdd-skip-rest-block to `cmd`, bound to `flags` (which
// must outlive the parse).
void AddInputFlags(CLI::App* cmd, InputFlags* flags);

// Adds --remove-stale (WriteOptions::remove_stale) to a command that writes
// an animation; `options` must outlive the parse.
void AddWriteFlags(CLI::App* cmd, WriteOptions* options);

// Adds --max-vertex-frames (DecodeLimits::max_vertex_frames) to a command
// that decodes a .famc file, bound to `limits` (which must outlive the parse).
void AddDecodeLimitFlag(CLI::App* cmd, DecodeLimits* limits);

// Reads `path` with ReadAnimation, or, for a .famc stream, decodes it within
// flags.limits (then --mesh is refused: a stream carries its own triangles).
// Errors name the file.
StatusOr<Animation> LoadAnimation(const std::string& path, const InputFlags& flags);

// The format name of `path` ("obj", "pc2", ...) for the figures.
std::string FormatName(const std::string& path);

// Prints `figures` to stdout: pretty JSON, or FiguresText lines.
void PrintFigures(const FiguresJson& figures, bool as_json);

// Help text listing every registered coder with its parameters (key, unit,
// default, range, help), for --coder / --set.
std::string CoderHelp();

// Runs `body`; returns 0 on OK, else ReportError's exit status.
int RunCommand(const std::function<Status()>& body);

}  // namespace famc::cli
