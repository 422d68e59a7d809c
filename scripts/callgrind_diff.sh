#!/usr/bin/env bash
# Where the instructions of a servo iteration went between two builds: both vsruns run the
# BM_Sweep grid (bench/bm_sweep.yaml) under `valgrind --tool=callgrind` on 1 thread with the same
# explicit gains (tuned once by BUILD_A's vsrun), so both simulate the same episodes; only the
# instructions inside run_sweep are counted (--toggle-collect), and each function's own
# (exclusive) instructions are divided by the iterations the manifest counts. Prints the total
# per iteration of each build and the functions whose share changed most.
#   scripts/callgrind_diff.sh [--law LAW] [--top N] [--set KEY=VALUE ...] BUILD_A BUILD_B
# BUILD_* are build folders holding cli/vsrun (any commit whose vsrun reads bm_sweep.yaml).
# The iteration counts of the two runs are printed: if they differ, the builds' loops do not
# simulate the same episodes and the per-function comparison is of different work.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
LAW=ibvs TOP=25 SETS=()
while [ $# -gt 2 ]; do
  case "$1" in
    --law) LAW=$2; shift 2 ;;
    --top) TOP=$2; shift 2 ;;
    --set) SETS+=(--set "$2"); shift 2 ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || { echo "usage: scripts/callgrind_diff.sh [--law LAW] [--top N] [--set KEY=VALUE ...] BUILD_A BUILD_B" >&2; exit 2; }
A=$1 B=$2
command -v valgrind >/dev/null || { echo "callgrind_diff: needs valgrind" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cp "$ROOT/bench/bm_sweep.yaml" "$out/bm_sweep.yaml"
common=(--force --quiet --no-plots --no-telemetry --threads 1)

"$A/cli/vsrun" "$out/bm_sweep.yaml" --set "controllers=[$LAW]" "${SETS[@]}" --out "$out/tune" "${common[@]}" >/dev/null
gains=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["gains"][sys.argv[2]]["gains"])' \
  "$out/tune/bm_sweep/manifest.json" "$LAW" | tr -d ' ')
echo "== $LAW on the BM_Sweep grid, gains $gains (tuned by A), 1 thread"

profile() {  # side build -> writes $out/$side.{self,iters}
  local side=$1 build=$2
  valgrind --tool=callgrind --toggle-collect='vs::run_sweep(vs::SweepPlan const&, vs::SweepRunOptions const&)' --callgrind-out-file="$out/$side.cg" \
    "$build/cli/vsrun" "$out/bm_sweep.yaml" --set "controllers=[$LAW]" "${SETS[@]}" \
    --set "gains={auto: false, $LAW: $gains}" --out "$out/$side" "${common[@]}" >"$out/$side.log" 2>&1 ||
    { cat "$out/$side.log" >&2; exit 1; }
  awk -F: '$1 ~ /"iterations"$/ {gsub(/[ ,]/, "", $2); print $2; exit}' "$out/$side/bm_sweep/manifest.json" >"$out/$side.iters"
  callgrind_annotate --threshold=100 "$out/$side.cg" 2>/dev/null |
    awk '/^ *[0-9,]+ .*:/ { n = $1; gsub(",", "", n); $1 = ""; sub(/^ +/, ""); sub(/^\( *[0-9.]+%\) +/, ""); sub(/ \[[^]]*\]$/, ""); print n "\t" $0 }' >"$out/$side.self"
}
profile A "$A"
profile B "$B"
ia=$(cat "$out/A.iters") ib=$(cat "$out/B.iters")
awk -F'\t' -v ia="$ia" -v ib="$ib" -v top="$TOP" '
  FNR == 1 { side++ }
  { if (side == 1) a[$2] += $1; else b[$2] += $1; names[$2] = 1 }
  END {
    for (f in names) { ta += a[f]; tb += b[f] }
    printf "iterations: A %d, B %d%s\n", ia, ib, (ia == ib ? "" : "  (DIFFERENT: not the same episodes)")
    printf "instructions per iteration in run_sweep: A %.0f, B %.0f, A - B %+.0f\n", ta / ia, tb / ib, ta / ia - tb / ib
    printf "%10s %10s %10s  %s\n", "A/iter", "B/iter", "A-B", "function (exclusive instructions)"
    n = 0
    for (f in names) { d[f] = a[f] / ia - b[f] / ib; order[++n] = f }
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j)
      if ((d[order[j]] < 0 ? -d[order[j]] : d[order[j]]) > (d[order[i]] < 0 ? -d[order[i]] : d[order[i]])) { t = order[i]; order[i] = order[j]; order[j] = t }
    for (i = 1; i <= n && i <= top; ++i) { f = order[i]; printf "%10.1f %10.1f %+10.1f  %s\n", a[f] / ia, b[f] / ib, d[f], f }
  }' "$out/A.self" "$out/B.self"
