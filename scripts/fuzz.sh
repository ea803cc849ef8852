#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (docs/fuzzing.md) and fails on any
# finding: a crash or sanitizer report, a hang (> 5 s per input), more than
# 2 GB of memory, or a leak.
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS]      each target for SECONDS (default 60)
#   scripts/fuzz.sh --runs N [TARGET|all]       each target for N executions
#   scripts/fuzz.sh --list                      the targets, one per line
#
# Targets: stream, payload-CODER for every registered coder (the list comes
# from the registry, through fuzz_payload), pc2, mdd, md2, obj, partition,
# config, results, csv, gltf, ply. A target name may also be a prefix ending in '*'
# ("payload-*").
#
# Environment:
#   FAMC_FUZZ_BUILD_DIR  build folder (default build-fuzz/, clang, -DFAMC_FUZZ=ON)
#   FAMC_FUZZ_OUT        where corpora, logs and reproducers go (default BUILD/fuzz-runs)
#   FAMC_FUZZ_JOBS       targets run at once (default 2)
#   FAMC_JOBS            build jobs (default 2)
#
# The committed seeds (fuzz/corpus/TARGET) are read, never written: what a run
# finds goes to FAMC_FUZZ_OUT/corpus/TARGET. A finding leaves its input in
# FAMC_FUZZ_OUT/artifacts/TARGET/, is printed in base64 (so it survives in a CI
# log) with the command that reproduces it, and makes the script exit 1.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
OUT="${FAMC_FUZZ_OUT:-$BUILD/fuzz-runs}"
PARALLEL="${FAMC_FUZZ_JOBS:-2}"
JOBS="${FAMC_JOBS:-2}"

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }

runs=""
list_only=0
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) [ $# -ge 2 ] || usage; runs="$2"; shift 2 ;;
    --list) list_only=1; shift ;;
    -h|--help) usage ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; usage ;;
    *) args+=("$1"); shift ;;
  esac
done
want="${args[0]:-all}"
seconds="${args[1]:-60}"
[ ${#args[@]} -le 2 ] || usage
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, not '$seconds'" >&2; exit 2 ;; esac
if [ -n "$runs" ]; then
  case "$runs" in ''|*[!0-9]*) echo "fuzz.sh: --runs needs a whole number, not '$runs'" >&2; exit 2 ;; esac
fi

"$ROOT/scripts/install-deps.sh" --fuzz >&2
source "$ROOT/scripts/ccache.sh"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" "${LAUNCHER[@]}" -DFAMC_FUZZ=ON -DFAMC_BUILD_TESTS=OFF \
    -DFAMC_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
fi
cmake --build "$BUILD" -j"$JOBS" --target fuzz_all >&2
BIN="$BUILD/fuzz"

# Every registered coder gets a payload target; a coder with no seed corpus is
# an error (scripts/make-fuzz-corpus.sh writes one per coder).
mapfile -t coders < <(FAMC_FUZZ_LIST_CODERS=1 "$BIN/fuzz_payload")
[ ${#coders[@]} -gt 0 ] || { echo "fuzz.sh: fuzz_payload listed no coders" >&2; exit 1; }
targets=(stream)
for c in "${coders[@]}"; do
  if [ ! -d "$ROOT/fuzz/corpus/payload-$c" ]; then
    echo "fuzz.sh: coder '$c' has no seed corpus fuzz/corpus/payload-$c: run scripts/make-fuzz-corpus.sh" >&2
    exit 1
  fi
  targets+=("payload-$c")
done
targets+=(pc2 mdd md2 obj partition config results csv gltf ply)

selected=()
for t in "${targets[@]}"; do
  case "$want" in
    all) selected+=("$t") ;;
    *\*) [[ "$t" == "${want%\*}"* ]] && selected+=("$t") ;;
    *) [ "$t" = "$want" ] && selected+=("$t") ;;
  esac
