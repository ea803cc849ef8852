// JSON text in and out: the one reader and the one writer of JSON text for
// every file famcbench reads or writes (sweep configs, results files,
// tolerances, the CLI's --json output). Limits and messages are documented in
// configs/README.md and docs/hostile_input.md ("JSON input").
//
// Reading is hardened against hostile input. The text is parsed by
// nlohmann's iterative SAX parser into a DOM built here, so no recursion
// ever depends on the input, and it is refused, with a message naming the
// source, the line, column and byte, and the JSON key path
// ("cfg.json: line 3, column 3 (byte 58): coders[0].params.qCoord: ..."), when
//   - containers nest deeper than kMaxJsonDepth (checked as each '[' or '{'
//     is read, before anything deeper is built);
//   - an object repeats a key (the message names the line of the first);
//   - a number does not fit: a float beyond ±1.8e308 (1e400), an integer
//     literal outside [-2^63, 2^64 - 1];
//   - the text is not JSON (syntax, ill-formed UTF-8 in a string, text after
//     the value).
// Semantic checks (types, ranges, known keys) belong to each file's reader,
// which names the key path of what it refuses.
//
// Writing never throws on a string that is not valid UTF-8 (a file name in
// provenance, a source path in `info --json`): each invalid byte is written
// as U+FFFD (nlohmann's error_handler_t::replace).
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "bench/runner/figures_json.h"
#include "codec/core/status.h"

namespace famc {

// Deepest nesting of arrays and objects accepted: `{}` and `[]` are depth 1,
// `{"a": [1]}` depth 2. The committed configs need 5 levels and results
// files 6 (the config they embed, one level down); 64 leaves room and keeps
// every recursive walk of the DOM (copy, compare, dump, destroy) shallow.
inline constexpr int kMaxJsonDepth = 64;

// Parses `text` (one JSON value; whitespace only after it). Errors are
// kInvalidArgument, each message starts with `source` (see the file comment).
StatusOr<FiguresJson> ParseJsonText(std::string_view text, const std::string& source);

// Reads the file at `path` and parses it (errors start with `path`).
StatusOr<FiguresJson> ReadJsonFile(const std::string& path);

// The JSON text of `json`: compact when indent < 0, else `indent` spaces per
// level. Bytes of strings that are not valid UTF-8 become U+FFFD.
std::string JsonText(const FiguresJson& json, int indent = -1);
std::string JsonText(const nlohmann::json& json, int indent = -1);

}  // namespace famc
