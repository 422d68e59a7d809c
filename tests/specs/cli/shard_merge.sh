#!/usr/bin/env bash
# Shards + merge give the unsharded run's files, byte for byte except wall times; bad shard
# arguments and incomplete, foreign or duplicated shards fail cleanly (exit 2, nothing written).
#   bash shard_merge.sh VSRUN TESTS_SPECS_DIR SCRATCH_DIR
set -uo pipefail
. "$(dirname "$0")/lib.bash"
rm -rf "$S" && mkdir -p "$S"
V() { "$VSRUN" "$@" --quiet --no-plots --no-telemetry; }

# 4 magnitudes x 2 depths x 2 sigmas x 3 trials = 48 episodes; gains tuned by simulation (the
# tuning must come out the same in every shard); two recorded cells (4 trajectories).
cat > "$S/small.yaml" <<'YAML'
name: small
seed: 11
task:
  kind: optical_axis_rotation
  magnitudes: [30, 90, 150, 200]
controllers: [ibvs]
depth: [true, goal]
noise:
  sigma_px: [0.0, 0.5]
  trials: 3
gains: auto
record:
  - {controller: ibvs, magnitude: 90, depth: true, sigma_px: 0.0}
  - {controller: ibvs, magnitude: 200, depth: goal, sigma_px: 0.5, trial: [0, 2, 1]}
# Expectations are judged on the whole grid: the merge writes expectations.csv.
expect:
  - id: small_rotations_converge
    claim: true depth zeroes the error at 30-90 deg
    where: {depth: true, magnitude: {from: 30, to: 90}}
    outcome: converged
  - id: made_up
    claim: a deliberately wrong claim, recorded as a known difference
    where: {magnitude: 30}
    success_rate: {max: 0.0}
    status: known_difference
    reason: to check that merged verdicts equal unsharded ones
YAML
GRID=48

