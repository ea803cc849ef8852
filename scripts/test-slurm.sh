#!/usr/bin/env bash
# The cluster path of `famcbench slurm` on a real Slurm (issue 22 §2): starts
# a one-node cluster on this machine (munged, slurmctld and slurmd with a
# generated slurm.conf: 2 CPUs, every state, spool and log file in a
# temporary folder, proctrack/linuxproc, no cgroups; as root, no systemd),
# then
#   1. sweeps configs/ci.json locally (famcbench sweep --jobs 2),
#   2. runs it through Slurm with 4 shards (famcbench slurm) and checks with
#      `famcbench check --tolerances ZERO` that the merged file equals the
#      local one point for point (bytes and every distortion identical),
#   3. again with one array task cancelled (scancel) mid-run: the merge job
#      must exit 2 naming the missing points and the task, write no output
#      and keep the shard files; `famcbench slurm ... --resume` then reruns
#      that shard and the merge, whose output must equal the local sweep.
# The daemons are stopped by their pids on exit, also on failure; the
# temporary folder is removed (FAMC_SLURM_KEEP=1 keeps it, for its logs).
#
#   scripts/test-slurm.sh        build folder: build/ (override: FAMC_BUILD_DIR); a Release
#                                build of famcbench from this tree
#   FAMC_DATA_DIR                the sequences (default: data/ of the checkout)
#
# Installs Debian's slurm-wlm and munge when missing (scripts/install-deps.sh --slurm).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FAMC_BUILD_DIR:-$ROOT/build}"
FAMC="$BUILD/bench/cli/famcbench"
DATA="${FAMC_DATA_DIR:-$ROOT/data}"
CONFIG="$ROOT/configs/ci.json"
START=$(date +%s)

say() { echo "== test-slurm: $*"; }
fail() { echo "test-slurm: FAILED: $*" >&2; exit 1; }

[ -x "$FAMC" ] || fail "no $FAMC: build it first (cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build --target famcbench), or set FAMC_BUILD_DIR"
[ -d "$DATA/cow" ] && [ -d "$DATA/faerie" ] || fail "no cow and faerie under $DATA: run scripts/fetch-data.sh or set FAMC_DATA_DIR"
[ "$(id -u)" -eq 0 ] || fail "run as root (the one-node cluster's daemons run as root here)"
"$ROOT/scripts/install-deps.sh" --slurm >/dev/null

