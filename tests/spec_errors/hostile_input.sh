#!/usr/bin/env bash
# Hostile specs through the real vsrun, each refused with its one error (exit 2, file:line:column
# and key, nothing written): a lens whose undistortion does not converge, a target plane through
# the goal camera centre, goal features beyond halt.excursion_px, values at the edge of a double,
# tags outside YAML's core schema, aliases multiplied in a --set value, errors that only follow
# from another; and the homography study's poses on the image, with poses.csv.
#   hostile_input.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }
ulimit -v 4000000  # a spec that asks for more memory ends, it does not take the machine

# refused NAME EXPECTED [SET...]: runs NAME.yaml, wants exit 2, exactly one error, the expected
# text in it (file:line:column: key: message), and no results folder.
refused() {
  local name=$1 want=$2 rc; shift 2
  timeout -k 5 60 "$VSRUN" "$name.yaml" --out out --no-plots --quiet --no-telemetry "$@" \
    > "$name.out" 2> "$name.err"; rc=$?
  check "$name: exit 2 (rc $rc)" [ "$rc" = 2 ]
  check "$name: one error" [ "$(wc -l < "$name.err")" = 1 ]
  check "$name: file:line:column and key" grep -qF -- "$want" "$name.err"
  check "$name: nothing written" [ ! -e "out/$name" ]
  [ "$(wc -l < "$name.err")" = 1 ] && grep -qF -- "$want" "$name.err" || cat "$name.err"
}
accepted() {
  local name=$1 rc
  timeout -k 5 60 "$VSRUN" validate "$name.yaml" > "$name.out" 2> "$name.err"; rc=$?
  check "$name: accepted (rc $rc)" [ "$rc" = 0 ]
  [ "$rc" = 0 ] || cat "$name.err"
}

# --- The lens: cv::undistortPoints must invert the distortion over the image.
cat > lens_k1.yaml <<'Y'
name: lens_k1
camera: {image_size_px: [2000, 2000], principal_point_px: [999.5, 999.5], distortion: {k1: 100}}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
gains: {auto: false, ibvs: 0.1}
Y
refused lens_k1 "lens_k1.yaml:2:87: camera.distortion: undistorting the image does not give back the pinhole projection: at image pixel ("
cat > lens_p1.yaml <<'Y'
name: lens_p1
camera: {image_size_px: [2000, 2000], principal_point_px: [999.5, 999.5], distortion: {p1: 1}}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
gains: {auto: false, ibvs: 0.1}
Y
refused lens_p1 "lens_p1.yaml:2:87: camera.distortion: undistorting the image does not give back the pinhole projection"
# The same lens with the image pixels handed on as they are: no undistortion to converge.
sed 's/name: lens_k1/name: lens_k1_raw/; s/distortion: {k1: 100}/distortion: {k1: 100}, undistort: false/' \
  lens_k1.yaml > lens_k1_raw.yaml
accepted lens_k1_raw
# A real barrel lens on a VGA image (the example spec's) converges everywhere.
cat > lens_barrel.yaml <<'Y'
name: lens_barrel
camera: {image_size_px: [640, 480], principal_point_px: [319.5, 239.5],
         distortion: {k1: -0.2, k2: 0.05, p1: 0.0005, p2: -0.0005}}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
accepted lens_barrel
cat > undistort_alone.yaml <<'Y'
name: undistort_alone
camera: {undistort: false}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
refused undistort_alone "undistort_alone.yaml:2:21: camera.undistort: camera.undistort: false leaves the image pixels distorted, and camera.distortion gives no distortion"

# --- A target plane through the goal camera centre images as a line (d* = 0).
cat > plane_through_camera.yaml <<'Y'
name: plane_through_camera
target: {points: [[0, -0.1, -0.2], [0, 0.1, -0.2], [0, -0.1, 0.2], [0, 0.1, 0.25]]}
task: {kind: optical_axis_rotation, magnitudes: [10]}
controllers: [ibvs]
Y
refused plane_through_camera "plane_through_camera.yaml:2:18: target.points: at the goal the target's points image within 0 px of one line (their plane passes 0 m from the goal camera centre)"
cat > plane_through_camera_h.yaml <<'Y'
name: plane_through_camera_h
study: homography
target: {points: [[0, -0.1, -0.2], [0, 0.1, -0.2], [0, -0.1, 0.2], [0, 0.1, 0.25]]}
task: {kind: feature_rotation, magnitudes: [10]}
Y
refused plane_through_camera_h "plane_through_camera_h.yaml:3:18: target.points: at the goal the target's points image within 0 px of one line"
# A circle of 1 um images as a point: one error, at the target (not also "0 px" at the camera).
cat > tiny_circle.yaml <<'Y'
name: tiny_circle
target: {circle: {n: 64, radius_m: 0.000001}}
task: {kind: optical_axis_rotation, magnitudes: [10]}
controllers: [ibvs]
Y
refused tiny_circle "tiny_circle.yaml:2:18: target.circle: at the goal the target's points image within 0.001 px of one line"

