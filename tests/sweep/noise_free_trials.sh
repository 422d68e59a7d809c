#!/usr/bin/env bash
# Noise-free cells run once: on the ideal camera every trial of a sigma_px = 0 cell is the same
# episode, so vsrun runs trial 0 and writes its row for every trial (its own trial and seed,
# wall_us 0: it took no time). Noisy cells run each trial. A plugin or the arm is not copied.
#   noise_free_trials.sh VSRUN SCRATCH
set -u
VSRUN=$1; SCRATCH=$2
rm -rf "$SCRATCH"; mkdir -p "$SCRATCH"; cd "$SCRATCH"
fail=0
check() { local what=$1; shift; if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi; }
cat > s.yaml <<'Y'
name: s
task: {kind: optical_axis_rotation, magnitudes: [60, 170]}
controllers: [ibvs, kd]
depth: [true, goal]
noise: {sigma_px: [0, 0.5], trials: 3}
telemetry: {enabled: false}
Y
"$VSRUN" s.yaml --out a --no-plots --quiet --threads 2 || { echo "FAIL: vsrun"; exit 1; }
E=a/s/episodes.csv
# Columns by name: trial, seed, sigma_px, wall_us; the rest of a row is the episode's result.
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { key = ""; for (i = 1; i <= NF; i++) if (i != c["trial"] && i != c["seed"] && i != c["wall_us"]) key = key "," $i
    cell = $c["controller"] "," $c["magnitude"] "," $c["depth"] "," $c["sigma_px"]
    if ($c["trial"] == 0) first[cell] = key
    else if ($c["sigma_px"] == 0) { copies++; if (key != first[cell]) bad++; if ($c["wall_us"] != 0) ran++ }
    else { noisy++; if ($c["wall_us"] == 0) zero++; if (key == first[cell]) same++ } }
  END { printf "%d %d %d %d %d %d\n", copies, bad, ran, noisy, zero, same }' "$E" > counts
read -r copies bad ran noisy zero same < counts
check "16 copied trials (2 controllers x 2 magnitudes x 2 depths x trials 1, 2)" [ "$copies" = 16 ]
check "a copy is its trial 0's row but trial, seed and wall_us" [ "$bad" = 0 ]
check "copies took no time (wall_us 0)" [ "$ran" = 0 ]
check "16 noisy trials" [ "$noisy" = 16 ]
check "noisy trials ran (wall_us > 0)" [ "$zero" = 0 ]
check "noisy trials differ from their trial 0" [ "$same" -lt 16 ]
# A seed is per (magnitude, depth, sigma, trial), shared by the controllers: 24, copies included.
check "seeds stay per trial" [ "$(tail -n +2 "$E" | cut -d, -f7 | sort -u | wc -l)" = 24 ]
# The same rows on one thread and as a resumed-free rerun (but wall_us).
"$VSRUN" s.yaml --out b --no-plots --quiet --threads 1 || { echo "FAIL: vsrun 1 thread"; exit 1; }
strip() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_us") w = i } { $w = ""; print }' OFS=, "$1"; }
check "1 thread = 2 threads (but wall_us)" cmp -s <(strip "$E") <(strip b/s/episodes.csv)
check "the manifest counts every episode" grep -q '"episodes": 48' a/s/manifest.json
exit $fail
