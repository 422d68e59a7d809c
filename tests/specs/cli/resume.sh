#!/usr/bin/env bash
# Interrupted sweeps resume: a real vsrun killed with SIGKILL halfway, then run with
# --resume, gives the uninterrupted run's files byte for byte except wall times (episodes.csv
# column 14, wall_us); SIGINT and SIGTERM exit 130 and leave neither a results folder nor a
# staging folder; resuming with a changed spec is refused with a clear message and exit 2.
#   bash resume.sh VSRUN TESTS_SPECS_DIR SCRATCH_DIR
set -uo pipefail
. "$(dirname "$0")/lib.bash"
rm -rf "$S" && mkdir -p "$S"
TRIALS=8
V() { "$VSRUN" "$@" --set noise.trials=$TRIALS --quiet --no-plots --no-telemetry; }

# 13 magnitudes x 3 depths x 4 sigmas x TRIALS trials of IBVS, two recorded cells (recorded
# episodes are not journaled: they are rerun on resume). Explicit gains: no tuning, so the
# sweep starts at once and the kill lands in the sweep. No steady rule and a tiny threshold:
# most episodes run all 300 iterations, so that the sweep lasts long enough to be interrupted.
cat > "$S/long.yaml" <<'YAML'
name: long
seed: 7
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 15}
controllers: [ibvs]
depth: [true, goal, initial]
noise:
  sigma_px: [0.0, 0.3, 0.6, 1.0]
  trials: 8
gains:
  auto: false
  ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
halt: {converged_px: 1.0e-6, steady_px: 0, max_iterations: 300}
record:
  - {controller: ibvs, magnitude: 90, depth: true, sigma_px: 0.0}
  - {controller: ibvs, magnitude: 180, depth: goal, sigma_px: 0.6, trial: [0, 5]}
YAML

# The reference run, with trials doubled until it takes a second or more (a release build is
# ~15x faster than a sanitized one): the kill below must land in the middle of the sweep.
for _ in 1 2 3 4 5 6; do
  t0=$(date +%s%N)
  V "$S/long.yaml" --out "$S/ref" --threads 2 --force >/dev/null || fail "the uninterrupted run"
  [ $(($(date +%s%N) - t0)) -ge 1000000000 ] && break
  TRIALS=$((TRIALS * 2))
done
GRID=$((13 * 3 * 4 * TRIALS))
JOURNALED=$((GRID - 3))  # the three recorded episodes are not journaled
echo "resume: $GRID episodes ($TRIALS trials) per run"

episodes_in() { [ -f "$1" ] && echo $(($(wc -l < "$1") - 1)) || echo 0; }  # JOURNAL

# Same results except wall_us (column 14 of episodes.csv) and, in the manifest, episodes.csv's
# sha256 (it covers wall_us), the timings,
# resumed_episodes and iterations (the servo iterations this process ran: fewer on a resume).
same_results() {  # A B
  local a=$1 b=$2 f ok=0
  for f in summary.csv resolved_spec.yaml; do
    cmp -s "$a/$f" "$b/$f" || { echo "  $f differs:"; diff "$a/$f" "$b/$f" | head -5; ok=1; }
  done
  [ "$(head -1 "$a/episodes.csv" | cut -d, -f14)" = wall_us ] || { echo "  wall_us is not column 14"; ok=1; }
  [ "$(wc -l < "$a/episodes.csv")" = $((GRID + 1)) ] || { echo "  $a/episodes.csv has $(wc -l < "$a/episodes.csv") lines"; ok=1; }
  cmp -s <(cut -d, -f1-13,15- "$a/episodes.csv") <(cut -d, -f1-13,15- "$b/episodes.csv") ||
    { echo "  episodes.csv differs:"; diff <(cut -d, -f1-13,15- "$a/episodes.csv") <(cut -d, -f1-13,15- "$b/episodes.csv") | head -5; ok=1; }
  local strip=(-e '/"episodes.csv": "/d' -e '/"wall_s":/d' -e '/"timings": {/,/}/d' -e '/"resumed_episodes":/d' -e '/"iterations":/d')
  cmp -s <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") ||
    { echo "  manifest.json differs:"; diff <(sed "${strip[@]}" "$a/manifest.json") <(sed "${strip[@]}" "$b/manifest.json") | head -10; ok=1; }
  diff -r "$a/trajectories" "$b/trajectories" >/dev/null || { echo "  trajectories differ"; ok=1; }
  [ "$(ls "$a/trajectories" | wc -l)" = 3 ] || { echo "  expected 3 trajectories in $a"; ok=1; }
  return $ok
}

# Starts vsrun in the background on OUT and sends SIGNAL once the journal holds at least
# a third of the episodes (and before the end). Sets PID and RC.
interrupt() {  # OUT SIGNAL [extra vsrun args]
  local out=$1 sig=$2 n
  shift 2
  # vsrun itself, not a subshell: the signal must reach it.
  "$VSRUN" "$S/long.yaml" --out "$out" --threads 2 --set noise.trials=$TRIALS --quiet --no-plots --no-telemetry "$@" \
    >"$out.stdout" 2>"$out.stderr" &
  PID=$!
  for _ in $(seq 1 6000); do  # 60 s at most
    n=$(episodes_in "$out/.long.journal")
    [ "$n" -ge $((JOURNALED / 3)) ] && break
    kill -0 $PID 2>/dev/null || break
    sleep 0.01
  done
  kill -"$sig" $PID 2>/dev/null || fail "$sig: vsrun had already exited (grow the grid)"
  wait $PID 2>/dev/null
  RC=$?
}