# Same results except wall_us (column 14 of episodes.csv) and the manifest's wall_s/timings and
# episodes.csv sha256 (it covers wall_us; the file itself is compared without it).
same_results() {  # WHOLE MERGED
  local a=$1 b=$2 f ok=0
  for f in summary.csv resolved_spec.yaml expectations.csv; do
    cmp -s "$a/$f" "$b/$f" || { echo "  $f differs:"; diff "$a/$f" "$b/$f" | head -5; ok=1; }
  done
  [ "$(head -1 "$a/episodes.csv" | cut -d, -f14)" = wall_us ] || { echo "  wall_us is not column 14"; ok=1; }
  cmp -s <(cut -d, -f1-13,15- "$a/episodes.csv") <(cut -d, -f1-13,15- "$b/episodes.csv") ||
    { echo "  episodes.csv differs:"; diff <(cut -d, -f1-13,15- "$a/episodes.csv") <(cut -d, -f1-13,15- "$b/episodes.csv") | head -5; ok=1; }
  local strip=(-e '/"episodes.csv": "/d' -e '/"wall_s":/d' -e '/"timings": {/,/}/d')
  cmp -s <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") ||
    { echo "  manifest.json differs:"; diff <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") | head -10; ok=1; }
  diff -r "$a/trajectories" "$b/trajectories" >/dev/null || { echo "  trajectories differ"; ok=1; }
  [ "$(ls "$a/trajectories" | wc -l)" = 4 ] || { echo "  expected 4 trajectories"; ok=1; }
  [ "$(cd "$a" && ls | grep -v '^shards$')" = "$(cd "$b" && ls | grep -v '^shards$')" ] ||
    { echo "  file lists differ: $(cd "$a" && ls | tr '\n' ' ') vs $(cd "$b" && ls | tr '\n' ' ')"; ok=1; }
  return $ok
}

V "$S/small.yaml" --out "$S/whole1" --threads 1 >/dev/null || fail "unsharded run (1 thread)"
V "$S/small.yaml" --out "$S/whole2" --threads 2 >/dev/null || fail "unsharded run (2 threads)"

# Several N: 1, a few, the grid size, more than the grid (empty shards).
for N in 1 2 3 7 $GRID $((GRID + 5)); do
  for K in $(seq 1 $N); do
    V "$S/small.yaml" --shard "$K/$N" --out "$S/n$N" --threads 1 >/dev/null || fail "shard $K/$N"
  done
  out=$("$VSRUN" merge "$S/n$N/small" --no-plots 2>&1) || fail "merge N=$N: $out"
  same_results "$S/whole1/small" "$S/n$N/small" || fail "N=$N: merged != unsharded"
  if [ $N = 1 ]; then  # --shard 1/1 is the whole grid: the unsharded files, nothing to merge
    echo "$out" | grep -q "nothing to merge" || fail "N=1: $out"
    continue
  fi
  [ "$(ls "$S/n$N/small/shards" | wc -l)" = "$N" ] || fail "N=$N: shards/ not kept"
  [ -z "$(ls -A "$S/n$N" | grep -v '^small$')" ] || fail "N=$N: left behind: $(ls -A "$S/n$N")"
done
# Two threads per shard against two threads unsharded (the manifests' threads agree too).
for K in 1 2 3; do V "$S/small.yaml" --shard "$K/3" --out "$S/t2" --threads 2 >/dev/null || fail "t2 shard $K"; done
"$VSRUN" merge "$S/t2/small" --no-plots >/dev/null 2>&1 || fail "merge t2"
same_results "$S/whole2/small" "$S/t2/small" || fail "2 threads: merged != unsharded"

# Bad shard arguments: exit 2, nothing written.
for bad in 0/3 4/3 3 x/y 1/0 -1/2 2/3x; do
  out=$(V "$S/small.yaml" --shard "$bad" --out "$S/bad" 2>&1); rc=$?
  [ $rc = 2 ] || fail "--shard $bad: exit $rc, want 2"
  echo "$out" | grep -q -- "--shard" || fail "--shard $bad: no message about --shard: $out"
done
out=$(env -u SLURM_ARRAY_TASK_ID "$VSRUN" "$S/small.yaml" --shard slurm --out "$S/bad" 2>&1); rc=$?
[ $rc = 2 ] || fail "--shard slurm outside Slurm: exit $rc"
echo "$out" | grep -q SLURM_ARRAY_TASK_ID || fail "--shard slurm: $out"
out=$(SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=3 V "$S/small.yaml" --shard slurm --out "$S/senv" 2>&1) ||
  fail "--shard slurm with the array's environment: $out"
[ -f "$S/senv/small/shards/2-of-3/episodes.csv" ] || fail "--shard slurm did not write shard 2-of-3"
[ ! -e "$S/bad" ] || fail "a refused shard wrote $S/bad"

# Incomplete, foreign, duplicated: exit 2 with a clear message, nothing merged, no staging left.
expect_refused() {  # FOLDER PATTERN WHAT
  local out rc
  out=$("$VSRUN" merge "$1" --no-plots 2>&1); rc=$?
  [ $rc = 2 ] || fail "$3: merge exit $rc, want 2 ($out)"
  echo "$out" | grep -q -- "$2" || fail "$3: message '$out' lacks '$2'"
  [ ! -e "$1/episodes.csv" ] && [ ! -e "$1/manifest.json" ] || fail "$3: something was merged"
  [ -z "$(ls -A "$(dirname "$1")" | grep -v "^$(basename "$1")\$")" ] || fail "$3: left behind: $(ls -A "$(dirname "$1")")"
}
for K in 1 3; do V "$S/small.yaml" --shard "$K/3" --out "$S/inc" >/dev/null; done
expect_refused "$S/inc/small" "missing 1 of 3 shards: 2-of-3" "incomplete"
V "$S/small.yaml" --shard 2/3 --out "$S/inc" --set seed=12 >/dev/null
expect_refused "$S/inc/small" "shards/2-of-3 is from a different spec" "foreign"
rm -rf "$S/inc/small/shards/2-of-3" && cp -r "$S/inc/small/shards/1-of-3" "$S/inc/small/shards/2-of-3"
expect_refused "$S/inc/small" "shards/2-of-3: its manifest says shard 1 of 3" "duplicated"
V "$S/small.yaml" --shard 1/2 --out "$S/inc" >/dev/null
expect_refused "$S/inc/small" "more than one sharding" "mixed N"
out=$("$VSRUN" merge "$S/nothing-here" 2>&1); rc=$?
[ $rc = 2 ] || fail "merge of a missing folder: exit $rc"
mkdir -p "$S/empty/small"
expect_refused "$S/empty/small" "no shards/ folder" "no shards"

# Merging again: refused without --force (exit 2), replaced with it.
out=$("$VSRUN" merge "$S/n3/small" --no-plots 2>&1); rc=$?
[ $rc = 2 ] && echo "$out" | grep -q -- --force || fail "second merge without --force: exit $rc ($out)"
"$VSRUN" merge "$S/n3/small" --no-plots --force >/dev/null 2>&1 || fail "merge --force"
same_results "$S/whole1/small" "$S/n3/small" || fail "after merge --force"

# vsrun slurm without Slurm: the scripts it writes, run by hand with the array's variables,
# give the unsharded results too (the real Slurm is tests/specs/cli/slurm_e2e.sh).
out=$("$VSRUN" slurm "$S/small.yaml" --tasks 3 --cpus 1 --out "$S/sl" --no-plots 2>&1) || fail "vsrun slurm: $out"
echo "$out" | grep -q -- "sbatch --dependency=afterok:" || fail "vsrun slurm prints no merge command: $out"
grep -q -- "^#SBATCH --array=1-3$" "$S/sl/small.slurm/array.sbatch" || fail "array.sbatch: no --array=1-3"
for K in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$K bash "$S/sl/small.slurm/array.sbatch" >/dev/null 2>&1 || fail "array.sbatch task $K"
done
bash "$S/sl/small.slurm/merge.sbatch" >/dev/null 2>&1 || fail "merge.sbatch"
same_results "$S/whole1/small" "$S/sl/small" || fail "vsrun slurm scripts: merged != unsharded"
out=$("$VSRUN" slurm "$S/small.yaml" --tasks 0 --out "$S/sl0" 2>&1); rc=$?
[ $rc = 2 ] && [ ! -e "$S/sl0" ] || fail "vsrun slurm --tasks 0: exit $rc"

finish
