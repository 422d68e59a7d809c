#!/usr/bin/env bash
# End to end on a real single-node Slurm: start munged (unless one answers already), slurmctld
# and slurmd for this host from a generated slurm.conf (own ports, state in the scratch folder),
# `vsrun slurm --submit` a small sweep as a 4-task array plus its afterok merge job, wait, and
# compare the merged results with the same sweep run unsharded on this machine.
# Exit 77 (ctest SKIP_RETURN_CODE) with the reason when Slurm cannot run here; never faked.
# Every daemon started here is stopped by its PID at the end, whatever happens.
#   bash slurm_e2e.sh VSRUN TESTS_SPECS_DIR SCRATCH_DIR
set -uo pipefail
. "$(dirname "$0")/lib.bash"
VSRUN=$(readlink -f "$VSRUN")
rm -rf "$S" && mkdir -p "$S" && S=$(readlink -f "$S")
skip() { echo "SKIPPED: $*"; exit 77; }

# --- can Slurm run here? -------------------------------------------------------------------
for b in slurmctld slurmd sbatch squeue scontrol sinfo munge unmunge; do
  command -v $b >/dev/null || skip "$b not installed (apt-get install slurm-wlm munge slurm-client)"
done
MUNGED=$(command -v munged || echo /usr/sbin/munged)
[ -x "$MUNGED" ] || skip "munged not installed (apt-get install munge)"
[ "$(id -u)" = 0 ] || skip "slurmd must run as root to start jobs (running as $(id -un))"
HOST=$(hostname -s)

PIDS=()
cleanup() {
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then scancel --full $(squeue -h -o %A 2>/dev/null) >/dev/null 2>&1; fi
  local p
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
}
trap cleanup EXIT

if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  echo "munged already running: using it"
else
  [ -f /etc/munge/munge.key ] || skip "no /etc/munge/munge.key (the munge package creates it)"
  id munge >/dev/null 2>&1 || skip "no munge user"
  mkdir -p /run/munge && chown munge:munge /run/munge && chmod 755 /run/munge
  rm -f /run/munge/munged.pid
  runuser -u munge -- "$MUNGED" >"$S/munged.out" 2>&1 || skip "munged did not start: $(tail -3 "$S/munged.out")"
  for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
  [ -s /run/munge/munged.pid ] || skip "munged wrote no pid file"
  PIDS+=("$(cat /run/munge/munged.pid)")
  munge -n | unmunge >/dev/null 2>&1 || skip "munge -n | unmunge fails with our munged"
fi

free_port() { local p; for p in $(shuf -i 20000-60000 -n 50); do
  ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null && { echo $p; return; }; done; echo 0; }
CTLD_PORT=$(free_port); SLURMD_PORT=$(free_port)
NODE=$(slurmd -C 2>/dev/null | head -1)
case "$NODE" in NodeName=*) ;; *) skip "slurmd -C printed no node line: $NODE";; esac
mkdir -p "$S/slurm/state" "$S/slurm/spool" "$S/slurm/log"
export SLURM_CONF=$S/slurm/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=vstest
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$S/slurm/state
SlurmdSpoolDir=$S/slurm/spool/%n
SlurmctldPidFile=$S/slurm/slurmctld.pid
SlurmdPidFile=$S/slurm/slurmd.pid
SlurmctldLogFile=$S/slurm/log/slurmctld.log
SlurmdLogFile=$S/slurm/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
$NODE
PartitionName=vs Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -D -f "$SLURM_CONF" >"$S/slurm/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >"$S/slurm/log/slurmd.out" 2>&1 &
PIDS+=($!)
state=""
for _ in $(seq 150); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  for p in "${PIDS[@]:(-2)}"; do kill -0 "$p" 2>/dev/null ||
    skip "a Slurm daemon exited at start: $(tail -3 "$S/slurm/log/"*.log "$S/slurm/log/"*.out 2>/dev/null | grep -iE 'error|fatal' | head -3)"; done
  sleep 0.2
done
[ "$state" = idle ] || skip "the node did not become idle in 30 s (state '$state'): $(grep -ihE 'error|fatal' "$S/slurm/log/"* | tail -3)"
echo "Slurm up: node $HOST idle (ports $CTLD_PORT/$SLURMD_PORT)"

