#!/usr/bin/env bash
# A missing, empty or duplicated `controllers:` is one error, not one more per record entry or
# expectation that names a controller (checked against an empty list).
#   controllers_once.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }
cat > missing.yaml <<'Y'
name: missing
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
record: [{controller: [ibvs, kd], magnitude: 30}]
Y
cat > twice.yaml <<'Y'
name: twice
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
controllers: [kd]
record: [{controller: ibvs, magnitude: 30}]
Y
cat > ok.yaml <<'Y'
name: ok
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
record: [{controller: ibvs, magnitude: 30}]
Y
"$VSRUN" validate missing.yaml 2> e1; rc=$?
check "missing: exit 2" [ "$rc" = 2 ]
check "missing: one error" [ "$(wc -l < e1)" = 1 ]
check "missing: the error names the key" grep -q "missing.yaml:1:1: controllers: missing required key 'controllers'" e1
"$VSRUN" validate twice.yaml 2> e2; rc=$?
check "duplicated: exit 2" [ "$rc" = 2 ]
check "duplicated: one error" [ "$(wc -l < e2)" = 1 ]
check "duplicated: the error is at the second key" grep -q "twice.yaml:4:1: controllers: duplicate key" e2
"$VSRUN" validate ok.yaml --set 'controllers=[]' 2> e3; rc=$?
check "emptied by --set: exit 2" [ "$rc" = 2 ]
check "emptied by --set: one error" [ "$(wc -l < e3)" = 1 ]
check "emptied by --set: the error names --set" grep -q "^--set:1:13: controllers: empty list" e3
"$VSRUN" validate ok.yaml --set 'controllers=[kd]' 2> e4; rc=$?
check "a record naming a controller not run: exit 2" [ "$rc" = 2 ]
check "a record naming a controller not run: the error names it" grep -q "controller 'ibvs' is not in controllers (expected one of: kd)" e4
cat e1 e2 e3 e4
exit $fail
