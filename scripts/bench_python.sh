#!/usr/bin/env bash
# What a Python law costs per servo iteration (docs/PERFORMANCE.md, "Python laws"):
#   1. command() alone (Google Benchmark, bench/python/bench_python_law.cpp): the built-in ibvs
#      with interaction: mean, a Python law returning a constant twist (the bridge's own cost)
#      and examples/python/mean_ibvs.py (the same law as the first, in numpy);
#   2. whole sweeps through vsrun, the three side by side and interleaved (A B C A B C ...):
#      us per iteration per thread from each manifest, on 1 and 2 threads.
# usage: scripts/bench_python.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${1:-$ROOT/build}
REPS=${VS_BENCH_REPS:-3}
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target vsrun vsbench_python >/dev/null

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== 1. command() per call (CPU time is what the code costs on a core of its own)"
"$BUILD/bench/python/vsbench_python" --benchmark_repetitions=$REPS --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 2>&1 | grep -E "Benchmark|median|---"

echo "== 2. sweeps: task 1, 30-210 deg every 15, sigma {0, 0.5} px, 4 trials, true depth, explicit gains"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
spec() {  # name, controller entry
  cat > "$TMP/$1.yaml" <<YAML
name: $1
task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 15}}
controllers: [$2]
depth: [true]
noise: {sigma_px: [0, 0.5], trials: 4}
gains: {auto: false, $1: 0.1}
telemetry: {enabled: false}
YAML
}
spec cxx_ibvs_mean "{name: cxx_ibvs_mean, law: ibvs, options: {interaction: mean}}"
spec python_constant "{name: python_constant, python: \"$ROOT/bench/python/constant_twist.py:ConstantTwist\"}"
spec python_mean_ibvs "{name: python_mean_ibvs, python: \"$ROOT/examples/python/mean_ibvs.py:MeanIbvs\"}"
printf '%-18s %8s %12s %12s %22s\n' law threads iterations wall_s us/iteration/thread
for threads in 1 2; do
  for rep in $(seq "$REPS"); do
    for law in cxx_ibvs_mean python_constant python_mean_ibvs; do
      "$BUILD/cli/vsrun" "$TMP/$law.yaml" --out "$TMP/out" --force --no-plots -q --threads $threads >/dev/null
      "$ROOT/.venv/bin/python" - "$TMP/out/$law/manifest.json" $law $threads <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<18} {sys.argv[3]:>8} {m['iterations']:>12} {m['wall_s']:>12.3f} "
      f"{m['timings']['us_per_iteration_per_thread']:>22.2f}")
PY
    done
  done
done
