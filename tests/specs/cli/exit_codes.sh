#!/usr/bin/env bash
# vsrun's exit codes and what it leaves behind: 0 done, 2 spec/usage error (nothing written),
# 3 an expectation failed (results complete), existing folders need --force.
#   exit_codes.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"

cat > good.yaml <<'Y'
name: good
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
telemetry: {enabled: false}
Y
cat > bad.yaml <<'Y'
name: bad
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
noise: {sigma_px: -0.5, trails: 3}
Y
cat > failing.yaml <<'Y'
name: failing
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
telemetry: {enabled: false}
expect:
  - id: impossible
    claim: IBVS needs fewer than 5 iterations (it does not)
    metric: iterations
    max: 5
Y
cat > empty_sel.yaml <<'Y'
name: empty_sel
task: {kind: optical_axis_rotation, magnitudes: [30, 60]}
controllers: [ibvs]
telemetry: {enabled: false}
expect:
  - id: nothing
    where: {magnitude: {from: 100, to: 120}}
    outcome: success
Y

"$VSRUN" good.yaml --out out --no-plots -q >/dev/null; check "good spec runs" 0 $?
test -f out/good/episodes.csv && test -f out/good/summary.csv && test -f out/good/manifest.json
check "contract files written" 0 $?
"$VSRUN" good.yaml --out out --no-plots -q 2>err.txt >/dev/null; check "existing folder refused" 2 $?
grep -q "already exists" err.txt; check "says it exists" 0 $?
"$VSRUN" good.yaml --out out --no-plots -q --force >/dev/null; check "--force replaces" 0 $?

"$VSRUN" bad.yaml --out out --no-plots -q 2>err.txt; check "bad spec exit code" 2 $?
grep -q "bad.yaml:4:19: noise.sigma_px" err.txt; check "negative sigma named with line:column" 0 $?
grep -q "did you mean 'trials'" err.txt; check "did-you-mean" 0 $?
test ! -e out/bad; check "bad spec writes nothing" 0 $?
"$VSRUN" validate bad.yaml 2>/dev/null; check "validate bad" 2 $?
"$VSRUN" validate good.yaml >/dev/null; check "validate good" 0 $?
"$VSRUN" good.yaml --out out2 --set noise.trials=abc --no-plots -q 2>err.txt; check "bad --set" 2 $?
grep -q "^--set:1:14: noise.trials" err.txt; check "--set error position" 0 $?
test ! -e out2/good; check "bad --set writes nothing" 0 $?

"$VSRUN" failing.yaml --out out --no-plots -q > out.txt 2>&1; check "failed expectation exit code" 3 $?
test -f out/failing/episodes.csv && test -f out/failing/expectations.csv; check "results complete on exit 3" 0 $?
grep -q "FAIL impossible" out.txt; check "failed claim printed" 0 $?
grep -q "^impossible,.*,fail," out/failing/expectations.csv; check "verdict in expectations.csv" 0 $?

"$VSRUN" empty_sel.yaml --out out --no-plots -q 2>err.txt; check "empty selection is a spec error" 2 $?
grep -q "empty_sel.yaml:7:" err.txt; check "empty selection names its line" 0 $?

"$VSRUN" missing.yaml 2>/dev/null; check "missing spec file" 2 $?
"$VSRUN" --bogus 2>/dev/null; check "unknown flag" 2 $?
"$VSRUN" --version | grep -q vsrun; check "--version" 0 $?
printf 'name: hs\nstudy: homography\ntask: {magnitudes: [10, 20]}\nnoise: {sigma_px: [0, 0.5], trials: 3}\n' > hs.yaml
"$VSRUN" validate hs.yaml | grep -qF "hs.yaml: ok (0 episodes; homography study: 12 noisy views per method)"
check "validate counts a homography study's views, not episodes" 0 $?
finish
