#!/usr/bin/env bash
# Targets of their own points on the puma560 work cell through the real vsrun: what the rendered
# camera cannot image is refused with exit 2, the key's file:line:column and nothing written
# (core/spec/checks.cpp check_work_cell_target); a planar grid validates.
#   arm_targets.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }

# refused NAME EXPECTED-ERROR: runs NAME.yaml, wants exit 2, the error, no results.
refused() {
  local name=$1 want=$2 rc before=$fail
  "$VSRUN" "$name.yaml" --out out --no-plots --quiet --no-telemetry 2> "$name.err"; rc=$?
  check "$name: exit 2" [ "$rc" = 2 ]
  check "$name: the error names file:line:column and key" grep -qF "$want" "$name.err"
  check "$name: one error" [ "$(grep -c 'yaml:[0-9]*:[0-9]*:' "$name.err")" = 1 ]
  check "$name: nothing written" [ ! -e "out/$name" ]
  [ "$fail" = "$before" ] || cat "$name.err"
}

# spec NAME TARGET [PLANT-KEYS]: an IBVS spec on the arm with that target.
spec() {
  cat > "$1.yaml" <<Y
name: $1
plant: {kind: puma560${3:-}}
task: {magnitudes: [30]}
controllers: [ibvs]
target: $2
Y
}

spec nonplanar "{points: [[-0.02, -0.02, 0], [0.02, -0.02, 0], [0.02, 0.02, 0], [-0.02, 0.02, 0.01]]}"
refused nonplanar "nonplanar.yaml:5:18: target.points: the puma560 work cell renders each point as a dot on the target's plane: these points are not on one plane"

spec overlap "{circle: {n: 8, radius_m: 0.01}}"
refused overlap "overlap.yaml:5:18: target.circle: dots of radius 0.004 m on points 0 and 1, 0.007653669 m apart, overlap"
spec overlap_radius "{circle: {n: 8, radius_m: 0.02}}" ", dot_radius_m: 0.008"
refused overlap_radius "overlap_radius.yaml:2:38: plant.dot_radius_m: dots of radius 0.008 m on points 0 and 1,"

spec off_image "{circle: {n: 8, radius_m: 0.13}}"
refused off_image "off_image.yaml:5:18: target.circle: at the goal the dot of point 2 is not whole on the 640x480 image, 1 px clear of its edge"

spec merged "{depth_m: 3, square: {n_per_side: 3, half_size_m: 0.0084}}"
refused merged "merged.yaml:5:30: target.square: at the goal the rendered camera does not find one dot per point"

spec grid "{square: {n_per_side: 3, half_size_m: 0.0254}}"
"$VSRUN" validate grid.yaml > grid.out 2>&1; rc=$?
check "a planar 3x3 grid on the arm validates" [ "$rc" = 0 ]
[ "$rc" = 0 ] || cat grid.out
exit $fail
