#!/usr/bin/env bash
# Fault injection: a full disk during `famcbench encode`, `decode` (.pc2 and
# an OBJ pattern) and `sweep` (docs/hostile_input.md, "Output files"). Each
# failing command must exit 2 with a message naming its output and the
# system's reason, leave the previous output byte for byte as it was, and
# leave no temporary, backup or lock file behind.
#
# Two ways to fill a disk, both run when available:
#  - tmpfs: as root, a 1 MiB tmpfs mounted in a private mount namespace
#    (unshare -m, so nothing leaks into the host), filled up to a few KiB
#    before each command (write() fails with ENOSPC);
#  - fsize: RLIMIT_FSIZE (ulimit -f) with SIGXFSZ ignored, so write() beyond
#    the limit fails with EFBIG; works for any user.
# The test fails (never skips) when neither is available.
#
#   disk_full_test.sh FAMCBENCH
set -euo pipefail
B="$(realpath "$1")"

# Re-run in a private mount namespace when root, for the tmpfs.
if [[ "${FAMC_DISK_FULL_NS:-}" != 1 && "$(id -u)" == 0 ]] && unshare -m --propagation private true 2>/dev/null; then
  FAMC_DISK_FULL_NS=1 exec unshare -m --propagation private bash "$0" "$@"
fi

WORK="$(mktemp -d)"
FS=""
cleanup() {
  if [[ -n "$FS" ]] && mountpoint -q "$FS"; then umount "$FS"; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# Inputs, on the ordinary disk: an 8-frame 20x20 grid (400 vertices) as an
# OBJ pattern, a stream of it, a sweep config over it.
mkdir -p "$WORK/in" "$WORK/ref"
for f in 1 2 3 4 5 6 7 8; do
  awk -v f="$f" 'BEGIN {
    n = 20
    for (j = 0; j < n; ++j) for (i = 0; i < n; ++i) printf "v %d %d %.6f\n", i, j, sin(0.3 * i + 0.2 * f) * cos(0.25 * j)
    for (j = 0; j + 1 < n; ++j) for (i = 0; i + 1 < n; ++i) {
      a = j * n + i + 1
      printf "f %d %d %d\nf %d %d %d\n", a, a + 1, a + n, a + 1, a + n + 1, a + n
    }
  }' > "$WORK/in/f_$f.obj"
done
"$B" encode "$WORK/in/f_%d.obj" -o "$WORK/ref/s.famc" --coder lift > /dev/null
cat > "$WORK/ref/c.json" <<EOF
{"name": "disk-full", "threads": 1, "sequences": [{"name": "grid", "path": "$WORK/in/f_%d.obj"}],
 "coders": [{"coder": "none"}, {"coder": "lift", "ladder": {"qCoord": [4, 6]}}]}
EOF

# The hidden files a writer makes: temporaries, backups, locks.
leftovers() { find "$1" -name '.*.tmp' -o -name '.*.old' -o -name '.*.lock'; }

# `prepare FOLDER` empties an output folder; `limited ROOM CMD...` runs CMD
# with ROOM ("T/F": about T KiB free on the tmpfs, or files of at most F KiB;
# "K" = both K) to write. Stderr is written too, so F >= 1.
prepare() {
  rm -rf "$1"
  mkdir -p "$1"
}
limited() {
  local keep="${1%/*}"
  [[ "$MODE" == tmpfs ]] || keep="${1#*/}"
  shift
  if [[ "$MODE" == tmpfs ]]; then
    # Fill the tmpfs, then give back KEEP KiB.
    dd if=/dev/zero of="$FS/filler" bs=64k 2> /dev/null || true
    truncate -s "-${keep}K" "$FS/filler"
    local rc=0
    "$@" || rc=$?
    rm -f "$FS/filler"
    return "$rc"
  fi
  (
    trap '' XFSZ
    ulimit -f "$keep"
    exec "$@"
  )
}

# expect_full NAME OUTPUT_NAMED ROOM CMD...: CMD must exit 2 naming
# OUTPUT_NAMED and a full-disk reason.
expect_full() {
  local name="$1" named="$2" keep="$3"
  shift 3
  local rc=0
  limited "$keep" "$@" 2> "$WORK/stderr.txt" > /dev/null || rc=$?
  local err
  err="$(cat "$WORK/stderr.txt")"
  [[ "$rc" == 2 ]] || fail "$MODE/$name: exit status $rc, not 2 ($err)"
  [[ "$err" == *"$named"* ]] || fail "$MODE/$name: the message does not name $named: $err"
  [[ "$err" == *"No space left on device"* || "$err" == *"File too large"* ]] ||
    fail "$MODE/$name: the message does not say the disk is full: $err"
  echo "$MODE/$name: $err"
}

