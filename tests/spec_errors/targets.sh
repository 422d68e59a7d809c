#!/usr/bin/env bash
# Targets of N points through the real vsrun: each refused target key is exit 2 with its
# file:line:column and nothing written; the homography study runs on a 16-point grid without a
# controllers: key, and its refined homographies lower the transfer error of the linear DLT.
#   targets.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }

# refused NAME EXPECTED-ERROR-PREFIX: runs NAME.yaml, wants exit 2, that one error, no results.
refused() {
  local name=$1 want=$2 rc
  "$VSRUN" "$name.yaml" --out out --no-plots --quiet 2> "$name.err"; rc=$?
  check "$name: exit 2" [ "$rc" = 2 ]
  check "$name: the error names file:line:column and key" grep -qF "$want" "$name.err"
  check "$name: nothing written" [ ! -e "out/$name" ]
}

cat > two_shapes.yaml <<'Y'
name: two_shapes
study: homography
task: {kind: feature_rotation, magnitudes: 30}
target:
  square: {n_per_side: 3}
  circle: {n: 8}
Y
refused two_shapes "two_shapes.yaml:6:11: target.circle: target.circle and target.square both give"

cat > grid_side.yaml <<'Y'
name: grid_side
study: homography
task: {kind: feature_rotation, magnitudes: 30}
target: {square: {n_per_side: 12}}
Y
refused grid_side "grid_side.yaml:4:31: target.square.n_per_side: 12 is out of range"

cat > circle_n.yaml <<'Y'
name: circle_n
study: homography
task: {kind: feature_rotation, magnitudes: 30}
target: {circle: {n: 65}}
Y
refused circle_n "circle_n.yaml:4:22: target.circle.n: 65 is out of range"

cat > behind.yaml <<'Y'
name: behind
controllers: [ibvs]
task: {magnitudes: 30}
target:
  points:
    - [-0.1, -0.1, 0]
    - [0.1, -0.1, 0]
    - [0.1, 0.1, -1.5]
    - [-0.1, 0.1, 0]
Y
refused behind "behind.yaml:8:7: target.points[2]: point 2 is at z = -0.1 m"

cat > nonplanar_hvs.yaml <<'Y'
name: nonplanar_hvs
controllers: [ibvs, hvs]
task: {magnitudes: 30}
target: {points: [[-0.1, -0.1, 0], [0.1, -0.1, 0.05], [0.1, 0.1, 0], [-0.1, 0.1, 0]]}
Y
refused nonplanar_hvs "nonplanar_hvs.yaml:4:18: target.points: controller 'hvs' (law hvs) estimates the homography"

cat > servo_grid.yaml <<'Y'
name: servo_grid
controllers: [ibvs, {name: p, law: pcsh, options: {angle_points: [0, 9]}}]
task: {magnitudes: 30}
target: {square: {n_per_side: 3}}
Y
refused servo_grid "servo_grid.yaml:2:66: controllers[1].options.angle_points: point 9 is not on the target (the target has 9 points)"

cat > study_controllers.yaml <<'Y'
name: study_controllers
study: homography
task: {kind: feature_rotation, magnitudes: 30}
controllers: [hvs]
Y
refused study_controllers "study_controllers.yaml:4:14: controllers: controllers is only used with study: servo"

# --set reaches the new keys too, and its errors say --set.
cat > grid16.yaml <<'Y'
name: grid16
study: homography
task: {kind: feature_rotation, magnitudes: [20, 60]}
target: {square: {n_per_side: 4}}
noise: {sigma_px: [0.5], trials: 20}
Y
"$VSRUN" validate grid16.yaml --set target.square.n_per_side=1 2> set.err; rc=$?
check "--set n_per_side=1: exit 2" [ "$rc" = 2 ]
check "--set n_per_side=1: the error is at --set" grep -qF -- "--set:1:26: target.square.n_per_side: 1 is out of range" set.err

"$VSRUN" grid16.yaml --set noise.trials=20 --out out --no-plots --quiet; rc=$?
check "grid16: runs without controllers:, with a --set" [ "$rc" = 0 ]
check "grid16: writes homography.csv" [ -f out/grid16/homography.csv ]
# summary.csv: method,task,magnitude,sigma_px,n,failures,...,mean_transfer_error_px (col 12).
check "grid16: refined lowers the mean transfer error of linear in every cell" awk -F, '
  NR > 1 { key = $3 "," $4; if ($1 == "linear") lin[key] = $12; if ($1 == "refined") ref[key] = $12 }
  END { n = 0; for (k in lin) { n++; if (!(ref[k] + 0 < lin[k] + 0)) exit 1 } exit n == 2 ? 0 : 1 }' \
  out/grid16/summary.csv
check "grid16: the resolved spec names the grid and no controllers" \
  grep -q "n_per_side: 4" out/grid16/resolved_spec.yaml
check "grid16: ... and no controllers" bash -c "! grep -q '^controllers' out/grid16/resolved_spec.yaml"
cat ./*.err
exit $fail
