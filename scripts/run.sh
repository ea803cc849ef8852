#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds famcbench and
# the bench_micro micro-benchmarks (Release), obtains the sequences, runs the paper sweep (configs/paper.json:
# Chicken and Cow, every registered residual coder over its RD ladder), and
# writes the results, the BD-rate tables and the plots; then the baselines
# sweep (configs/baselines.json: Chicken, Cow and Dance, the FAMC coders next
# to quant-zstd, draco, kg-pca and o3dgc) with the BD-rate of every coder
# against each baseline; then the external-codec sweep (configs/external.json:
# Debian's draco_encoder/draco_decoder tools and famcbench's own script codec
# run as `external` coders beside the built-in draco, quant-zstd and lift)
# into results/external/. Each of the three gets its `famcbench report` site
# (report/ beside its results.json: interactive plots and 3D players; not
# committed, see the README).
#
#   scripts/run.sh             build folder: build/ (override: FAMC_BUILD_DIR)
#                              outputs: results/paper/ (override: FAMC_RESULTS_DIR)
#                              config: configs/paper.json (override: FAMC_CONFIG)
#                              baselines: results/baselines/ from
#                              configs/baselines.json (FAMC_BASELINES=0 skips it)
#                              external: results/external/ from
#                              configs/external.json (FAMC_EXTERNAL=0 skips it)
#
# Named parts run instead of the default job (after the same install, build
# and fetch):
#
#   scripts/run.sh scale       configs/scale.json (every FAMC coder on Chicken
#                              refined up to 727k vertices and stretched to 4x
#                              its frames, and on the real sequences; one point
#                              at a time, 2 threads) into results/scale/:
#                              results.json, plots/scale_time.png and
#                              plots/scale.md (scripts/plot_scale.py: time per
#                              vertex-frame against V x F for every coder and
#                              stage); about 23 minutes and 21 GB here
#   scripts/run.sh motion      configs/motion.json (every FAMC coder with
#                              motion=famc and motion=rdo on Chicken, Cow,
#                              Dance, Horse gallop and Crane; docs/motion.md)
#                              into results/motion/: results.json,
#                              motion_bdrate.md (scripts/motion_bdrate.py:
#                              rdo against famc per coder, side-information
#                              shares, BD-rate against the MPEG reference),
#                              paper_bdrate.md with motion=famc and with
#                              motion=rdo, and plots/ (RD curves and the
#                              chunk share of side information against rate
#                              for each sequence); about 10 minutes here
#   scripts/run.sh surface     configs/surface.json (the paper's figures with
#                              the paper's metric: configs/paper.json's FAMC
#                              coders and ladders on Chicken and Cow with the
#                              surface-to-surface Da error on) into
#                              results/surface/: results.json, bdrate.txt
#                              (BD-rate against lift on da_surface, da_vertex
#                              and kg), paper_bdrate.md (the paper's
#                              comparisons on the three), same_streams.txt
#                              (famcbench check: every point's bytes and
#                              vertex errors equal results/paper's) and
#                              plots/ (<seq>_rd_da_surface.png among them),
#                              and its report/ site (not committed);
#                              6 to 7 minutes here (da_surface is about 10 s
#                              of one thread per Chicken point, 3 s per Cow
#                              point)
#
# The sweep writes into a fresh temporary file next to the outputs; only a
# finished run replaces results/paper/results.json, so a failed or
# interrupted run leaves the previous results as they were.
set -euo pipefail
PART="${1:-default}"
case "$PART" in
  default|scale|motion|surface) ;;
  *) echo "run.sh: unknown part '$PART' (parts: scale, motion, surface; no argument: the main job)" >&2; exit 2 ;;
esac
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_BUILD_DIR:-$ROOT/build}"
OUT="${FAMC_RESULTS_DIR:-$ROOT/results/paper}"
CONFIG="${FAMC_CONFIG:-$ROOT/configs/paper.json}"
JOBS="${FAMC_JOBS:-2}"
START=$(date +%s)

