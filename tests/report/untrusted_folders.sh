#!/usr/bin/env bash
# The commands around a run, where the exit code of vsrun itself is the point: report,
# compare and merge write nothing through a link and replace nothing without --force, refuse a
# linked, FIFO or device file in a results folder at once, name the file, line and column of a
# malformed table, run no shell on a folder name, merge into the folder whose shards it read
# (resolved as the kernel resolves `L/..`), and stop on SIGINT within half a second with exit
# 130 and nothing written; slurm refuses control characters in what it writes into scripts.
# (The readers' tables of cases are in-process: tests/unit/results_commands_test.cpp.)
#   untrusted_folders.sh VSRUN SCRATCH
set -u
VSRUN=$1; S=$2
rm -rf "$S"; mkdir -p "$S"; cd "$S"
fail=0
check() {  # description, then a command that must succeed
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}
V() { "$VSRUN" "$@" --quiet --no-plots --no-telemetry; }
# Milliseconds since the epoch.
ms() { date +%s%3N; }

cat > two.yaml <<'Y'
name: two
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs, {name: ibvs_desired, law: ibvs, options: {interaction: desired}}]
noise: {sigma_px: [0, 0.5], trials: 2}
gains: {auto: false, ibvs: 0.1, ibvs_desired: 0.1}
halt: {max_iterations: 60}
expect:
  - {id: converges, paper: "4.1", claim: it converges, outcome: converged}
Y
V two.yaml --out R >/dev/null; rc=$?
[ $rc = 0 ] || [ $rc = 3 ] || { echo "FAIL: vsrun two.yaml: exit $rc"; exit 1; }

# --- report: never through a link, never replacing without --force.
echo precious > victim
ln -s "$S/victim" R/REPRODUCTION.md
"$VSRUN" report R > /dev/null 2> report_link.err; rc=$?
check "report onto a link: exit 2" [ $rc = 2 ]
check "... the victim is untouched" [ "$(cat victim)" = precious ]
check "... the message says link" grep -q "symbolic link" report_link.err
"$VSRUN" report R --force > /dev/null 2>&1; rc=$?
check "report --force onto a link: exit 2 (a link is never replaced)" [ $rc = 2 ]
check "... the victim is untouched" [ "$(cat victim)" = precious ]
rm R/REPRODUCTION.md
"$VSRUN" report R > /dev/null; rc=$?
check "report: exit 0, written" [ $rc = 0 ] && [ -f R/REPRODUCTION.md ] && [ ! -L R/REPRODUCTION.md ]
"$VSRUN" report R > /dev/null 2> report_again.err; rc=$?
check "report again without --force: exit 2" [ $rc = 2 ]
check "... saying --force" grep -q -- "--force" report_again.err
"$VSRUN" report R --force > /dev/null; rc=$?
check "report again with --force: exit 0" [ $rc = 0 ]
check "no staged file left" [ -z "$(ls -A R | grep tmp-)" ]

# --- report: a short row of expectations.csv is an error at its line, not a crash.
mkdir -p short && cp -r R/two short/
printf 'id,paper,claim,status,verdict,measured,selected,reason\nx\n' > short/two/expectations.csv
"$VSRUN" report short > /dev/null 2> short.err; rc=$?
check "short expectations row: exit 2 (was a segfault)" [ $rc = 2 ]
check "... at its line" grep -qF "short/two/expectations.csv:2: 1 fields, the header has 8" short.err

# --- report and compare: a manifest or table linked to /dev/zero, or a FIFO, refused at once.
for kind in zero fifo; do
  rm -rf $kind; mkdir -p $kind && cp -r R/two $kind/
  rm $kind/two/manifest.json $kind/two/episodes.csv
  if [ $kind = zero ]; then
    ln -s /dev/zero $kind/two/manifest.json; ln -s /dev/zero $kind/two/episodes.csv
  else
    mkfifo $kind/two/manifest.json $kind/two/episodes.csv
  fi
  t0=$(ms)
  timeout -k 2 10 "$VSRUN" report $kind > /dev/null 2> $kind.report.err; rc=$?
  check "report, manifest.json a $kind: exit 2 at once ($(( $(ms) - t0 )) ms)" [ $rc = 2 ]
  check "... naming it" grep -qF "$kind/two/manifest.json" $kind.report.err
  t0=$(ms)
  timeout -k 2 10 "$VSRUN" compare $kind/two --controllers ibvs,ibvs_desired --no-plots > /dev/null 2> $kind.compare.err; rc=$?
  check "compare, episodes.csv a $kind: exit 2 at once ($(( $(ms) - t0 )) ms)" [ $rc = 2 ]
  check "... naming it" grep -qF "$kind/two/episodes.csv" $kind.compare.err
done

# --- compare: no shell on a folder name.
evil="R/x';touch pwned;'y"
cp -r R/two "$evil"
"$VSRUN" compare "$evil" --controllers ibvs,ibvs_desired > compare_evil.out 2>&1; rc=$?
check "compare of a folder named with a quote: exit 0" [ $rc = 0 ]
check "... ran no command" [ ! -e pwned ] && [ ! -e R/pwned ]
check "... wrote beside it" [ -f "R/compare_x';touch pwned;'y_ibvs_vs_ibvs_desired/compare.csv" ]