[ ! -e "$S/ref/.long.journal" ] || fail "a finished run left its journal"

# SIGKILL halfway (as a crash or power loss would): the journal has what finished.
mkdir -p "$S/kill"
interrupt "$S/kill" KILL
[ $RC = 137 ] || fail "SIGKILL: exit $RC, want 137"
n=$(episodes_in "$S/kill/.long.journal")
[ "$n" -gt 0 ] && [ "$n" -lt $JOURNALED ] || fail "after SIGKILL the journal holds $n of $JOURNALED episodes (want some, not all)"
echo "resume: killed with $n of $JOURNALED journaled episodes done"
[ ! -e "$S/kill/long" ] || fail "SIGKILL left a results folder"
# A torn last line (power loss mid-write) must be ignored.
printf '12 0 4 0x1p' >> "$S/kill/.long.journal"
# (not --quiet: the resume says how many episodes it kept)
out=$("$VSRUN" "$S/long.yaml" --out "$S/kill" --threads 2 --resume --set noise.trials=$TRIALS --no-plots --no-telemetry 2>&1) ||
  fail "--resume after SIGKILL: $out"
echo "$out" | grep -q "resuming long: $n of $GRID episodes already done" ||
  fail "--resume does not say what it kept: $out"
same_results "$S/kill/long" "$S/ref/long" || fail "SIGKILL + --resume != the uninterrupted run"
grep -q "\"resumed_episodes\": $n" "$S/kill/long/manifest.json" || fail "manifest's resumed_episodes is not $n"
[ -z "$(ls -A "$S/kill" | grep -v -x -e long -e long.stdout -e long.stderr)" ] ||
  fail "left behind after resuming: $(ls -A "$S/kill")"

# SIGINT and SIGTERM: exit 130 and 143 (128 + the signal), a message, no results folder, no
# staging folder; the journal stays for --resume, which then finishes with the same results.
for sig in INT TERM; do
  mkdir -p "$S/$sig"
  interrupt "$S/$sig" $sig
  want=130; [ $sig = TERM ] && want=143
  [ $RC = $want ] || fail "SIG$sig: exit $RC, want $want"
  grep -q "interrupted after" "$S/$sig.stderr" || fail "SIG$sig: no message: $(cat "$S/$sig.stderr")"
  [ ! -e "$S/$sig/long" ] || fail "SIG$sig left a results folder"
  [ -z "$(find "$S/$sig" -maxdepth 1 -name '.long.tmp-*')" ] || fail "SIG$sig left a staging folder"
  [ "$(episodes_in "$S/$sig/.long.journal")" -gt 0 ] || fail "SIG$sig: no journal to resume from"
  V "$S/long.yaml" --out "$S/$sig" --threads 2 --resume >/dev/null 2>&1 || fail "--resume after SIG$sig"
  same_results "$S/$sig/long" "$S/ref/long" || fail "SIG$sig + --resume != the uninterrupted run"
done

# A changed spec (or a changed --set) is refused: exit 2, a clear message, nothing written,
# the journal kept as it was (the original spec can still resume).
mkdir -p "$S/changed"
interrupt "$S/changed" KILL
cp "$S/changed/.long.journal" "$S/journal.before"
# The killed run's staging folder is still there; its lock file (.long.lock, never a lock once
# its holder is dead) is vsrun's to remove.
before=$(ls -A "$S/changed" | grep -v '\.lock$')
sed 's/seed: 7/seed: 8/' "$S/long.yaml" > "$S/changed.yaml"
for how in file set; do
  if [ $how = file ]; then
    out=$(V "$S/changed.yaml" --out "$S/changed" --resume 2>&1); rc=$?
  else
    out=$("$VSRUN" "$S/long.yaml" --out "$S/changed" --resume --set noise.trials=$((TRIALS + 1)) \
          --quiet --no-plots --no-telemetry 2>&1); rc=$?
  fi
  [ $rc = 2 ] || fail "resume with a changed spec ($how): exit $rc, want 2"
  echo "$out" | grep -q "the spec changed since the interrupted run" ||
    fail "resume with a changed spec ($how): unclear message: $out"
  echo "$out" | grep -q "sha256" || fail "resume with a changed spec ($how): the message names no sha256: $out"
  [ ! -e "$S/changed/long" ] || fail "a refused resume ($how) wrote results"
  [ "$(ls -A "$S/changed" | grep -v '\.lock$')" = "$before" ] || fail "a refused resume ($how) left files: $(ls -A "$S/changed")"
  cmp -s "$S/changed/.long.journal" "$S/journal.before" || fail "a refused resume ($how) changed the journal"
done
V "$S/long.yaml" --out "$S/changed" --resume >/dev/null 2>&1 || fail "--resume with the original spec after a refusal"
same_results "$S/changed/long" "$S/ref/long" || fail "resume after a refusal != the uninterrupted run"

# --resume with no journal is an error (nothing to resume: it must not replace results as
# --force would); with --force too it is a plain run.
V "$S/long.yaml" --out "$S/fresh" --threads 2 --resume >/dev/null 2>&1
[ $? = 2 ] || fail "--resume without a journal: not exit 2"
[ ! -e "$S/fresh/long" ] || fail "--resume without a journal wrote results"
V "$S/long.yaml" --out "$S/fresh" --threads 2 --resume --force >/dev/null 2>&1 || fail "--resume --force without a journal"
same_results "$S/fresh/long" "$S/ref/long" || fail "--resume without a journal != a plain run"

finish
