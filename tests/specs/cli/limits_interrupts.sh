#!/usr/bin/env bash
# What a spec may ask for is bounded, and vsrun stops when told to: huge iteration counts and
# recordings are spec errors, running out of memory is an orderly exit 1, SIGINT/SIGTERM are
# honoured inside gain tuning, inside one long episode and while figures are drawn, and no
# input (aliases, /dev/zero, millions of keys, deep nesting) takes more than a moment to answer.
#   limits_interrupts.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"
HEAD='name: lim
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
gains: {ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}
telemetry: {enabled: false}'

# 8. Iterations and recorded rows are bounded; an allocation failure is an orderly exit 1.
printf '%s\nhalt: {max_iterations: 2000000000, converged_px: 1e-300, steady_px: 0}\nrecord: [{}]\n' "$HEAD" > iters.yaml
"$VSRUN" validate iters.yaml 2>err.txt >/dev/null; check "max_iterations 2e9 refused" 2 $?
grep -q "iters.yaml:6:24: halt.max_iterations" err.txt; check "... with file:line:column" 0 $?
printf '%s\nhalt: {max_iterations: 100000, converged_px: 1e-300, steady_px: 0}\nnoise: {sigma_px: [0, 1], trials: 10}\nrecord: [{trial: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}]\n' "$HEAD" > rows.yaml
"$VSRUN" validate rows.yaml 2>err.txt >/dev/null; check "4M recorded rows refused" 2 $?
grep -q "rows.yaml:8:.*record: the recorded episodes may keep 4000040 trajectory rows" err.txt; rc=$?; check "... says how many ($(cat err.txt))" 0 $rc
printf '%s\ngains: {auto: {iterations: 2000000000}}\n' "$(echo "$HEAD" | grep -v gains)" > tune_big.yaml
"$VSRUN" validate tune_big.yaml 2>/dev/null >/dev/null; check "gains.auto.iterations 2e9 refused" 2 $?
# Recorded rows stream to their files: 600,000 of them (once 1.3 GB of rows in memory, an
# orderly out-of-memory exit 1 within 400 MB) run within 400 MB of address space.
printf '%s\nhalt: {max_iterations: 100000, converged_px: 1e-300, steady_px: 0}\nnoise: {trials: 3}\nrecord: [{trial: [0, 1, 2]}]\n' "$HEAD" > oom.yaml
(ulimit -v 400000; exec "$VSRUN" oom.yaml --out out --threads 1 --no-plots -q 2>err.txt >/dev/null); rc=$?
check "600,000 recorded rows within 400 MB: exit 0 ($(tail -1 err.txt))" 0 $rc
check "... every trajectory written" 6 "$(ls out/lim/trajectories 2>/dev/null | wc -l)"
rm -rf out

# 9. Interrupts are honoured within a moment anywhere. Times are wall-clock on a loaded machine:
# the bound checked is 3 s (the target is 0.5 s).
elapsed_ms() { echo $(( ($(date +%s%N) - $1) / 1000000 )); }
interrupt() { # SIGNAL WHAT expected_rc -- vsrun args...
  local sig=$1 what=$2 want=$3; shift 4
  "$VSRUN" "$@" 2>"$S/int.err" >/dev/null & local pid=$!
  sleep 1.5
  local t0; t0=$(date +%s%N)
  kill -"$sig" $pid; wait $pid; local rc=$?
  local ms; ms=$(elapsed_ms "$t0")
  check "SIG$sig during $what: exit" "$want" $rc
  [ "$ms" -lt 3000 ]; check "SIG$sig during $what: stopped in ${ms} ms" 0 $?
}
printf '%s\ngains: {auto: {iterations: 10000}}\nhalt: {converged_px: 1e-300}\n' "$(echo "$HEAD" | grep -v gains)" > tune.yaml
interrupt TERM "gain tuning" 143 -- tune.yaml --out tune --no-plots -q --threads 1
interrupt INT "gain tuning" 130 -- tune.yaml --out tune --no-plots -q --threads 1
test ! -e tune/lim && test ! -e tune/.lim.tmp-*; check "an interrupted tuning writes nothing" 0 $?
cat > arm.yaml <<'Y'
name: lim
plant: {kind: puma560, frame_period_s: 0.1, physics_dt_s: 0.00001}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
depth: [true]
gains: {auto: false, ibvs: [0.001, 0.001, 0.001, 0.001, 0.001, 0.001]}
halt: {max_iterations: 100000}
telemetry: {enabled: false}
Y
interrupt INT "one long episode" 130 -- arm.yaml --out arm --no-plots -q --threads 1
interrupt TERM "one long episode" 143 -- arm.yaml --out arm --no-plots -q --threads 1
test ! -e arm/lim; check "an interrupted episode writes nothing" 0 $?
# Figures: a vsplot that takes its time; the interrupt is reported and the folder says so.
printf '#!/bin/sh\nmkdir -p "$1/figures"; touch "$1/figures/one.png"; sleep 30\n' > slowplot.sh; chmod +x slowplot.sh
printf '%s\n' "$HEAD" > quick.yaml
VSPLOT=$S/slowplot.sh interrupt INT "figures" 130 -- quick.yaml --out fig -q
test -f fig/lim/episodes.csv && test -f fig/lim/FIGURES_INCOMPLETE.txt; check "... results complete, figures marked incomplete" 0 $?