# --- the sweep, on Slurm and locally --------------------------------------------------------
cat > "$S/e2e.yaml" <<'YAML'
name: e2e
seed: 5
task:
  kind: optical_axis_rotation
  magnitudes: [30, 120, 200]
controllers: [ibvs]
depth: [true, initial]
noise:
  sigma_px: [0.0, 0.3]
  trials: 3
gains: auto
record:
  - {controller: ibvs, magnitude: 120, depth: true, sigma_px: 0.0}
YAML

out=$("$VSRUN" slurm "$S/e2e.yaml" --tasks 4 --cpus 1 --time 00:10:00 --out "$S/results" --no-plots --submit 2>&1)
rc=$?
echo "$out"
[ $rc = 0 ] || { fail "vsrun slurm --submit exited $rc"; exit 1; }
merge_id=$(echo "$out" | sed -n 's/.*merge job \([0-9]*\).*/\1/p')
array_id=$(echo "$out" | sed -n 's/.*array job \([0-9]*\).*/\1/p')
[ -n "$merge_id" ] && [ -n "$array_id" ] || { fail "no job ids in the output"; exit 1; }
grep -q -- "--array=1-4" "$S/results/e2e.slurm/array.sbatch" || fail "array.sbatch has no --array=1-4"
scontrol show job "$merge_id" | grep -q "Dependency=afterok:$array_id" || fail "merge job does not depend on afterok:$array_id"

"$VSRUN" "$S/e2e.yaml" --out "$S/local" --threads 1 --quiet --no-plots --no-telemetry >/dev/null || fail "local run"

wait_job() {  # JOB_ID -> prints its final state (waits up to 120 s)
  local st=""
  for _ in $(seq 600); do
    st=$(scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' ' | sed 's/ $//')
    case "$st" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|DEADLINE) break;; esac
    sleep 0.2
  done
  echo "$st"
}
jstate=$(wait_job "$merge_id")
echo "merge job $merge_id: $jstate"
if [ "$jstate" != COMPLETED ]; then
  fail "merge job ended $jstate"
  squeue; scontrol show job "$array_id" | grep -E "JobState|Reason"
  tail -5 "$S/results/e2e.slurm/logs/"*
  exit 1
fi
for k in 1 2 3 4; do
  t=$(scontrol show job "${array_id}_$k" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  [ "$t" = COMPLETED ] || fail "array task $k: $t"
  [ -f "$S/results/e2e/shards/$k-of-4/episodes.csv" ] || fail "no shard $k-of-4"
done

a=$S/local/e2e b=$S/results/e2e
same_results() {
for f in summary.csv resolved_spec.yaml; do cmp -s "$a/$f" "$b/$f" || fail "$f differs"; done
cmp -s <(cut -d, -f1-13,15- "$a/episodes.csv") <(cut -d, -f1-13,15- "$b/episodes.csv") || fail "episodes.csv differs (beyond wall_us)"
strip=(-e '/"episodes.csv": "/d' -e '/"wall_s":/d' -e '/"timings": {/,/}/d')
cmp -s <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") ||
  { fail "manifest.json differs"; diff <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") | head; }
diff -r "$a/trajectories" "$b/trajectories" >/dev/null || fail "trajectories differ"
[ "$(wc -l < "$b/episodes.csv")" = 37 ] || fail "merged episodes.csv has $(wc -l < "$b/episodes.csv") lines, want 37"
}
same_results

# A failed task is rerun alone by resubmitting its index: it must rewrite exactly its shard.
rm -rf "$b/shards/3-of-4"
rerun=$(sbatch --parsable --array=3 "$S/results/e2e.slurm/array.sbatch") || fail "sbatch --array=3"
rerun=${rerun%%;*}
st=$(wait_job "$rerun")
[ "$st" = COMPLETED ] || fail "rerun of task 3 ended $st"
[ "$(ls "$b/shards" | tr '\n' ' ')" = "1-of-4 2-of-4 3-of-4 4-of-4 " ] || fail "after the rerun shards/ holds: $(ls "$b/shards")"
"$VSRUN" merge "$b" --force --no-plots >/dev/null || fail "merge after the rerun"
same_results

finish