"$ROOT/scripts/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DFAMC_DATA_DIR="$ROOT/data" -DFAMC_BUILD_BENCHMARKS=ON >/dev/null
# bench_micro too, so the README's micro-benchmark line works after this job:
# its 12 files cost about half a minute of a first build, nothing after.
cmake --build "$BUILD" -j"$JOBS" --target famcbench bench_micro
"$ROOT/scripts/fetch-data.sh"

FAMC="$BUILD/bench/cli/famcbench"

# A named part writes into a fresh folder beside its outputs ($1), removed on
# exit; only a finished run moves its files over the previous ones.
part_tmp() {
  mkdir -p "$1"
  PART_TMP="$(mktemp -d "$1/.run.XXXXXX")"
  trap 'rm -rf "$PART_TMP"' EXIT
}

# A named part's sweep of configs/$PART.json into $PART_TMP/results.json,
# $1 points at a time.
part_sweep() {
  echo "== famcbench sweep $ROOT/configs/$PART.json (--jobs $1)"
  "$FAMC" sweep "$ROOT/configs/$PART.json" -o "$PART_TMP/results.json" --jobs "$1" --data-dir "$ROOT/data"
}

# A named part's end: its files and folders (the rest of the arguments)
# from $PART_TMP over the previous ones in $1; part_done then prints the
# time and what it wrote.
part_finish() {
  local out="$1" f
  shift
  for f in "$@"; do
    if [ -d "$PART_TMP/$f" ]; then rm -rf "${out:?}/$f"; fi
    mv -f "$PART_TMP/$f" "$out/$f"
  done
  PART_WROTE="$out ($*)"
}
part_done() {
  echo "run $PART: $(( $(date +%s) - START )) s; results in $PART_WROTE${1:+, $1}"
}

if [ "$PART" = scale ]; then
  SOUT="$ROOT/results/scale"
  part_tmp "$SOUT"
  TMPS="$PART_TMP"
  part_sweep 1  # each point alone, with the config's 2 threads
  /usr/bin/python3 "$ROOT/scripts/plot_scale.py" "$TMPS/results.json" -o "$TMPS/plots"
  part_finish "$SOUT" results.json plots
  part_done
  exit 0
fi

if [ "$PART" = motion ]; then
  MOUT="$ROOT/results/motion"
  part_tmp "$MOUT"
  TMPM="$PART_TMP"
  part_sweep "$JOBS"
  ANCHOR_ARGS=()
  [ -f "$ROOT/../shared/anchors/openfamc_rd.json" ] && ANCHOR_ARGS=(--anchors "$ROOT/../shared/anchors/openfamc_rd.json")
  (
    cd "$TMPM"
    /usr/bin/python3 "$ROOT/scripts/motion_bdrate.py" results.json "$FAMC" "${ANCHOR_ARGS[@]}" -o motion_bdrate.md
    /usr/bin/python3 "$ROOT/scripts/paper_bdrate.py" results.json "$FAMC" -o paper_bdrate.md
    /usr/bin/python3 "$ROOT/scripts/paper_bdrate.py" results.json "$FAMC" --suffix=-rdo -o paper_bdrate_rdo.md
  )
  /usr/bin/python3 "$ROOT/scripts/plot_rd.py" "$TMPM/results.json" -o "$TMPM/plots" --formats png
  part_finish "$MOUT" results.json motion_bdrate.md paper_bdrate.md paper_bdrate_rdo.md plots
  part_done
  exit 0
fi

