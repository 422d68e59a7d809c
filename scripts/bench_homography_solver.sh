#!/usr/bin/env bash
# What `homography_solver: closed_form` changes and what it saves, against the default
# `reference`, with one vsrun binary (docs/PERFORMANCE.md, "The closed-form solver"):
#   1. the paper's noise sections sec4_1-4_4 (full grids of magnitudes and noise levels, TRIALS
#      trials, the homography laws hvs, 2.5d, kd), run once with each solver: how many episodes
#      change outcome or iteration count, and how many change at all (any column but wall_us);
#   2. instructions per servo iteration (valgrind --tool=callgrind, 1 thread) of each law over
#      the BM_Sweep grid (task 1, 30-210 deg every 15, sigma 0/0.4/0.8, 4 trials), both solvers.
# usage: scripts/bench_homography_solver.sh [--trials N] [--no-callgrind] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=$ROOT/build TRIALS=10 CG=1
while [ $# -gt 0 ]; do
  a=$1; shift
  case "$a" in
    --trials) TRIALS=${1:?--trials needs a number}; shift ;;
    --no-callgrind) CG=0 ;;
    -*) echo "usage: scripts/bench_homography_solver.sh [--trials N] [--no-callgrind] [BUILD_DIR]" >&2; exit 2 ;;
    *) BUILD=$a ;;
  esac
done
VSRUN=$BUILD/cli/vsrun
[ -x "$VSRUN" ] || { echo "no $VSRUN (build the vsrun target)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
laws='[hvs, 2.5d, kd]'
common=(--set "controllers=$laws" --set 'expect=[]' --set "noise.trials=$TRIALS"
        --force --quiet --no-plots --no-telemetry)

echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== 1. sec4_1-4_4, controllers $laws, $TRIALS trials: closed_form against reference"
for solver in reference closed_form; do
  "$VSRUN" "$ROOT"/specs/paper/sec4_[1-4]_*.yaml "${common[@]}" \
    --set "options.homography_solver=$solver" --out "$out/$solver" >/dev/null
done
for d in "$out"/reference/*/; do
  name=$(basename "$d")
  # Rows are in grid order in both runs; columns are found by name in the header.
  paste -d'\n' "$d/episodes.csv" "$out/closed_form/$name/episodes.csv" | awk -F, -v spec="$name" '
    NR == 1 { for (i = 1; i <= NF; ++i) { col[$i] = i; name[i] = $i }; next }
    NR == 2 { next }
    NR % 2 == 1 { split($0, a, ","); ref = $0; next }
    {
      ++n
      if ($(col["outcome"]) != a[col["outcome"]]) ++outcome
      else if ($(col["iterations"]) != a[col["iterations"]]) ++iters
      same = 1
      for (i = 1; i <= NF; ++i) {
        if (i == col["wall_us"] || $i == a[i]) continue
        same = 0
        # the largest relative difference of a numeric column
        if ($i ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ && a[i] ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) {
          m = ($i < 0 ? -$i : $i); ma = (a[i] < 0 ? -a[i] : a[i]); if (ma > m) m = ma
          r = ($i - a[i]) / m; if (r < 0) r = -r
          if (r > worst) { worst = r; worst_col = i }
        }
      }
      if (!same) ++differ
      if ($(col["outcome"]) != a[col["outcome"]] || $(col["iterations"]) != a[col["iterations"]])
        printf "  %s: %s %s -> %s %s (%s)\n", spec, a[col["outcome"]], a[col["iterations"]], $(col["outcome"]), $(col["iterations"]), ref > "/dev/stderr"
    }
    END { printf "%-40s %6d episodes: %d change outcome, %d only the iteration count, %d differ in any column (largest relative difference %.2g, %s)\n", spec, n, outcome, iters, differ, worst, name[worst_col] }'
done
sum() { cat "$out/$1"/*/manifest.json | awk -v k="\"$2\":" '$1 == k && /^  "/ {s += $2} END {print s + 0}'; }
echo "iterations: reference $(sum reference iterations), closed_form $(sum closed_form iterations)"

[ "$CG" = 1 ] || exit 0
command -v valgrind >/dev/null || { echo "(no valgrind: instruction counts skipped)"; exit 0; }
echo "== 2. instructions per servo iteration over the BM_Sweep grid (callgrind, 1 thread)"
cp "$ROOT/bench/bm_sweep.yaml" "$out/bm_sweep.yaml"
declare -A per=()
for law in ibvs hvs 2.5d kd; do
  for solver in reference closed_form; do
    [ $law = ibvs ] && [ $solver = closed_form ] && continue
    d=$out/cg_${law}_$solver
    mkdir -p "$d"
    valgrind --tool=callgrind --callgrind-out-file="$d/cg.out" "$VSRUN" "$out/bm_sweep.yaml" \
      --set "controllers=[$law]" --set "options.homography_solver=$solver" --out "$d/r" --threads 1 \
      --force --quiet --no-plots --no-telemetry >"$d/log" 2>&1 || { cat "$d/log" >&2; exit 1; }
    sweep=$(callgrind_annotate --inclusive=yes "$d/cg.out" 2>/dev/null |
      awk '/vs::run_sweep\(/ && !n++ {gsub(",", "", $1); print $1}')
    iters=$(cat "$d/r"/*/manifest.json | awk '$1 == "\"iterations\":" && /^  "/ {s += $2} END {print s + 0}')
    per[$law$solver]=$(awk -v s="$sweep" -v n="$iters" 'BEGIN {printf "%.0f", s / n}')
  done
done
printf '%-5s %12s %12s %8s %10s %10s\n' law reference closed_form ratio "x ibvs ref" "x ibvs cf"
for law in hvs 2.5d kd; do
  awk -v l="$law" -v r="${per[${law}reference]}" -v c="${per[${law}closed_form]}" -v i="${per[ibvsreference]}" \
    'BEGIN {printf "%-5s %12d %12d %8.3f %10.2f %10.2f\n", l, r, c, c / r, r / i, c / i}'
done
echo "(ibvs: ${per[ibvsreference]} instructions per iteration)"