# --- Goal features beyond halt.excursion_px (79 px at the goal).
cat > excursion.yaml <<'Y'
name: excursion
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
halt: {excursion_px: 50}
Y
refused excursion "excursion.yaml:4:22: halt.excursion_px: at the goal the target's features are up to 78.8 px from the principal point, beyond halt.excursion_px (50)"
cat > excursion_target.yaml <<'Y'
name: excursion_target
target: {half_size_m: 10, depth_m: 1.4}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
refused excursion_target "excursion_target.yaml:2:23: target.half_size_m: at the goal the target's features are up to 7879.2 px from the principal point, beyond halt.excursion_px (3000)"

# --- Every number has a finite range, checked where it is written.
range_case() {  # NAME KEY-LINE EXPECTED
  printf 'name: %s\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\n%s\n' \
    "$1" "$2" > "$1.yaml"
  refused "$1" "$3"
}
range_case focal "camera: {focal_length_m: 1e308}" \
  "focal.yaml:4:26: camera.focal_length_m: 1e+308 is out of range (expected a number in 0.0001..10)"
range_case pixel "camera: {pixel_size_m: 1e-320}" \
  "pixel.yaml:4:24: camera.pixel_size_m: 1e-320 is out of range (expected a number in 1e-07..0.01)"
range_case principal "camera: {principal_point_px: [0, 1e17]}" \
  "principal.yaml:4:34: camera.principal_point_px[1]: 1e+17 is out of range (expected a number in -1000000..1000000)"
range_case half_size "target: {half_size_m: 1e308}" \
  "half_size.yaml:4:23: target.half_size_m: 1e+308 is out of range (expected a number in 1e-06..1000)"
range_case depth "target: {depth_m: 1e308}" \
  "depth.yaml:4:19: target.depth_m: 1e+308 is out of range (expected a number in 1e-06..1000)"
range_case radius "target: {circle: {n: 4, radius_m: 1e308}}" \
  "radius.yaml:4:35: target.circle.radius_m: 1e+308 is out of range (expected a number in 1e-06..1000)"
range_case point "target: {points: [[0, 0, 0], [1e308, 0, 0], [0, 0.1, 0], [0.1, 0.1, 0]]}" \
  "point.yaml:4:31: target.points[1][0]: 1e+308 is out of range (expected a number in -1000..1000)"
range_case sigma "noise: {sigma_px: [0, 1e308]}" \
  "sigma.yaml:4:23: noise.sigma_px[1]: 1e+308 is out of range (expected a number in 0..1000)"
range_case tuning_translation "gains: {auto: {translation_m: 1e308}}" \
  "tuning_translation.yaml:4:31: gains.auto.translation_m: 1e+308 is out of range (expected a number in 1e-06..1000)"
range_case tuning_rotation "gains: {auto: {rotation_deg: 1e308}}" \
  "tuning_rotation.yaml:4:30: gains.auto.rotation_deg: 1e+308 is out of range (expected a number in 1e-06..360)"
range_case hand_eye "plant: {kind: puma560, hand_eye: {translation_m: [0, 1e300, 0]}}" \
  "hand_eye.yaml:4:54: plant.hand_eye.translation_m[1]: 1e+300 is out of range (expected a number in -1..1)"
range_case hand_eye_rotation "plant: {kind: puma560, hand_eye: {theta_u_deg: [0, 0, 1e300]}}" \
  "hand_eye_rotation.yaml:4:55: plant.hand_eye.theta_u_deg[2]: 1e+300 is out of range (expected a number in -360..360)"
range_case hand_eye_error "plant: {kind: puma560, calibration_error: {hand_eye: {translation_m: [1e300, 0, 0]}}}" \
  "hand_eye_error.yaml:4:71: plant.calibration_error.hand_eye.translation_m[0]: 1e+300 is out of range (expected a number in -1..1)"