T="$(mktemp -d /tmp/famc-slurm.XXXXXX)"
chmod 700 "$T"
PIDS=()
cleanup() {
  local status=$?
  # Each daemon by the pid it was started with, the newest first.
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill "${PIDS[i]}" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ]; then
    echo "test-slurm: daemon logs:" >&2
    tail -n 20 "$T"/log/*.log >&2 2>/dev/null || true
  fi
  if [ "${FAMC_SLURM_KEEP:-0}" = 1 ]; then echo "test-slurm: kept $T"; else rm -rf "$T"; fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log" "$T/run"
chmod 700 "$T/munge"
# munge: a key of our own, its socket in the temporary folder.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$T/munge/munge.key"
SOCKET="$T/munge/munge.socket"
munged --foreground --force --key-file="$T/munge/munge.key" --socket="$SOCKET" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" --log-file="$T/log/munged.log" \
  2>>"$T/log/munged.log" &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.1; done
[ -S "$SOCKET" ] || fail "munged did not start ($T/log/munged.log)"

# Ports nobody else here uses (a cluster of the machine's own is left alone).
free_port() { local p=$1; while ss -ltn 2>/dev/null | awk '{print $4}' | grep -q ":$p\$"; do p=$((p + 1)); done; echo "$p"; }
CTLD_PORT=$(free_port 17817)
SLURMD_PORT=$(free_port $((CTLD_PORT + 1)))
HOST="$(hostname -s)"
export SLURM_CONF="$T/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=famctest
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=famc Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" >"$T/log/slurmctld.stdout" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >"$T/log/slurmd.stdout" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
  sinfo -h -o '%t' 2>/dev/null | grep -Eq '^(idle|mix|alloc)' && break
  sleep 0.2
done
sinfo -h -o '%t' 2>/dev/null | grep -Eq '^(idle|mix|alloc)' || fail "the node did not come up: $(sinfo 2>&1 | tail -n 2)"
say "cluster up: $(sinfo -h -o '%P %D node %c CPUs %t' | head -n 1) ($(( $(date +%s) - START )) s)"

# The state of a job (array tasks: the first not COMPLETED), once it has left the queue.
wait_job() {
  local id=$1
  for _ in $(seq 3000); do
    [ -z "$(squeue -h -j "$id" 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  fail "job $id still queued after 10 minutes"
}
job_state() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
job_exit() { scontrol -o show job "$1" | grep -o ' ExitCode=[0-9:]*' | head -n 1 | cut -d= -f2; }
submit() {  # famcbench slurm ... ; sets ARRAY and MERGE from its output
  local out
  out=$("$FAMC" slurm "$@") || { echo "$out"; fail "famcbench slurm $*"; }
  echo "$out" | sed 's/^/  | /'
  ARRAY=$(echo "$out" | awk '/^array job:/ {print $3}')
  MERGE=$(echo "$out" | awk '/^merge job:/ {print $3}')
  [ -n "$MERGE" ] || fail "famcbench slurm printed no merge job id"
}
# Waits for the merge job; it must have completed and written OUT, equal to
# the local sweep point for point (zero tolerances).
merged_equals_local() {
  local out=$1
  wait_job "$MERGE"
  [ "$(job_state "$MERGE")" = COMPLETED ] || { cat "$out.slurm/logs/merge.out"; fail "merge job $MERGE: $(job_state "$MERGE")"; }
  "$FAMC" check "$out" --against "$T/local.json" --tolerances "$ZERO" \
    || fail "the merged Slurm sweep $out differs from the local one"
}
ZERO="$T/zero.json"
echo '{"bytes_rel":0,"distortion_rel":0,"distortion_metrics":["kg","kg_vertex_mean","rmse_rel","da_vertex","da_surface"],"bd_rate_margin_pct":0,"require_all_points":true}' > "$ZERO"

say "local reference: famcbench sweep configs/ci.json --jobs 2"
t0=$(date +%s)
"$FAMC" sweep "$CONFIG" -o "$T/local.json" --jobs 2 --data-dir "$DATA" -q
say "local sweep: $(( $(date +%s) - t0 )) s"

cd "$T"
say "1. famcbench slurm configs/ci.json --shards 4"
t0=$(date +%s)
submit "$CONFIG" -o "$T/merged.json" --shards 4 --data-dir "$DATA"
merged_equals_local "$T/merged.json"
say "Slurm sweep, merge and check: $(( $(date +%s) - t0 )) s"

say "2. again, with array task 2 cancelled mid-run (scancel), then --resume"
t0=$(date +%s)
submit "$CONFIG" -o "$T/killed.json" --shards 4 --data-dir "$DATA"
SHARD2="$T/killed.json.slurm/shard-2.json"
for _ in $(seq 1500); do
  [ -s "$SHARD2" ] && break  # task 2 runs and has saved a point
  sleep 0.1
done
[ -s "$SHARD2" ] || fail "task 2 wrote no point in 150 s"
[ "$(job_state "${ARRAY}_2")" = RUNNING ] || fail "task 2 ended before it could be cancelled; run again"
scancel "${ARRAY}_2"
say "cancelled task ${ARRAY}_2 with $(grep -o '"descriptor"' "$SHARD2" | wc -l) points in its file (counted twice: points and per_frame)"
wait_job "$MERGE"
say "merge job $MERGE: $(job_state "$MERGE"), exit code $(job_exit "$MERGE")"
MLOG="$T/killed.json.slurm/logs/merge.out"
sed 's/^/  | /' "$MLOG"
[ "$(job_exit "$MERGE")" = "2:0" ] || fail "the merge after a cancelled task did not exit 2"
grep -q "merge: incomplete: " "$MLOG" || fail "the merge did not report the sweep incomplete"
grep -q ": shard task 2 of 4" "$MLOG" || fail "the merge did not name task 2's missing points"
[ ! -e "$T/killed.json" ] || fail "the incomplete merge wrote killed.json"
[ -s "$SHARD2" ] || fail "the partial shard file of task 2 was not kept"
submit "$CONFIG" -o "$T/killed.json" --data-dir "$DATA" --resume
[ "$ARRAY" != "" ] || fail "--resume submitted no array task"
merged_equals_local "$T/killed.json"
say "cancelled, merged (exit 2), resumed, merged and checked: $(( $(date +%s) - t0 )) s"

say "PASSED in $(( $(date +%s) - START )) s"
