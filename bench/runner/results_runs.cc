#include "bench/runner/results_runs.h"

#include <algorithm>
#include <filesystem>
#include <utility>

namespace famc {
namespace {

// Names go into curve labels ("NAME/label") and --against, so they are kept
// to characters that need no quoting in a shell, a table or a file name.
bool IsNameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
}

bool Contains(const std::vector<std::string>& items, const std::string& item) {
  return std::find(items.begin(), items.end(), item) != items.end();
}

StatusOr<ResultsInput> ParseInput(const std::string& word) {
  const size_t eq = word.find('=');
  // A '/' before the '=' makes the word a path ("dir/a=b.json", "./a=b.json").
  if (eq == std::string::npos || word.find('/') < eq) {
    const std::string stem = std::filesystem::path(word).stem().string();
    if (stem.empty())
      return InvalidArgumentError("results file \"" + word + "\": no file name to name it by; give NAME=" + word);
    return ResultsInput{stem, word, false};
  }
  ResultsInput in{word.substr(0, eq), word.substr(eq + 1), true};
  if (in.name.empty())
    return InvalidArgumentError("results file \"" + word + "\": '=' without a name before it (NAME=PATH)");
  if (in.path.empty())
    return InvalidArgumentError("results file \"" + word + "\": no file after \"" + in.name + "=\" (NAME=PATH)");
  if (!std::all_of(in.name.begin(), in.name.end(), IsNameChar))
    return InvalidArgumentError("results file \"" + word + "\": name \"" + in.name +
                                "\" may hold only letters, digits, '_', '.' and '-'");
  return in;
}

}  // namespace

StatusOr<std::vector<ResultsInput>> ParseResultsInputs(std::span<const std::string> words) {
  if (words.empty()) return InvalidArgumentError("no results file given");
  std::vector<ResultsInput> inputs;
  for (const std::string& word : words) {
    ASSIGN_OR_RETURN(ResultsInput in, ParseInput(word));
    for (const ResultsInput& have : inputs) {
      if (have.name != in.name) continue;
      const std::string hint = in.named && have.named ? "" : " (a plain path is named by its file stem)";
      return InvalidArgumentError("results files \"" + have.path + "\" and \"" + in.path + "\" have the same name \"" +
                                  in.name + "\"" + hint + "; give each its own: NAME=PATH");
    }
    inputs.push_back(std::move(in));
  }
  return inputs;
}

std::string ResultsRuns::CurveLabel(size_t run, std::string_view label) const {
  return runs.size() == 1 ? std::string(label) : runs[run].input.name + "/" + std::string(label);
}

size_t ResultsRuns::Find(std::string_view name) const {
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i].input.name == name) return i;
  return runs.size();
}

StatusOr<ResultsRuns> ReadResultsRuns(std::span<const ResultsInput> inputs) {
  if (inputs.empty()) return InvalidArgumentError("no results file given");
  ResultsRuns all;
  std::vector<ResultsTable> files;
  for (const ResultsInput& in : inputs) {
    ASSIGN_OR_RETURN(ResultsTable t, ReadResults(in.path));
    all.runs.push_back({in, t.labels});
    files.push_back(std::move(t));
  }
  if (files.size() == 1) {
    all.table = std::move(files[0]);
    return all;
  }
  ResultsTable& table = all.table;
  std::vector<size_t> first_run;  // per sequence of `table`: the run it came from first
  for (size_t r = 0; r < files.size(); ++r) {
    ResultsTable& t = files[r];
    table.source += (table.source.empty() ? "" : ", ") + inputs[r].name + "=" + inputs[r].path;
    for (size_t i = 0; i < t.sequences.size(); ++i) {
      const auto have = std::find(table.sequences.begin(), table.sequences.end(), t.sequences[i]);
      if (have == table.sequences.end()) {
        table.sequences.push_back(t.sequences[i]);
        table.input_sha256.push_back(t.input_sha256[i]);
        first_run.push_back(r);
        continue;
      }
      const size_t s = have - table.sequences.begin();
      const std::string& first = table.input_sha256[s];
      if (!first.empty() && !t.input_sha256[i].empty() && first != t.input_sha256[i])
        all.notes.push_back("sequence \"" + t.sequences[i] + "\": input_sha256 differs between " +
                            inputs[first_run[s]].name + " and " + inputs[r].name +
                            ": the runs measured different input data");
    }
    for (const std::string& l : t.labels) table.labels.push_back(all.CurveLabel(r, l));
    for (ResultPoint& p : t.points) {
      p.label = all.CurveLabel(r, p.label);
      p.source = inputs[r].name + "=" + p.source;  // the same file may be two runs
      table.points.push_back(std::move(p));
    }
    for (FailedResultPoint& p : t.failed) {
      p.label = all.CurveLabel(r, p.label);
      p.file = inputs[r].name + "=" + p.file;
      table.failed.push_back(std::move(p));
    }
  }
  // Distinct names make distinct "NAME/" prefixes; the check guards the
  // invariant CurvePoints relies on (one curve = one run).
  std::vector<std::string> seen;
  for (const std::string& l : table.labels) {
    if (Contains(seen, l)) return InternalError("results runs: curve label \"" + l + "\" twice");
    seen.push_back(l);
  }
  return all;
}

}  // namespace famc