range_case focal_scale "plant: {kind: puma560, calibration_error: {focal_scale: 1e300}}" \
  "focal_scale.yaml:4:57: plant.calibration_error.focal_scale: 1e+300 is out of range (expected a number in 0.001..1000)"
range_case principal_error "plant: {calibration_error: {principal_point_px: [1e300, 0]}}" \
  "principal_error.yaml:4:50: plant.calibration_error.principal_point_px[0]: 1e+300 is out of range (expected a number in -1000000..1000000)"
cat > rotation.yaml <<'Y'
name: rotation
task: {kind: pose, magnitudes: [1, 1e308], pose: {theta_u_deg: [0, 0, 10]}}
controllers: [ibvs]
Y
refused rotation "rotation.yaml:2:36: task.magnitudes[1]: magnitude 1e+308 rotates the camera by .inf deg, more than a full turn (expected |magnitude| x |pose.theta_u_deg| at most 360 deg)"
cat > translation.yaml <<'Y'
name: translation
task: {kind: optical_axis_translation, magnitudes: [-1e308]}
controllers: [ibvs]
Y
refused translation "translation.yaml:2:53: task.magnitudes[0]: magnitude -1e+308 m starts the camera more than 1000 m from the goal (expected magnitudes >= -1000)"

# --- Tags: only YAML's core schema.
cat > tag.yaml <<'Y'
name: tag
task: {kind: !foo optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
refused tag "tag.yaml:2:14: task.kind: the tag '!foo' is not one of YAML's core schema"
cat > base.yaml <<'Y'
name: base
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
refused base "--set:1:11: task.kind: the tag '!foo' is not one of YAML's core schema" --set 'task.kind=!foo optical_axis_rotation'
printf 'name: !!binary YmFzZQ==\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\ncontrollers: [ibvs]\n' > binary.yaml
refused binary "binary.yaml:1:7: name: the tag 'tag:yaml.org,2002:binary' is not one of YAML's core schema"

# --- Aliases multiplied in a --set value count against the node limit (they ran out of memory).
laughs='[&a0 [1,1,1,1,1,1,1,1,1,1]'
for i in 1 2 3 4 5 6 7 8; do
  laughs="$laughs, &a$i [$(printf "*a$((i - 1)),%.0s" 1 2 3 4 5 6 7 8 9)*a$((i - 1))]"
done
laughs="$laughs]"
refused base "the spec expands to more than 200000 YAML nodes" \
  --set "controllers=[{name: p, python: 'x.py:C', options: {a: $laughs}}]"

# --- Errors that only follow from another are not reported.
cat > kind_typo.yaml <<'Y'
name: kind_typo
task: {kind: optical_axis_rotaton, magnitudes: [30], feature_axis: x}
controllers: [ibvs]
Y
refused kind_typo "kind_typo.yaml:2:14: task.kind: unknown value 'optical_axis_rotaton'"
cat > random_typo.yaml <<'Y'
name: random_typo
task: {kind: random_pse, count: 10, distribution: {translation_m: {max: 0.1}}}
controllers: [ibvs]
Y
refused random_typo "random_typo.yaml:2:14: task.kind: unknown value 'random_pse'"
cat > step_zero.yaml <<'Y'
name: step_zero
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 90, step: 0}}
controllers: [ibvs]
record: [{magnitude: 30}]
expect: [{id: e, outcome: success, where: {magnitude: 30}}]
Y
refused step_zero "step_zero.yaml:2:74: task.magnitudes.step: step is 0"
cat > controller_typo.yaml <<'Y'
name: controller_typo
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibsv]
gains: {ibsv: 0.1}
record: [{controller: ibsv}]
expect: [{id: e, outcome: success, where: {controller: ibsv}}]
Y
refused controller_typo "controller_typo.yaml:3:15: controllers[0]: unknown controller 'ibsv'"
cat > noise_typo.yaml <<'Y'
name: noise_typo
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
noise: {kind: uniform_quantisation, quantization_px: 2}
Y
refused noise_typo "noise_typo.yaml:4:15: noise.kind: unknown value 'uniform_quantisation'"
cat > study_typo.yaml <<'Y'
name: study_typo
study: homograpy
task: {kind: optical_axis_rotation, magnitudes: [30]}
target: {square: {n_per_side: 3}}
Y
refused study_typo "study_typo.yaml:2:8: study: unknown value 'homograpy'"
cat > plant_typo.yaml <<'Y'
name: plant_typo
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
plant: {kind: puma56, frame_period_s: 0.05}
Y
refused plant_typo "plant_typo.yaml:4:15: plant.kind: unknown value 'puma56'"
cat > image_side.yaml <<'Y'
name: image_side
camera: {image_size_px: [640, 0], distortion: {k1: 0.1}}
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
Y
refused image_side "image_side.yaml:2:25: camera.image_size_px: one side of the image is 0"
cat > gains_length.yaml <<'Y'
name: gains_length
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs]
gains: {auto: false, ibvs: [0.1, 0.1]}
Y
refused gains_length "gains_length.yaml:4:28: gains.ibvs: wrong length: got 2 values"