done
if [ $list_only -eq 1 ]; then printf '%s\n' "${selected[@]}"; exit 0; fi
if [ ${#selected[@]} -eq 0 ]; then
  echo "fuzz.sh: no target '$want'; the targets are: ${targets[*]}" >&2
  exit 2
fi

dict_of() {
  case "$1" in
    stream|payload-*) echo "$ROOT/fuzz/dict/stream.dict" ;;
    config|results) echo "$ROOT/fuzz/dict/json.dict" ;;
    obj) echo "$ROOT/fuzz/dict/obj.dict" ;;
    csv) echo "$ROOT/fuzz/dict/csv.dict" ;;
    gltf) echo "$ROOT/fuzz/dict/gltf.dict" ;;
    ply) echo "$ROOT/fuzz/dict/ply.dict" ;;
    *) echo "" ;;
  esac
}

# run_target NAME: one libFuzzer run; its log is OUT/logs/NAME.log.
run_target() {
  local t="$1" binary env_coder=""
  case "$t" in
    payload-*) binary="$BIN/fuzz_payload"; env_coder="${t#payload-}" ;;
    *) binary="$BIN/fuzz_$t" ;;
  esac
  local corpus="$OUT/corpus/$t" artifacts="$OUT/artifacts/$t" log="$OUT/logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$OUT/logs"
  local limit=(-max_total_time="$seconds")
  [ -n "$runs" ] && limit=(-runs="$runs")
  local dict; dict="$(dict_of "$t")"
  local dict_arg=()
  [ -n "$dict" ] && dict_arg=(-dict="$dict")
  local seeds=()
  [ -d "$ROOT/fuzz/corpus/$t" ] && seeds=("$ROOT/fuzz/corpus/$t")
  local status=0
  FAMC_FUZZ_CODER="$env_coder" OMP_NUM_THREADS=1 \
    ASAN_OPTIONS="abort_on_error=1:detect_leaks=1" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "$binary" "${limit[@]}" -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=262144 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict_arg[@]}" "$corpus" "${seeds[@]}" \
    >"$log" 2>&1 || status=$?
  echo "$status" >"$OUT/logs/$t.status"
}

rm -rf "$OUT/logs" "$OUT/artifacts"
mkdir -p "$OUT/logs"
limit_text="$seconds s"
[ -n "$runs" ] && limit_text="$runs runs"
echo "== fuzzing ${#selected[@]} target(s), $limit_text each, $PARALLEL at a time; output in $OUT"
running=0
for t in "${selected[@]}"; do
  run_target "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$PARALLEL" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

failed=0
printf '%-22s %12s %9s %7s %7s %7s  %s\n' target executions exec/s cov ft corpus result
for t in "${selected[@]}"; do
  log="$OUT/logs/$t.log"
  status="$(cat "$OUT/logs/$t.status" 2>/dev/null || echo 99)"
  execs="$(grep -oE 'stat::number_of_executed_units: +[0-9]+' "$log" | tail -1 | awk '{print $2}')"
  rate="$(grep -oE 'stat::average_exec_per_sec: +[0-9]+' "$log" | tail -1 | awk '{print $2}')"
  last="$(grep -E '^#[0-9]+' "$log" | tail -1)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")"
  result=ok
  if [ "$status" != 0 ]; then result="FAILED (exit $status)"; failed=1; fi
  printf '%-22s %12s %9s %7s %7s %7s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
done
if [ $failed -ne 0 ]; then
  for t in "${selected[@]}"; do
    [ "$(cat "$OUT/logs/$t.status" 2>/dev/null || echo 99)" = 0 ] && continue
    echo
    echo "== $t failed; the end of its log ($OUT/logs/$t.log):"
    tail -n 60 "$OUT/logs/$t.log"
    for a in "$OUT/artifacts/$t"/*; do
      [ -f "$a" ] || continue
      echo "-- reproducer $a ($(stat -c %s "$a") bytes); run it again with:"
      case "$t" in
        payload-*) echo "   FAMC_FUZZ_CODER=${t#payload-} $BIN/fuzz_payload '$a'" ;;
        *) echo "   $BIN/fuzz_$t '$a'" ;;
      esac
      if [ "$(stat -c %s "$a")" -le 65536 ]; then
        echo "-- base64 (decode with: base64 -d > repro):"
        base64 -w 76 "$a"
      fi
    done
  done
  exit 1
fi
