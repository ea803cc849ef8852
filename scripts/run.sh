#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds famcbench
# (Release), obtains the sequences, prints `famcbench info` for each and runs
# an encode -> bytes -> decode -> metrics round trip with the `none` coder.
# (The runner issue turns this into the paper's RD sweep.)
#
#   scripts/run.sh             build folder: build/ (override: FAMC_BUILD_DIR)
#                              outputs: build/run/ (override: FAMC_RUN_DIR)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_BUILD_DIR:-$ROOT/build}"
OUT="${FAMC_RUN_DIR:-$BUILD/run}"
JOBS="${FAMC_JOBS:-2}"

"$ROOT/scripts/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DFAMC_DATA_DIR="$ROOT/data" >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target famcbench
"$ROOT/scripts/fetch-data.sh"

FAMC="$BUILD/bench/cli/famcbench"
mkdir -p "$OUT"
for seq in chicken cow dance horse-gallop crane faerie/faerie.md2; do
  echo "== famcbench info data/$seq"
  "$FAMC" info "$ROOT/data/$seq"
done

echo "== round trip with the none coder on cow"
"$FAMC" encode "$ROOT/data/cow" -o "$OUT/cow.none.famc" --coder none
"$FAMC" info "$OUT/cow.none.famc"
"$FAMC" decode "$OUT/cow.none.famc" -o "$OUT/cow.none.decoded.pc2"
"$FAMC" metrics "$ROOT/data/cow" "$OUT/cow.none.famc" --json > "$OUT/cow.none.metrics.json"
"$FAMC" metrics "$ROOT/data/cow" "$OUT/cow.none.decoded.pc2"
echo "run: outputs in $OUT"