if [ "$PART" = surface ]; then
  SFOUT="$ROOT/results/surface"
  part_tmp "$SFOUT"
  TMPS="$PART_TMP"
  part_sweep "$JOBS"
  (
    cd "$TMPS"
    for metric in da_surface da_vertex kg; do
      echo "## anchor lift, $metric vs kbps"
      "$FAMC" compare results.json --metric "$metric"
      echo
    done | tee bdrate.txt
    /usr/bin/python3 "$ROOT/scripts/paper_bdrate.py" results.json "$FAMC" --metrics da_surface,da_vertex,kg \
      -o paper_bdrate.md
  )
  # The same streams as the paper sweep's: every point of this sweep must be
  # in results/paper/results.json with the same bytes and vertex errors.
  # A difference (results/paper made by another build) is reported in
  # same_streams.txt, not an error: these figures are this build's own.
  echo "== famcbench check results/paper/results.json --against this sweep (zero tolerances, da_surface aside)"
  printf '%s\n' '{"bytes_rel": 0, "distortion_rel": 0, "distortion_metrics": ["kg", "kg_vertex_mean", "rmse_rel",' \
    '"da_vertex"], "bd_rate_margin_pct": 0, "require_all_points": true}' > "$TMPS/zero.json"
  STATUS=0
  (cd "$TMPS" && "$FAMC" check "$ROOT/results/paper/results.json" --against results.json --tolerances zero.json) \
    > "$TMPS/same_streams.txt" || STATUS=$?
  cat "$TMPS/same_streams.txt"
  [ "$STATUS" -le 1 ] || { echo "run.sh: famcbench check failed (exit $STATUS)" >&2; exit "$STATUS"; }
  [ "$STATUS" = 0 ] || echo "run.sh: note: results/paper/results.json differs from this build's streams (same_streams.txt)"
  /usr/bin/python3 "$ROOT/scripts/plot_rd.py" "$TMPS/results.json" -o "$TMPS/plots" --formats png
  part_finish "$SFOUT" results.json bdrate.txt paper_bdrate.md same_streams.txt plots
  echo "== famcbench report: $SFOUT/report (interactive plots with Da between surfaces, 3D players)"
  "$FAMC" report "$SFOUT/results.json" -o "$SFOUT/report" --data-dir "$ROOT/data"
  part_done "report/index.html"
  exit 0
fi

mkdir -p "$OUT"
TMP="$(mktemp -d "$OUT/.run.XXXXXX")"
TMPB=""
TMPE=""
trap 'rm -rf "$TMP" ${TMPB:+"$TMPB"} ${TMPE:+"$TMPE"}' EXIT

echo "== famcbench sweep $CONFIG (--jobs $JOBS)"
"$FAMC" sweep "$CONFIG" -o "$TMP/results.json" --jobs "$JOBS" --data-dir "$ROOT/data"

echo "== BD-rate against the config's anchor (da_vertex and kg vs kbps)"
# From inside the run folder, so the tables name "results.json", not a temporary path.
(
  cd "$TMP"
  { "$FAMC" compare results.json --metric da_vertex; echo; "$FAMC" compare results.json --metric kg; } |
    tee bdrate.txt
  "$FAMC" compare results.json --metric da_vertex --json > bdrate.json
)

ANCHORS="$ROOT/../shared/anchors/openfamc_rd.json"
if [ -f "$ANCHORS" ]; then
  echo "== BD-rate against the MPEG FAMC reference software ($ANCHORS)"
  /usr/bin/python3 "$ROOT/scripts/anchor_bdrate.py" "$TMP/results.json" "$ANCHORS" "$FAMC" \
    -o "$TMP/bdrate_vs_reference.md"
else
  echo "== no $ANCHORS: BD-rate against the MPEG reference skipped"
fi

echo "== the paper's comparisons (issue 4): pca, lift-opt and ld against dct and lift, whole range and low-rate half"
/usr/bin/python3 "$ROOT/scripts/paper_bdrate.py" "$TMP/results.json" "$FAMC" -o "$TMP/paper_bdrate.md"

echo "== plots"
/usr/bin/python3 "$ROOT/scripts/plot_rd.py" "$TMP/results.json" -o "$TMP/plots" --formats png

# Everything succeeded: replace the previous outputs.
rm -rf "$OUT/plots"
for f in results.json bdrate.txt bdrate.json bdrate_vs_reference.md paper_bdrate.md; do
  [ -f "$TMP/$f" ] && mv -f "$TMP/$f" "$OUT/$f"