# 10. Inputs made to cost a reader minutes and gigabytes (an alias expanded a million times,
# 800,000 keys, 1,000 errors, nesting 5,000 deep, a second document, a NUL byte, /dev/zero) are
# refused within 20 s and 1.5 GB each, exit 2 at file:line:column, the limit named.
python3 - <<'P'
base = "name: bomb\ntask: {kind: optical_axis_rotation, magnitudes: [30, 60]}\ncontrollers: [ibvs]\n"
open("alias.yaml", "w").write(base + "x: &m [" + ",".join(str(i) for i in range(10000)) + "]\nrecord:\n" +
                              "".join("  - {magnitude: *m}\n" for _ in range(100000)))
open("keys.yaml", "w").write(base + "".join("k%d: 1\n" % i for i in range(800000)))
open("many_errors.yaml", "w").write(base + "".join("k%d: 1\n" % i for i in range(1000)))
open("flow.yaml", "w").write(base + "x: " + "[" * 5000 + "]" * 5000 + "\n")
open("docs.yaml", "w").write(base + "---\nname: other\n")
open("nul.yaml", "wb").write((base + 'description: "a\0b"\n').encode())
P
for f in alias.yaml keys.yaml flow.yaml docs.yaml nul.yaml /dev/zero; do
  (ulimit -v 1500000; exec timeout 20 "$VSRUN" validate "$f" 2>err.txt >/dev/null); rc=$?
  check "validate $f: exit ($(head -c 200 err.txt))" 2 $rc
  grep -q "^$f:[0-9]*:[0-9]*: " err.txt; check "validate $f: file:line:column" 0 $?
done
grep -q "more than 200000 YAML nodes" <(timeout 20 "$VSRUN" validate alias.yaml 2>&1); check "aliases: the expansion is named" 0 $?
grep -q "larger than 4 MiB" <("$VSRUN" validate /dev/zero 2>&1); check "/dev/zero: the size limit is named" 0 $?
grep -q "docs.yaml:5:1: a second YAML document" <("$VSRUN" validate docs.yaml 2>&1); check "a second document is refused" 0 $?
grep -q "nul.yaml:4:16: a NUL byte" <("$VSRUN" validate nul.yaml 2>&1); check "a NUL byte is named as one" 0 $?
grep -q "nesting deeper than 64" <("$VSRUN" validate flow.yaml 2>&1); check "deep nesting is named" 0 $?
"$VSRUN" validate many_errors.yaml 2>err.txt; check "1000 unknown keys" 2 $?
check "... the first 50 errors and a count" 51 "$(wc -l < err.txt)"
grep -q "and 950 more errors" err.txt; check "... the count says 950 more" 0 $?

# 11. A value twice in a grid is a spec error (its episodes would run and count twice).
printf 'name: dup\ntask: {kind: optical_axis_rotation, magnitudes: [30, 30, 60]}\ncontrollers: [ibvs]\n' > dup.yaml
"$VSRUN" validate dup.yaml 2>err.txt >/dev/null; check "duplicate magnitude refused" 2 $?
grep -q "dup.yaml:2:54: task.magnitudes\[1\]: duplicate value 30" err.txt; rc=$?; check "... at the second one ($(cat err.txt))" 0 $rc
printf 'name: dup\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\nnoise: {sigma_px: [0, 0.5, 0.5]}\n' > dup2.yaml
"$VSRUN" validate dup2.yaml 2>/dev/null >/dev/null; check "duplicate sigma refused" 2 $?
finish
