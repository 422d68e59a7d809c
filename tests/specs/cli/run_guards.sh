#!/usr/bin/env bash
# A run beside the other runs of its study and against mistaken or hostile input: a whole run,
# a merge and the shards of one study exclude each other as they should, a study's journal is
# no other study's and is not discarded unasked, --threads is bounded, a spec's telemetry stays
# on the machine, messages escape control bytes, a results root the system refuses is exit 1,
# --lcm-log on a FIFO and a figure drawer that ignores SIGTERM cannot hang vsrun.
#   run_guards.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"
V() { "$VSRUN" "$@" --no-plots -q; }
spec() { # name [extra yaml]
  printf 'name: %s\ntask: {kind: optical_axis_rotation, magnitudes: [30, 60]}\ncontrollers: [ibvs]\ngains: {ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}\ntelemetry: {enabled: false}\n%s\n' "$1" "${2:-}"
}
# Episodes that run to 100,000 iterations each (0.1-0.2 s on an idle machine), 160 of them (20 in
# a shard of 8): a run that lasts until it is stopped.
LONG='halt: {max_iterations: 100000, converged_px: 1e-300, steady_px: 0}
noise: {sigma_px: [0.5], trials: 80}'
wait_for() { for _ in $(seq 200); do [ -e "$1" ] && return 0; sleep 0.05; done; return 1; }
stop() { kill -INT "$1" 2>/dev/null; wait "$1" 2>/dev/null; }

# 1. One exclusion per study, shards included (a shard beside `vsrun c4.yaml --force` once
# lost its folder to the whole run's commit).
spec c4 "$LONG" > c4.yaml
"$VSRUN" c4.yaml --out R --threads 1 --force --no-plots -q 2>/dev/null & whole=$!  # vsrun itself: signals reach it
wait_for R/.c4.lock || fail "the whole run took no lock"
V c4.yaml --out R --shard 1/2 2>err.txt; check "a shard beside a whole run: refused" 2 $?
grep -q "in use by another vsrun (PID $whole)" err.txt; rc=$?; check "... naming the whole run ($(cat err.txt))" 0 $rc
"$VSRUN" merge R/c4 --no-plots 2>/dev/null; check "a merge beside a whole run: refused" 2 $?
stop $whole
"$VSRUN" c4.yaml --out R --threads 1 --shard 1/2 --force --no-plots -q 2>/dev/null & shard1=$!
wait_for "R/.c4@1-of-2.lock" || fail "the shard took no lock of its own"
V c4.yaml --out R --force 2>err.txt; check "a whole run beside a shard: refused" 2 $?
grep -q "in use by a run of its shards" err.txt; rc=$?; check "... saying so ($(cat err.txt))" 0 $rc
V c4.yaml --out R --shard 1/2 --force 2>/dev/null; check "the same shard twice: refused" 2 $?
V c4.yaml --out R --shard 2/2 --force --set noise.trials=1 --set halt.max_iterations=10 2>err.txt >/dev/null
rc=$?; check "another shard runs side by side ($(cat err.txt))" 0 $rc
kill -0 $shard1 2>/dev/null; check "... while the first still runs" 0 $?
stop $shard1
test -d R/c4/shards/2-of-2; check "... and its folder is kept" 0 $?

# 2. Study a.3-of-8 (a valid name) has its own journal: running it leaves shard 3/8 of study
# a's interrupted journal alone, and a run that would discard a journal refuses unless --force.
spec a "$LONG" > a.yaml
"$VSRUN" a.yaml --out J --threads 1 --shard 3/8 --no-plots -q 2>/dev/null & pid=$!
for _ in $(seq 200); do ls -A J 2>/dev/null | grep -q 'journal$' && break; sleep 0.05; done
sleep 0.5; stop $pid
journal=$(ls -A J | grep 'journal$'); check "the interrupted shard left one journal" 1 "$(echo "$journal" | grep -c .)"
cp "J/$journal" journal.before
spec a.3-of-8 > a38.yaml
V a38.yaml --out J 2>err.txt >/dev/null; rc=$?; check "study a.3-of-8 runs ($(cat err.txt))" 0 $rc
cmp -s "J/$journal" journal.before; check "... and shard 3/8 of a keeps its journal" 0 $?
spec kept > kept.yaml
mkdir -p K; printf 'vsbench-journal 3 (header)\n12 0 (an episode)\n' > K/.kept.journal
V kept.yaml --out K 2>err.txt; check "a run over an interrupted run's journal: refused" 2 $?
grep -q "journal of an interrupted run.*--resume.*--force" err.txt; rc=$?; check "... saying what to do ($(cat err.txt))" 0 $rc
test "$(tail -1 K/.kept.journal)" = "12 0 (an episode)" && test ! -e K/kept; check "... journal kept, nothing written" 0 $?
V kept.yaml --out K --force 2>/dev/null >/dev/null; check "--force starts over" 0 $?
test ! -e K/.kept.journal; check "... and discards the journal" 0 $?