done
mv "$TMP/plots" "$OUT/plots"
echo "== famcbench report: $OUT/report (interactive plots, 3D players)"
"$FAMC" report "$OUT/results.json" -o "$OUT/report" --data-dir "$ROOT/data"

if [ "${FAMC_BASELINES:-1}" != 0 ]; then
  BOUT="$ROOT/results/baselines"
  BCONFIG="$ROOT/configs/baselines.json"
  mkdir -p "$BOUT"
  TMPB="$(mktemp -d "$BOUT/.run.XXXXXX")"
  echo "== famcbench sweep $BCONFIG (--jobs $JOBS)"
  "$FAMC" sweep "$BCONFIG" -o "$TMPB/results.json" --jobs "$JOBS" --data-dir "$ROOT/data"
  echo "== BD-rate of every coder against each baseline (da_vertex and kg vs kbps)"
  for anchor in quant-zstd draco kg-pca o3dgc; do
    for metric in da_vertex kg; do
      echo "## anchor $anchor, $metric vs kbps"
      (cd "$TMPB" && "$FAMC" compare results.json --anchor "$anchor" --metric "$metric")
      echo
    done
  done | tee "$TMPB/bdrate_vs_baselines.txt"
  (cd "$TMPB" && /usr/bin/python3 "$ROOT/scripts/ladders_table.py" results.json \
    --labels quant-zstd,draco,kg-pca,o3dgc -o ladders.md)
  /usr/bin/python3 "$ROOT/scripts/plot_rd.py" "$TMPB/results.json" -o "$TMPB/plots" --formats png
  rm -rf "$BOUT/plots"
  mv -f "$TMPB/results.json" "$TMPB/bdrate_vs_baselines.txt" "$TMPB/ladders.md" "$BOUT/"
  mv "$TMPB/plots" "$BOUT/plots"
  "$FAMC" report "$BOUT/results.json" -o "$BOUT/report" --data-dir "$ROOT/data"
  echo "baselines: results in $BOUT (results.json, bdrate_vs_baselines.txt, ladders.md, plots/)"
fi
if [ "${FAMC_EXTERNAL:-1}" != 0 ]; then
  EOUT="$ROOT/results/external"
  ECONFIG="$ROOT/configs/external.json"
  mkdir -p "$EOUT"
  TMPE="$(mktemp -d "$EOUT/.run.XXXXXX")"
  echo "== famcbench sweep $ECONFIG (--jobs $JOBS): external codecs beside the built-in coders"
  # From the checkout: the config's commands name scripts/codecs/ relative to it.
  (cd "$ROOT" && "$FAMC" sweep "$ECONFIG" -o "$TMPE/results.json" --jobs "$JOBS" --data-dir "$ROOT/data")
  echo "== BD-rate against the built-in draco and quant-zstd (da_vertex and kg)"
  for anchor in draco quant-zstd; do
    for metric in da_vertex kg; do
      echo "## anchor $anchor, $metric"
      (cd "$TMPE" && "$FAMC" compare results.json --anchor "$anchor" --metric "$metric")
      echo
    done
  done | tee "$TMPE/bdrate.txt"
  /usr/bin/python3 "$ROOT/scripts/plot_rd.py" "$TMPE/results.json" -o "$TMPE/plots" --formats png
  rm -rf "$EOUT/plots"
  mv -f "$TMPE/results.json" "$TMPE/bdrate.txt" "$EOUT/"
  mv "$TMPE/plots" "$EOUT/plots"
  (cd "$ROOT" && "$FAMC" report "$EOUT/results.json" -o "$EOUT/report" --data-dir "$ROOT/data")
  echo "external: results in $EOUT (results.json, bdrate.txt, plots/)"
fi
echo "run: $(( $(date +%s) - START )) s; results in $OUT (results.json, bdrate.txt, bdrate.json, paper_bdrate.md, plots/, report/index.html)"
