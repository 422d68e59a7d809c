#!/usr/bin/env bash
# The largest grid a spec may ask for (10^7 episodes) is validated by counting, not by expanding
# it: under a 1 GB address-space cap (expanding it takes about 5 GB), with the episode count and
# an expectation that selects nothing found as on a small grid.
#   validate_large.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"
# 1000 magnitudes x 10 sigmas x 1000 trials; WHERE is the expectation's selection.
big() {
  python3 - "$1" <<'P'
import sys
mags = ", ".join("%g" % (1 + i * 0.1) for i in range(1000))
print("name: big\ntask: {kind: optical_axis_rotation, magnitudes: [" + mags + "]}\n"
      "controllers: [ibvs]\ndepth: [true]\n"
      "noise: {sigma_px: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], trials: 1000}\n"
      "expect: [{id: e, claim: c, where: " + sys.argv[1] + ", outcome: converged}]")
P
}
big "{magnitude: 5}" > big.yaml
(ulimit -v 1000000; exec timeout 60 "$VSRUN" validate big.yaml >out.txt 2>err.txt); rc=$?
check "validate 10^7 episodes under a 1 GB cap ($(head -c 200 err.txt))" 0 $rc
grep -q "big.yaml: ok (10000000 episodes)" out.txt; check "... counts them" 0 $?
big "{magnitude: {from: 500, to: 600}, sigma_px: 0.5}" > empty.yaml
(ulimit -v 1000000; exec timeout 60 "$VSRUN" validate empty.yaml >/dev/null 2>err.txt); rc=$?
check "an expectation selecting none of 10^7 episodes" 2 $rc
grep -q "^empty.yaml:6:[0-9]*: expect\[0\].where.magnitude: no value of task.magnitudes lies in 500..600" err.txt; rc=$?
check "... is named at its where: ($(cat err.txt))" 0 $rc
big "{magnitude: {from: 50, to: 50.05}, sigma_px: 0.5}" > some.yaml
"$VSRUN" validate some.yaml >/dev/null 2>err.txt; check "a range holding one magnitude selects ($(cat err.txt))" 0 $?
finish
