#!/usr/bin/env bash
# Specs whose run would be a wrong answer are errors: a camera that cannot move (zero gains for
# the DOF the task displaces, or intrinsics that put every feature at 0 px) would report 100%
# "success"; a --set index past any list is an error that does not call it a wrong type.
#   wrong_answers.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"

# 14. Zero gains for the DOF the task needs.
cat > zero.yaml <<'Y'
name: zero
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
gains: {auto: false, ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0]}
Y
"$VSRUN" validate zero.yaml 2>err.txt >/dev/null; check "zero wz gain for a rotation about the optical axis" 2 $?
grep -q "zero.yaml:4:.*gains.ibvs\[5\]: the gain of wz is 0" err.txt; rc=$?; check "... named at the gain ($(cat err.txt))" 0 $rc
sed 's/0.1, 0.1, 0.1, 0.1, 0.1, 0\]/0, 0, 0, 0, 0, 0.1]/' zero.yaml > other_zero.yaml
"$VSRUN" validate other_zero.yaml >/dev/null 2>&1; check "zero gains for DOFs the task does not displace are fine" 0 $?
# A focal length that makes every feature 0 px (the shortest lens on the largest pixels).
printf 'name: tiny\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\ncamera: {focal_length_m: 0.0001, pixel_size_m: 0.01}\n' > tiny.yaml
"$VSRUN" validate tiny.yaml 2>err.txt >/dev/null; check "focal length 0.01 px" 2 $?
grep -q "tiny.yaml:4:26: camera.focal_length_m: the target's corners are" err.txt; rc=$?; check "... named ($(cat err.txt))" 0 $rc

# 15. A --set index past any list says so (not "wrong type").
printf 'name: setidx\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\nrecord: [{controller: ibvs}]\n' > setidx.yaml
"$VSRUN" validate setidx.yaml --set 'record[999999999999]=1' 2>err.txt >/dev/null; check "--set record[999999999999]" 2 $?
grep -q "wrong type" err.txt; rc=$?; check "... not 'wrong type' ($(cat err.txt))" 1 $rc
finish
