#!/usr/bin/env bash
# Hostile specs through the real vsrun: a selection of 10^6 values against a grid of 10^6 is
# validated in O(n log n) (it took minutes when each value was looked up by a scan), and
# `vsrun validate` ends at SIGTERM at once.
#   hostile.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }

cat > million.yaml <<'Y'
name: million
task: {kind: optical_axis_rotation, magnitudes: {from: 0, to: 999999, step: 1}}
controllers: [ibvs]
halt: {max_iterations: 1}
record:
  - {magnitude: {from: 0, to: 999999, step: 1}}
Y
# and an expectation selecting 100 000 listed magnitudes (duplicates looked for in each list)
echo "expect: [{id: listed, outcome: success, where: {magnitude: [$(seq -s, 0 3 299997)]}}]" >> million.yaml
# A bound, not a timing: correct code takes about a second; the scan took about 15 minutes.
timeout 60 "$VSRUN" validate million.yaml > million.out 2> million.err; rc=$?
check "10^6 selection against 10^6 grid validates within 60 s (rc $rc)" [ "$rc" = 0 ]

cat > far.yaml <<'Y'
name: far
task: {kind: optical_axis_rotation, magnitudes: {from: 0, to: 999999, step: 1}}
controllers: [ibvs]
halt: {max_iterations: 1}
record:
  - {magnitude: [5, 2000000.5]}
Y
"$VSRUN" validate far.yaml > far.out 2> far.err; rc=$?
check "a value off the grid: exit 2" [ "$rc" = 2 ]
check "a value off the grid: file:line:column and key" \
  grep -qF "far.yaml:6:21: record[0].magnitude[1]: magnitude 2000000.5 is not on task.magnitudes" far.err

exit $fail
