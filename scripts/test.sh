#!/usr/bin/env bash
# The test command of the README (and of .ci/run): installs what is missing,
# fetches the data the integration tests read, builds the whole project with
# AddressSanitizer + UndefinedBehaviorSanitizer and runs every test through
# ctest, then the RD regression gate: configs/ci.json swept with the same
# (sanitized) famcbench and `famcbench check` against the committed
# results/reference/ci.json (bytes and distortion within the tolerances of
# results/reference/tolerances.json, both ways; BD-rates not lost). Then the
# fuzz smoke run: every libFuzzer target of fuzz/ for FAMC_FUZZ_SECONDS (20)
# seconds (scripts/fuzz.sh, clang build in build-fuzz/; a finding keeps its
# reproducer there and prints it). Any test failure, sanitizer report, gate
# failure or fuzz finding fails it (non-zero exit).
#
#   scripts/test.sh            build folder: build-asan/ (override: FAMC_TEST_BUILD_DIR)
#   FAMC_FUZZ_SECONDS=0        skips the fuzz smoke run (say so when you do)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_TEST_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${FAMC_JOBS:-2}"

"$ROOT/scripts/install-deps.sh" --fuzz
"$ROOT/scripts/fetch-data.sh"

# ccache, when the machine has it, makes a rebuild from a fresh clone cheap.
source "$ROOT/scripts/ccache.sh"
# -O1 keeps the sanitized suite fast enough; the sanitizers abort on the first report.
cmake -S "$ROOT" -B "$BUILD" "${LAUNCHER[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFAMC_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DFAMC_DATA_DIR="$ROOT/data" >/dev/null
cmake --build "$BUILD" -j"$JOBS"

export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd "$BUILD"
ctest --output-on-failure -j"$JOBS" --timeout 900

echo "== RD regression gate: configs/ci.json against results/reference/ci.json"
GATE="$(mktemp -d)"
trap 'rm -rf "$GATE"' EXIT
"$BUILD/bench/cli/famcbench" sweep "$ROOT/configs/ci.json" -o "$GATE/ci.json" --jobs "$JOBS" \
  --data-dir "$ROOT/data"
# Every coder of this build against its namesake in the reference (all
# +0.0 % when no stream changed): shown before the verdict, so a failing gate
# still logs by how much each coder gained or lost.
"$BUILD/bench/cli/famcbench" compare before="$ROOT/results/reference/ci.json" after="$GATE/ci.json"
"$BUILD/bench/cli/famcbench" check "$GATE/ci.json" --against "$ROOT/results/reference/ci.json" \
  --tolerances "$ROOT/results/reference/tolerances.json"

FUZZ_SECONDS="${FAMC_FUZZ_SECONDS:-20}"
if [ "$FUZZ_SECONDS" = 0 ]; then
  echo "== fuzz smoke run SKIPPED (FAMC_FUZZ_SECONDS=0)"
else
  echo "== fuzz smoke run: every target of fuzz/ for $FUZZ_SECONDS s (scripts/fuzz.sh)"
  FAMC_FUZZ_BUILD_DIR="${FAMC_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}" "$ROOT/scripts/fuzz.sh" all "$FUZZ_SECONDS"
fi
