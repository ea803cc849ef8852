#!/usr/bin/env bash
# Peak memory and time of one encode against the animation's size (issue 22):
# Chicken's first FRAMES frames (default 200) refined 0..LEVELS times
# (default 3; `famcbench convert --subdivide`, each level about 4x the
# vertices), written as .glb, then `famcbench encode` of each with CODER and
# its KEY=VALUE settings (default lift qCoord=6) under /usr/bin/time. Prints a Markdown table: V, F,
# V x F, encode seconds (wall), peak RSS and bytes per vertex position,
# against the 12 bytes of a float32 position.
#
#   scripts/scale-memory.sh [LEVELS] [FRAMES] [CODER] [KEY=VALUE...]   (build: FAMC_BUILD_DIR, default build/)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FAMC="${FAMC_BUILD_DIR:-$ROOT/build}/bench/cli/famcbench"
LEVELS="${1:-3}"
FRAMES="${2:-200}"
CODER="${3:-lift}"
shift $(( $# < 3 ? $# : 3 ))
SETS=("$@")
[ ${#SETS[@]} -gt 0 ] || [ "$CODER" != lift ] || SETS=(qCoord=6)
DATA="${FAMC_DATA_DIR:-$ROOT/data}"
[ -x "$FAMC" ] || { echo "scale-memory.sh: no $FAMC (run scripts/run.sh first, or set FAMC_BUILD_DIR)" >&2; exit 2; }
[ -d "$DATA/chicken" ] || { echo "scale-memory.sh: no $DATA/chicken (scripts/fetch-data.sh)" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
# The first FRAMES frames: a folder of links to Chicken's OBJ frames 1..FRAMES.
mkdir "$TMP/frames"
for i in $(seq 1 "$FRAMES"); do ln -s "$DATA/chicken/$i.obj" "$TMP/frames/$i.obj"; done
echo "| level | V | F | V x F | encode s | peak RSS MiB | bytes per vertex position |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for level in $(seq 0 "$LEVELS"); do
  "$FAMC" convert "$TMP/frames" "$TMP/in.glb" --subdivide "$level"
  /usr/bin/time -f "%e %M" -o "$TMP/time" "$FAMC" encode "$TMP/in.glb" --no-weld --max-vertex-frames 268435456 -o "$TMP/out.famc" --coder "$CODER" \
    "${SETS[@]/#/--set=}" >/dev/null
  read -r seconds kib < "$TMP/time"
  info="$("$FAMC" info "$TMP/out.famc")"
  v="$(sed -n 's/^stream.num_vertices: //p' <<<"$info")"
  f="$(sed -n 's/^stream.num_frames: //p' <<<"$info")"
  /usr/bin/python3 -c "import sys; l,v,f,s,k=sys.argv[1:]; n=int(v)*int(f); print(f'| {l} | {v} | {f} | {n} | {float(s):.1f} | {int(k)/1024:.0f} | {int(k)*1024/n:.0f} |')" \
    "$level" "$v" "$f" "$seconds" "$kib"
done