# --- compare: an existing output is replaced only with --force, as a whole (never through
# the links planted in it), and nothing is staged there after.
V two.yaml --out R2 >/dev/null
"$VSRUN" compare R/two --controllers ibvs,ibvs_desired --out C --no-plots > /dev/null || fail=1
"$VSRUN" compare R/two --controllers ibvs,ibvs_desired --out C --no-plots > /dev/null 2> c_again.err; rc=$?
check "compare onto an existing output: exit 2" [ $rc = 2 ]
rm C/compare.csv; ln -s "$S/victim" C/compare.csv
"$VSRUN" compare R/two --controllers ibvs,ibvs_desired --out C --no-plots --force > /dev/null; rc=$?
check "compare --force over planted links: exit 0" [ $rc = 0 ]
check "... the victim is untouched" [ "$(cat victim)" = precious ]
check "... compare.csv is a file of its own" [ -f C/compare.csv ] && [ ! -L C/compare.csv ]
ln -s "$S/C" CL
"$VSRUN" compare R/two --controllers ibvs,ibvs_desired --out CL --no-plots --force > /dev/null 2>&1; rc=$?
check "compare --force onto a link to a folder: exit 2" [ $rc = 2 ]

# --- compare: iterations nan, an unknown outcome: refused with file:line and column.
mkdir -p bad && cp -r R/two bad/
awk -F, -v OFS=, 'NR == 3 {$9 = "nan"} {print}' R/two/episodes.csv > bad/two/episodes.csv
"$VSRUN" compare bad/two --controllers ibvs,ibvs_desired --no-plots > /dev/null 2> nan.err; rc=$?
check "compare, iterations nan: exit 2" [ $rc = 2 ]
check "... at file:line and column" grep -qF "bad/two/episodes.csv:3: column 'iterations': 'nan'" nan.err
awk -F, -v OFS=, 'NR == 4 {$8 = "victory"} {print}' R/two/episodes.csv > bad/two/episodes.csv
"$VSRUN" compare bad/two --controllers ibvs,ibvs_desired --no-plots > /dev/null 2> outcome.err; rc=$?
check "compare, an unknown outcome: exit 2" [ $rc = 2 ]
check "... at file:line and column" grep -qF "bad/two/episodes.csv:4: column 'outcome': 'victory'" outcome.err

# --- merge P/L/../two (L a link to Q/sub): the shards of Q/two are merged into Q/two; the
# folder P/two, which a text normalization would name, is left alone.
mkdir -p P Q/sub
for k in 1 2; do V two.yaml --out Q --shard $k/2 > /dev/null; done
ln -s "$S/Q/sub" P/L
mkdir -p P/two && echo mine > P/two/keep.txt
"$VSRUN" merge P/L/../two --force --no-plots > merge_link.out 2>&1; rc=$?
check "merge P/L/../two: exit 0 or 3 (merged)" [ $rc = 0 ] || [ $rc = 3 ]
check "... into Q/two" [ -f Q/two/manifest.json ] && [ -d Q/two/shards ]
check "... P/two untouched" [ "$(ls P/two)" = keep.txt ] && [ "$(cat P/two/keep.txt)" = mine ]

# --- merge stops on SIGINT within half a second, exit 130, nothing written: a shard lists a
# 3 GiB file (sparse: seconds to read and hash) which the merge is reading when interrupted.
mkdir -p M
for k in 1 2; do V two.yaml --out M --shard $k/2 > /dev/null; done
truncate -s 3G M/two/shards/1-of-2/trajectories_big.csv 2>/dev/null ||
  { : > M/two/shards/1-of-2/trajectories_big.csv; truncate -s 3G M/two/shards/1-of-2/trajectories_big.csv; }
python3 - M/two/shards/1-of-2/manifest.json <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
m["files"]["trajectories_big.csv"] = "0" * 64
json.dump(m, open(sys.argv[1], "w"), indent=2)
PY
"$VSRUN" merge M/two --no-plots > merge_int.out 2>&1 &
pid=$!
sleep 0.3
t0=$(ms); kill -INT $pid; wait $pid; rc=$?; dt=$(( $(ms) - t0 ))
check "merge, SIGINT while reading: exit 130 (was 0 or 2 after the whole read)" [ $rc = 130 ]
check "... within 500 ms of the signal ($dt ms, load $(cut -d' ' -f1 /proc/loadavg))" [ $dt -lt 500 ]
check "... nothing written" [ ! -e M/two/manifest.json ] && [ -z "$(ls -A M | grep merge-)" ]

# --- slurm: a newline or other control character in a value written into the job scripts is
# refused (exit 2), before anything is written; other characters are quoted.
"$VSRUN" slurm two.yaml --tasks 2 --out SL --partition $'gpu\nrm -rf ~' > /dev/null 2> slurm.err; rc=$?
check "slurm --partition with a newline: exit 2" [ $rc = 2 ]
check "... saying why" grep -q -- "--partition holds a control character" slurm.err
check "... nothing written" [ ! -e SL ]
"$VSRUN" slurm two.yaml --tasks 2 --out SL --time $'1:00\r' > /dev/null 2>&1; rc=$?
check "slurm --time with a carriage return: exit 2" [ $rc = 2 ]
"$VSRUN" slurm two.yaml --tasks 2 --out SL --partition 'a"b #c' > /dev/null; rc=$?
check "slurm --partition with a quote: exit 0" [ $rc = 0 ]
check "... written quoted" grep -qxF '#SBATCH --partition="a\"b #c"' SL/two.slurm/array.sbatch

exit $fail
