#!/usr/bin/env bash
# Measures what docs/PERFORMANCE.md reports, on this machine:
#   1. Google Benchmark: one IBVS iteration, IBVS episodes, and whole sweeps per controller on
#      1 and 2 threads (bench/bench_ibvs.cpp, bench/bench_sweep.cpp);
#   2. vsbench vs ViSP 3.5 vpServo on the same IBVS episodes, in one run (bench/visp/);
#   3. wall time of the full simulation set specs/paper/sec4_1..sec4_8 on 1 and 2 threads.
# usage: scripts/bench.sh [--no-visp] [--quick] [--targets BASE_BUILD [--runs N] [--no-wall]] [BUILD_DIR]
#   (default BUILD_DIR: build)
#   --quick: benchmarks only, no paper set.
#   --targets BASE_BUILD: instead of 1-3, print each speed target of docs/PERFORMANCE.md with its measured
#     value, side by side against BASE_BUILD (a Release build of the baseline commit, e.g. from
#     `git worktree add ../base 7272d39`): wall times as the median of --runs N (default 3) runs
#     interleaved A, B, A, B, ... with the load average at each, and, because wall time means
#     nothing on a loaded machine, `valgrind --tool=callgrind` instruction counts (repeatable
#     under load) of the reduced five-controller set (--callgrind-set, below), split into gain
#     tuning and sweep. --no-wall skips the wall-time runs (instruction counts only).
# Installs Debian's libvisp-dev for the comparison (root or sudo; skipped with --no-visp).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
VISP=1 QUICK=0 BUILD=$ROOT/build BASE="" RUNS=3 WALL=1
while [ $# -gt 0 ]; do
  a=$1; shift
  case "$a" in
    --no-visp) VISP=0 ;;
    --quick) QUICK=1 ;;
    --targets) BASE=${1:?--targets needs the baseline build directory}; shift ;;
    --runs) RUNS=${1:?--runs needs a number}; shift ;;
    --no-wall) WALL=0 ;;
    -*) echo "usage: scripts/bench.sh [--no-visp] [--quick] [--targets BASE_BUILD [--runs N] [--no-wall]] [BUILD_DIR]" >&2; exit 2 ;;
    *) BUILD=$a ;;
  esac
done
[ -n "$BASE" ] && exec "$ROOT/scripts/bench_targets.sh" "$BUILD" "$BASE" "$RUNS" "$WALL"
log() { printf '\033[1m[bench]\033[0m %s\n' "$*" >&2; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else return 1; fi; }

if [ $VISP = 1 ] && ! dpkg-query -W -f='${Status}' libvisp-dev 2>/dev/null | grep -q "install ok installed"; then
  log "installing libvisp-dev (ViSP 3.5, for the side-by-side only)"
  { as_root apt-get update -qq && DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends libvisp-dev >/dev/null; } ||
    { log "could not install libvisp-dev: the ViSP comparison is skipped"; VISP=0; }
fi

log "building in $BUILD (Release)"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=(vsrun vsbench_micro)
[ $VISP = 1 ] && targets+=(vsbench_visp)
cmake --build "$BUILD" -j"$(nproc)" --target "${targets[@]}"

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== 1. micro-benchmarks (Google Benchmark)"
"$BUILD/bench/vsbench_micro" --benchmark_filter='Ibvs|Sweep' --benchmark_min_time=0.5 \
  --benchmark_counters_tabular=true

if [ $VISP = 1 ] && [ -x "$BUILD/bench/visp/vsbench_visp" ]; then
  echo "== 2. vsbench vs ViSP (same IBVS episodes, one run)"
  "$BUILD/bench/visp/vsbench_visp" --trials 10 --repeat 5
fi

if [ $QUICK = 0 ]; then
  echo "== 3. the full simulation set specs/paper/sec4_1..sec4_8"
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  for t in 1 2; do
    t0=$(date +%s.%N)
    "$BUILD/cli/vsrun" "$ROOT"/specs/paper/sec4_[1-8]_*.yaml --out "$out/t$t" --threads $t \
      --force --quiet --no-plots --no-telemetry >"$out/log$t" || { cat "$out/log$t"; exit 1; }
    t1=$(date +%s.%N)
    sum() { cat "$out/t$t"/*/manifest.json | awk -v k="\"$1\":" '$1 == k && /^  "/ {s += $2} END {print s}'; }
    printf 'threads %d: %.2f s wall, %d episodes, %d servo iterations\n' $t \
      "$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" "$(sum episodes)" "$(sum iterations)"
  done
  for d in "$out"/t1/*/; do
    n=$(basename "$d")
    cmp -s <(cut -d, -f1-13,15- "$d/episodes.csv") <(cut -d, -f1-13,15- "$out/t2/$n/episodes.csv") ||
      { echo "results differ between 1 and 2 threads: $n"; exit 1; }
  done
  echo "(episodes.csv identical on 1 and 2 threads, but wall_us)"
fi