# 3. --threads is bounded: a clear exit 2 with nothing left behind (40000 ended in
# std::terminate, leaving journal, lock and staging folder).
V kept.yaml --out T --threads 40000 2>err.txt; check "--threads 40000: exit" 2 $?
grep -q "at most" err.txt; rc=$?; check "... says the bound ($(cat err.txt))" 0 $rc
test ! -e T; check "... nothing written" 0 $?

# 4. A spec's telemetry stays on the machine: another TTL is refused at its file:line:column,
# by --set too; --lcm-url may choose one and is warned about.
spec ttl 'telemetry: {enabled: true, url: "udpm://239.255.76.67:7667?ttl=255"}' | grep -v 'enabled: false' > ttl.yaml
"$VSRUN" validate ttl.yaml 2>err.txt >/dev/null; check "spec TTL 255 refused" 2 $?
grep -q "^ttl.yaml:5:[0-9]*: telemetry.url: .*off the machine" err.txt; rc=$?; check "... at file:line:column ($(cat err.txt))" 0 $rc
"$VSRUN" validate kept.yaml --set 'telemetry.url=udpm://239.255.76.67:7667?ttl=0&ttl=-1' 2>/dev/null >/dev/null
check "a --set TTL refused" 2 $?
"$VSRUN" validate kept.yaml --set 'telemetry.url=udpm://239.255.76.67:7667?ttl=0' >/dev/null; check "ttl=0 accepted" 0 $?
V kept.yaml --out L --set telemetry.enabled=true --lcm-url 'memq://?ttl=3' 2>err.txt >/dev/null
check "--lcm-url with a TTL runs" 0 $?
grep -q "warning: --lcm-url memq://?ttl=3: ttl=3 sends telemetry off this machine" err.txt; rc=$?; check "... warned about ($(cat err.txt))" 0 $rc

# 5. Control bytes in a message are escaped: a name with ESC sequences and a NUL reaches the
# terminal as \x1b and \x00, not as a title change and a screen clear.
printf 'name: "x\\e]0;pwned\\a\\e[2J\\0y"\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\n' > esc.yaml
"$VSRUN" validate esc.yaml 2>err.txt >/dev/null; check "a name with control bytes refused" 2 $?
LC_ALL=C grep -q $'[\x01-\x08\x0b-\x1f\x7f]' err.txt; check "... no control byte printed" 1 $?
test "$(tr -d '\000' < err.txt | wc -c)" = "$(wc -c < err.txt)"; check "... no NUL printed" 0 $?
grep -qF 'x\x1b]0;pwned\x07\x1b[2J\x00y' err.txt; rc=$?; check "... each escaped ($(cat err.txt))" 0 $rc

# 6. A results root the system refuses is a failed run (exit 1), not a spec error (exit 2).
mkdir -p ro; chmod 555 ro
if [ "$(id -u)" = 0 ]; then as_other=(setpriv --reuid=65534 --regid=65534 --clear-groups); else as_other=(); fi
"${as_other[@]}" "$VSRUN" kept.yaml --out ro/results --no-plots -q 2>err.txt; check "an unwritable results root: exit" 1 $?
grep -q "Permission denied" err.txt; rc=$?; check "... says why ($(cat err.txt))" 0 $rc

# 7. --lcm-log on a FIFO is refused at once (open() blocked until a reader came).
mkfifo fifo
timeout 10 "$VSRUN" kept.yaml --out F --lcm-log fifo --force --no-plots -q 2>err.txt; check "--lcm-log on a FIFO: exit" 2 $?
grep -q "not a regular file" err.txt; rc=$?; check "... says so ($(cat err.txt))" 0 $rc

# 8. A figure drawer that ignores SIGTERM is killed after its grace period.
printf '#!/bin/sh\ntrap "" TERM\nsleep 30\n' > stubborn.sh; chmod +x stubborn.sh
VSPLOT=$S/stubborn.sh "$VSRUN" kept.yaml --out G -q 2>/dev/null >/dev/null & pid=$!
wait_for G/kept/manifest.json; sleep 0.3
t0=$(date +%s%N); kill -INT $pid; wait $pid; rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
check "SIGINT while a stubborn drawer draws: exit" 130 $rc
[ "$ms" -lt 3000 ]; check "... stopped in $ms ms" 0 $?
test -f G/kept/FIGURES_INCOMPLETE.txt; check "... figures marked incomplete" 0 $?
finish
