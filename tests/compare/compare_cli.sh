#!/usr/bin/env bash
# vsrun compare end to end: two controllers of one folder and the same controller of two
# folders give compare.csv and compare.md; grids that do not pair are refused (exit 2,
# nothing written).
#   compare_cli.sh VSRUN
set -u
vsrun=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
cat > "$tmp/a.yaml" <<'YAML'
name: a
task: {magnitudes: [60, 120]}
controllers: [ibvs, {name: ibvs_desired, law: ibvs, options: {interaction: desired}}]
noise: {sigma_px: [0, 0.5], trials: 6}
gains: {auto: false, ibvs: 0.1, ibvs_desired: 0.1}
YAML
sed 's/^name: a/name: b/; s/trials: 6/trials: 5/' "$tmp/a.yaml" > "$tmp/b.yaml"
for s in a b; do
  "$vsrun" "$tmp/$s.yaml" --out "$tmp/r" --no-plots --no-telemetry -q >/dev/null || { echo "FAIL run $s"; exit 1; }
done

"$vsrun" compare "$tmp/r/a" --controllers ibvs,ibvs_desired --out "$tmp/c1" --no-plots || fail=1
test -s "$tmp/c1/compare.csv" && test -s "$tmp/c1/compare.md" || { echo "FAIL: no output"; fail=1; }
rows=$(($(wc -l < "$tmp/c1/compare.csv") - 1))
[[ $rows -eq 4 ]] || { echo "FAIL: $rows cells, expected 4"; fail=1; }
# Noisy cells carry the tests, noise-free cells do not.
awk -F, 'NR > 1 && $6 == 0.5 && $(NF) == "" {bad = 1} NR > 1 && $6 == 0 && $(NF) != "" {bad = 1}
         END {exit bad}' "$tmp/c1/compare.csv" || { echo "FAIL: tests on the wrong cells"; fail=1; }
grep -q "^## A = ibvs, B = ibvs_desired" "$tmp/c1/compare.md" || { echo "FAIL: compare.md"; fail=1; }

# The same folder against itself: every difference 0, every p 1.
"$vsrun" compare "$tmp/r/a" "$tmp/r/a" --out "$tmp/c2" --no-plots >/dev/null || fail=1
awk -F, 'NR > 1 && ($10 != 0 || ($6 == 0.5 && $(NF) != 1)) {bad = 1} END {exit bad}' \
  "$tmp/c2/compare.csv" || { echo "FAIL: a folder against itself differs"; fail=1; }

# 6 trials against 5: refused, nothing written.
out=$("$vsrun" compare "$tmp/r/a" "$tmp/r/b" --out "$tmp/c3" --no-plots 2>&1)
rc=$?
[[ $rc -eq 2 ]] || { echo "FAIL: mismatched grids: exit $rc"; fail=1; }
grep -q "the grids differ: .*a/episodes.csv (ibvs) has optical_axis_rotation magnitude 60, depth true_depth, sigma_px 0, trial 5, .*b/episodes.csv (ibvs) has not (24 vs 20 episodes)" <<<"$out" \
  || { echo "FAIL: message: $out"; fail=1; }
[[ ! -e "$tmp/c3" ]] || { echo "FAIL: output written for mismatched grids"; fail=1; }
echo "$out"
exit $fail
