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
timeout -k 5 60 "$VSRUN" validate million.yaml > million.out 2> million.err; rc=$?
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

# A wide-angle lens whose radial map folds beyond normalized radius 10, inside the image
# (its corner is at r = 20): refused.
cat > wide.yaml <<'Y'
name: wide
camera: {focal_length_m: 0.0002, image_size_px: [640, 480], principal_point_px: [319.5, 239.5],
         distortion: {k1: -0.001}}
task: {kind: optical_axis_rotation, magnitudes: [10]}
controllers: [ibvs]
Y
"$VSRUN" validate wide.yaml > wide.out 2> wide.err; rc=$?
check "wide-angle fold inside the image: exit 2" [ "$rc" = 2 ]
check "wide-angle fold inside the image: file:line:column and key" \
  grep -qF "wide.yaml:3:22: camera.distortion: the radial distortion folds over at normalized radius 18.2574" wide.err

# A normal distribution of poses is bounded like the uniform one (1000 m, 180 deg).
cat > normal.yaml <<'Y'
name: normal
task: {kind: random_pose, count: 2, distribution: {translation_m: {kind: normal, mean: 0, sigma: 1e308},
       rotation_deg: {kind: normal, mean: 1e300, sigma: 1}}}
controllers: [ibvs]
Y
"$VSRUN" validate normal.yaml > normal.out 2> normal.err; rc=$?
check "unbounded normal distribution: exit 2" [ "$rc" = 2 ]
check "normal sigma: file:line:column and key" \
  grep -qF "normal.yaml:2:98: task.distribution.translation_m.sigma: sigma 1e+308 is out of range" normal.err
check "normal mean: file:line:column and key" \
  grep -qF "task.distribution.rotation_deg.mean: mean 1e+300 is out of range (expected in -180..180)" normal.err

# The homography study runs whole: --shard, --resume and slurm are refused (exit 2, nothing
# written), and SIGTERM/SIGINT end it with 143/130 and nothing written (it takes ~10 s whole).
cat > hs.yaml <<'Y'
name: hs
study: homography
target: {square: {half_size_m: 0.1, n_per_side: 4}}
task: {kind: feature_rotation, magnitudes: {from: 10, to: 80, step: 10}}
noise: {sigma_px: {from: 0.0, to: 0.8, step: 0.2}, trials: 3000}
Y
"$VSRUN" hs.yaml --out out --shard 1/2 --quiet --no-plots 2> hs_shard.err; rc=$?
check "homography --shard: exit 2" [ "$rc" = 2 ]
check "homography --shard: says why" grep -qF "hs: --shard is for servo studies" hs_shard.err
"$VSRUN" hs.yaml --out out --resume --force --quiet --no-plots 2> hs_resume.err; rc=$?
check "homography --resume: exit 2" [ "$rc" = 2 ]
check "homography --resume: says why" grep -qF "hs: --resume is for servo studies" hs_resume.err
"$VSRUN" slurm hs.yaml --tasks 3 --out out 2> hs_slurm.err; rc=$?
check "homography slurm: exit 2" [ "$rc" = 2 ]
check "homography slurm: says why" grep -qF "hs is a homography study" hs_slurm.err
check "homography --shard/--resume/slurm: nothing written" [ -z "$(ls -A out 2>/dev/null)" ]
timeout --preserve-status -s TERM 1 "$VSRUN" hs.yaml --out out --quiet --no-plots 2> hs_term.err; rc=$?
check "homography SIGTERM: exit 143 (rc $rc)" [ "$rc" = 143 ]
timeout --preserve-status -s INT 1 "$VSRUN" hs.yaml --out out --quiet --no-plots 2> hs_int.err; rc=$?
check "homography SIGINT: exit 130 (rc $rc)" [ "$rc" = 130 ]
check "homography interrupted: nothing written" [ -z "$(ls -A out 2>/dev/null)" ]

exit $fail