# same_tree A B: the same files with the same bytes.
same_tree() { diff -r "$1" "$2" > /dev/null; }

run_scenarios() {
  local out="$1"

  # encode over an older stream.
  prepare "$out/enc"
  cp "$WORK/ref/s.famc" "$out/enc/out.famc"
  expect_full encode "$out/enc/out.famc" 16 "$B" encode "$WORK/in/f_%d.obj" -o "$out/enc/out.famc" --coder none
  cmp -s "$WORK/ref/s.famc" "$out/enc/out.famc" || fail "$MODE/encode: the old out.famc changed"

  # decode to .pc2 over an older file.
  prepare "$out/pc2"
  echo "old cache" > "$out/pc2/out.pc2"
  expect_full decode-pc2 "$out/pc2/out.pc2" 16 "$B" decode "$WORK/ref/s.famc" -o "$out/pc2/out.pc2"
  [[ "$(cat "$out/pc2/out.pc2")" == "old cache" ]] || fail "$MODE/decode-pc2: the old out.pc2 changed"

  # decode to an OBJ pattern over older frames (33 KB each): on the tmpfs room
  # for about two new frames, under RLIMIT_FSIZE for none.
  prepare "$out/obj"
  for f in 1 2 3 4 5 6 7 8; do echo "old frame $f" > "$out/obj/f_$f.obj"; done
  rm -rf "$WORK/obj_before"
  cp -a "$out/obj" "$WORK/obj_before"
  expect_full decode-obj "$out/obj/f_" 64/16 "$B" decode "$WORK/ref/s.famc" -o "$out/obj/f_%d.obj"
  same_tree "$WORK/obj_before" "$out/obj" || fail "$MODE/decode-obj: the old frames changed"

  # sweep --resume over an older results file (1 of 3 points), then a fresh sweep.
  prepare "$out/sweep"
  "$B" sweep "$WORK/ref/c.json" -o "$out/sweep/r.json" --filter '*/none' 2> /dev/null
  cp "$out/sweep/r.json" "$WORK/r_before.json"
  expect_full sweep-resume "$out/sweep/r.json" 4 "$B" sweep "$WORK/ref/c.json" -o "$out/sweep/r.json" --resume
  cmp -s "$WORK/r_before.json" "$out/sweep/r.json" || fail "$MODE/sweep-resume: the old r.json changed"
  grep -q "1 points saved in $out/sweep/r.json, as last written" "$WORK/stderr.txt" ||
    fail "$MODE/sweep-resume: the message does not say that the 1 point of the old file is kept"
  expect_full sweep-fresh "$out/sweep/new.json" 0/2 "$B" sweep "$WORK/ref/c.json" -o "$out/sweep/new.json"
  [[ ! -e "$out/sweep/new.json" ]] || fail "$MODE/sweep-fresh: a new.json was left"
  grep -q "no point saved: $out/sweep/new.json was not written" "$WORK/stderr.txt" ||
    fail "$MODE/sweep-fresh: the message does not say that nothing was saved"

  local left
  left="$(leftovers "$out")"
  [[ -z "$left" ]] || fail "$MODE: files left behind: $left"
  # And with room again, every command works in the same folders.
  "$B" decode "$WORK/ref/s.famc" -o "$out/obj/f_%d.obj" || fail "$MODE: decode with room failed"
  "$B" sweep "$WORK/ref/c.json" -o "$out/sweep/r.json" --resume 2> /dev/null || fail "$MODE: sweep with room failed"
}

modes=0
if [[ "${FAMC_DISK_FULL_NS:-}" == 1 ]]; then
  FS="$WORK/fs"
  mkdir -p "$FS"
  if mount -t tmpfs -o size=1m,mode=0700 famc-disk-full "$FS"; then
    MODE=tmpfs
    run_scenarios "$FS"
    modes=$((modes + 1))
  else
    echo "note: mounting a tmpfs failed; only the RLIMIT_FSIZE mode runs" >&2
  fi
fi
if (ulimit -f 64) 2> /dev/null; then
  MODE=fsize
  mkdir -p "$WORK/plain"
  run_scenarios "$WORK/plain"
  modes=$((modes + 1))
fi
if [[ "$modes" == 0 ]]; then
  echo "FAIL: no way to fill a disk here: not root with unshare+tmpfs, and RLIMIT_FSIZE cannot be set" >&2
  exit 1
fi
if [[ "$failures" != 0 ]]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "disk full: every check passed ($modes mode(s))"
