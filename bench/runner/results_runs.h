// Results files side by side: `famcbench compare before=old.json
// after=new.json` (issue 17). Each file is a run with a name; read together,
// the curves of one coder label in two runs are two curves, named
// "NAME/label", so the CI question "did my change to coder X gain or lose
// against yesterday's build of X?" is a BD-rate between namesakes
// (bench/runner/compare.h, CompareRuns).
//
// With one file nothing is renamed: labels, sources and outputs stay as
// ReadResults gives them. Reading goes through ReadResults (rd_table.h), so
// every check of a results file applies to each run.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/runner/rd_table.h"
#include "codec/core/status.h"

namespace famc {

// One results file of the command line.
struct ResultsInput {
  std::string name;    // unique among the inputs: 1 or more of [A-Za-z0-9_.-]
  std::string path;    // the file
  bool named = false;  // given as NAME=PATH; else the name is the file's stem
};

// The command-line words, each "NAME=PATH" or "PATH". A word is NAME=PATH
// when it has a '=' and no '/' before its first '=' (so "./a=b.json" is the
// path a=b.json); a plain path is named by its file name without the last
// extension ("results/reference/ci.json" -> "ci"). Refused (kInvalidArgument,
// naming the word): no word, "=PATH" (no name), "NAME=" (no file), a name
// with other characters, two inputs with one name (with the hint to name
// them). The same path under two names is fine (a file against itself).
StatusOr<std::vector<ResultsInput>> ParseResultsInputs(std::span<const std::string> words);

// One run: its input and its labels as in its file (config coder order).
struct ResultsRun {
  ResultsInput input;
  std::vector<std::string> labels;
};

// Several runs read as one table.
struct ResultsRuns {
  std::vector<ResultsRun> runs;  // in the order given
  // Every point of every run. With one run, that file as ReadResults reads
  // it; with several, labels are "NAME/label" (of the failed points too,
  // whose `file` is "NAME=PATH"), `source` lists "NAME=PATH"s,
  // `sequences` is the union in order of first appearance (its input_sha256
  // that of the first run having the sequence) and `anchor` is unset.
  ResultsTable table;
  // Findings about the inputs that are not errors: a sequence whose
  // input_sha256 differs between runs (their figures measure other data).
  std::vector<std::string> notes;

  // The label in `table` of `label` of run `run` ("NAME/label" with several
  // runs, else `label`).
  std::string CurveLabel(size_t run, std::string_view label) const;
  // The index of the run named `name`, or runs.size().
  size_t Find(std::string_view name) const;
};

// Reads every input (ReadResults: a missing file is kIoError, anything that is
// not a famcbench results file kInvalidArgument, both naming the file). Points
// of one identity in two runs are two points of two curves; within one file
// the identity stays unique.
StatusOr<ResultsRuns> ReadResultsRuns(std::span<const ResultsInput> inputs);

}  // namespace famc