# --- The homography study: its poses on the finite image; poses.csv for random poses.
cat > study_off_image.yaml <<'Y'
name: study_off_image
study: homography
camera: {image_size_px: [640, 480], principal_point_px: [319.5, 239.5]}
target: {square: {n_per_side: 3}}
task: {kind: camera_y_rotation, magnitudes: [5, 40]}
Y
refused study_off_image "study_off_image.yaml:5:49: task.magnitudes[1]: magnitude 40 starts the camera where a point of the target is behind it or off the image"
cat > study_random.yaml <<'Y'
name: study_random
study: homography
camera: {image_size_px: [640, 480], principal_point_px: [319.5, 239.5]}
target: {square: {n_per_side: 3}}
task: {kind: random_pose, count: 5, distribution: {translation_m: {max: 0.1}, rotation_deg: {max: 10}}}
noise: {sigma_px: 0.5, trials: 2}
Y
timeout -k 5 120 "$VSRUN" study_random.yaml --out out --no-plots --quiet > study_random.out 2> study_random.err
rc=$?
check "homography random poses: runs (rc $rc)" [ "$rc" = 0 ]
check "homography random poses: poses.csv, one row a pose" [ "$(wc -l < out/study_random/poses.csv 2>/dev/null)" = 6 ]
check "homography random poses: poses.csv in the manifest" grep -qF '"poses.csv"' out/study_random/manifest.json

# --- A SIGTERM while the run path is still checking the spec (drawing 100 000 random poses,
# with redraws, takes seconds): exit 143, nothing written (no results root, no journal).
cat > slow_check.yaml <<'Y'
name: slow_check
task: {kind: random_pose, count: 100000, distribution: {translation_m: {max: 5}, rotation_deg: {max: 180}}}
camera: {image_size_px: [320, 240], principal_point_px: [159.5, 119.5]}
controllers: [ibvs]
gains: {auto: false, ibvs: 0.1}
halt: {max_iterations: 1}
Y
timeout --preserve-status -s TERM 0.5 "$VSRUN" slow_check.yaml --out slow_out --no-plots --quiet \
  --no-telemetry 2> slow_check.err; rc=$?
check "SIGTERM while checking: exit 143 (rc $rc)" [ "$rc" = 143 ]
check "SIGTERM while checking: says so" grep -qF "interrupted while checking the specs; nothing written" slow_check.err
check "SIGTERM while checking: nothing written" [ ! -e slow_out ]

# --- expect: of 150 000 listed magnitudes on 300 000 episodes is evaluated by binary search: a
# bound, not a timing (about 10 s here; looking each row up in the list by a scan took 90 s).
{
  echo "name: listed"
  echo "task: {kind: optical_axis_rotation, magnitudes: {from: 0, to: 299999, step: 1}}"
  echo "controllers: [ibvs]"
  echo "gains: {auto: false, ibvs: 0.1}"
  echo "halt: {max_iterations: 1}"
  echo "expect: [{id: listed, outcome: [converged, steady, timeout, retreat, depth, excursion, feature_lost, numerical], where: {magnitude: [$(seq -s, 0 2 299998)]}}]"
} > listed.yaml
timeout -k 5 60 "$VSRUN" listed.yaml --out out --no-plots --quiet --no-telemetry > listed.out 2> listed.err
rc=$?
check "expect: of 1.5e5 listed values on 3e5 episodes within 60 s (rc $rc)" [ "$rc" = 0 ]
check "expect: of listed values: the selection is the listed episodes" \
  grep -q '^listed,.*,150000,' out/listed/expectations.csv

exit $fail
