#!/usr/bin/env bash
# Writes the committed seed corpora of the fuzz targets, fuzz/corpus/TARGET/,
# and the stream dictionary fuzz/dict/stream.dict (docs/fuzzing.md), from
# real encodes of the conformance clip by every registered coder, the
# project's own writers and a real (tiny) sweep. Run it when a coder is added
# or a format changes; scripts/fuzz.sh refuses a coder without a corpus.
#
#   scripts/make-fuzz-corpus.sh     build folder: build/ (override: FAMC_BUILD_DIR)
#
# The new corpus is assembled in a temporary folder and swapped in only when
# every part was written.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_BUILD_DIR:-$ROOT/build}"
JOBS="${FAMC_JOBS:-2}"

"$ROOT/scripts/install-deps.sh" >&2
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$BUILD" -j"$JOBS" --target famc_make_fuzz_seeds famcbench >&2

WORK="$(mktemp -d "$ROOT/fuzz/.corpus-new.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
"$BUILD/fuzz/famc_make_fuzz_seeds" "$WORK/out"

# glTF: a real skinned file with its buffer inline (Debian's assimp-testmodels,
# installed by install-deps.sh); the target refuses external files.
cp /usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf "$WORK/out/gltf/"
# Configs: the project's own, and the tiny sweep's.
mkdir -p "$WORK/out/config" "$WORK/out/results"
cp "$ROOT"/configs/*.json "$WORK/out/config/"
cp "$WORK/out/sweep/tiny.json" "$WORK/out/config/tiny.json"
# Results: a real sweep of the tiny config (a few points of two coders).
(cd "$WORK/out/sweep" && "$BUILD/bench/cli/famcbench" sweep tiny.json -o "$WORK/out/results/tiny.json" --jobs 1 >&2)
rm -rf "$WORK/out/sweep"

mv "$WORK/out/dict/stream.dict" "$ROOT/fuzz/dict/.stream.dict.new"
rm -rf "$WORK/out/dict"
chmod -R u=rwX,go=rX "$WORK/out"
rm -rf "$ROOT/fuzz/corpus.old"
[ -d "$ROOT/fuzz/corpus" ] && mv "$ROOT/fuzz/corpus" "$ROOT/fuzz/corpus.old"
mv "$WORK/out" "$ROOT/fuzz/corpus"
mv "$ROOT/fuzz/dict/.stream.dict.new" "$ROOT/fuzz/dict/stream.dict"
rm -rf "$ROOT/fuzz/corpus.old"
echo "make-fuzz-corpus: wrote fuzz/corpus ($(find "$ROOT/fuzz/corpus" -type f | wc -l) files," \
  "$(du -sk "$ROOT/fuzz/corpus" | cut -f1) KiB) and fuzz/dict/stream.dict"
