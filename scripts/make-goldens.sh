#!/usr/bin/env bash
# Regenerates the golden streams of the current format version
# (tests/golden/v<N>/: one .famc per registered coder and manifest.json;
# tests/conformance/golden.h). Run it only when a stream's bytes change on
# purpose (CONTRIBUTING.md "When a stream's bytes change"); the conformance
# suite fails on any change it did not make.
#
#   scripts/make-goldens.sh            build folder: build/ (override: FAMC_BUILD_DIR)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_BUILD_DIR:-$ROOT/build}"
JOBS="${FAMC_JOBS:-2}"

"$ROOT/scripts/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target famc_make_goldens
version=$(sed -n 's/^inline constexpr uint16_t kFormatVersion = \([0-9]*\);/\1/p' "$ROOT/codec/pipeline/stream_ids.h")
[ -n "$version" ] || { echo "make-goldens: cannot read kFormatVersion from codec/pipeline/stream_ids.h" >&2; exit 1; }
OUT="$ROOT/tests/golden/v$version"
# Written beside, swapped in only when complete: a failed run keeps the old goldens.
TMP="$(mktemp -d "$ROOT/tests/golden/.v$version.tmpXXXX")"
trap 'rm -rf "$TMP"' EXIT
"$BUILD/tests/conformance/famc_make_goldens" "$TMP"
chmod 755 "$TMP"  # mktemp makes it 0700
rm -rf "$OUT"
mv "$TMP" "$OUT"
trap - EXIT
echo "make-goldens: wrote $OUT (review with git diff --stat tests/golden)"
