#!/usr/bin/env bash
# `gains: auto` never fails silently (core/sweep/gain_tuning.h check_tuned_gains): a Python law
# that returns no rotation cannot be tuned on wz; on task 1 (which displaces wz) the run stops
# before the sweep with exit 2, naming the entry, the DOF, what the tuning tried and saw, and the
# way out, and writes nothing; on task 2 (which displaces only Tz) it runs, warns about the three
# rotations, which keep gain 0, and the manifest says how each gain was found.
#   gain_tuning_cli.sh VSRUN SOURCE_DIR WORK_DIR
set -u
vsrun=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "gain_tuning_cli: $*" >&2; exit 1; }
cp "$src/tests/suite/laws/no_rotation.py" "$work/" || exit 1
cat > "$work/task1.yaml" <<YAML
name: untunable_task1
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs, {name: mine, python: "no_rotation.py:NoRotation"}]
depth: [true]
noise: {sigma_px: 0, trials: 1}
gains: auto
YAML
sed -e 's/untunable_task1/untunable_task2/' \
    -e 's/kind: optical_axis_rotation, magnitudes: \[30, 60\]/kind: optical_axis_translation, magnitudes: [-0.2, 0.2]/' \
    "$work/task1.yaml" > "$work/task2.yaml"

"$vsrun" "$work/task1.yaml" --out "$work/out" --no-plots --quiet --no-telemetry --threads 2 \
  > "$work/task1.out" 2> "$work/task1.err"
rc=$?
[[ $rc == 2 ]] || { cat "$work/task1.err" >&2; fail "task 1: exit $rc, expected 2"; }
for part in "cannot tune wz of controller 'mine'" "the task displaces wz" "45 deg about z alone" \
            "35 gains 0.001.." "35 timeout" "the law may return no wz" "explicit gains" \
            "gains: {mine: [" "stopped before the sweep; no results written"; do
  grep -qF -- "$part" "$work/task1.err" || { cat "$work/task1.err" >&2; fail "task 1: no '$part'"; }
done
[[ ! -e $work/out/untunable_task1 ]] || fail "task 1: a results folder was written"
[[ -z $(ls -A "$work/out" 2>/dev/null | grep -v '^\.untunable_task1\.lock$') ]] \
  || { ls -A "$work/out" >&2; fail "task 1: files left in the results root"; }

"$vsrun" "$work/task2.yaml" --out "$work/out" --no-plots --quiet --no-telemetry --threads 2 \
  > "$work/task2.out" 2> "$work/task2.err" || { cat "$work/task2.err" >&2; fail "task 2 failed"; }
for dof in wx wy wz; do
  grep -qF "warning: gains: auto cannot tune $dof of controller 'mine'" "$work/task2.err" \
    || { cat "$work/task2.err" >&2; fail "task 2: no warning for $dof"; }
done
"$src/.venv/bin/python" - "$work/out/untunable_task2/manifest.json" <<'PY' || fail "task 2: manifest"
import json, sys
g = json.load(open(sys.argv[1]))["gains"]
assert g["mine"]["found"] == ["tuned"] * 3 + ["untunable"] * 3, g["mine"]
assert g["mine"]["gains"][3:] == [0, 0, 0], g["mine"]
assert g["ibvs"]["found"] == ["tuned"] * 6, g["ibvs"]
PY
echo "gain_tuning_cli: ok"
