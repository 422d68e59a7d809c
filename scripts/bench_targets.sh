#!/usr/bin/env bash
# The speed targets of docs/PERFORMANCE.md, each with its measured value on this machine, side by side
# against a baseline build (run through scripts/bench.sh --targets BASE_BUILD).
#   bench_targets.sh BUILD BASE RUNS WALL
# Two kinds of numbers:
#   - instruction counts (valgrind --tool=callgrind): repeatable on a loaded machine, so they are
#     what an A/B on a shared machine can trust. Sweep cost per servo iteration is run_sweep's
#     inclusive instructions over the iterations the manifests count; gain tuning is
#     resolve_gains's (both exclude start-up, parsing and writing the tables).
#   - wall times: median of RUNS runs, A and B interleaved, with the load average before each
#     run. Meaningless when other jobs share the cores; printed with the load so a reader can
#     tell (skipped with WALL=0).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=$1 BASE=$2 RUNS=${3:-3} WALL=${4:-1}
log() { printf '\033[1m[targets]\033[0m %s\n' "$*" >&2; }
load() { cut -d' ' -f1 /proc/loadavg; }
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
command -v valgrind >/dev/null || { echo "bench_targets: needs valgrind (apt-get install valgrind)" >&2; exit 2; }

# BENCH_NO_BUILD=1: use the binaries as they are (e.g. while another build runs in BUILD).
if [ "${BENCH_NO_BUILD:-0}" != 1 ]; then
  for b in "$BUILD" "$BASE"; do
    cmake -S "$(cd "$b/.." && pwd)" -B "$b" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$b" -j"$(nproc)" --target vsrun >/dev/null
  done
  cmake --build "$BUILD" -j"$(nproc)" --target vsbench_micro >/dev/null
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sum_manifests() { cat "$1"/*/manifest.json | awk -v k="\"$2\":" '$1 == k && /^  "/ {s += $2} END {print s + 0}'; }

# Instructions of one vsrun under callgrind: prints "sweep tuning iterations", the inclusive
# instructions of run_sweep (its workers included: callgrind runs threads one at a time and
# charges a worker to the function that started it) and of gain tuning (resolve_gains).
# BENCH_BASE_IR_CACHE=DIR: the baseline's counts are kept in DIR and read back from it by later
# runs (the baseline does not change; the same arguments give the same count), e.g. to count B
# while others still use the machine and A once its commit is final.
ir_run() {
  local vsrun=$1 dir=$2
  shift 2
  local cache=""
  if [ -n "${BENCH_BASE_IR_CACHE:-}" ] && [ "$vsrun" = "$BASE/cli/vsrun" ]; then
    mkdir -p "$BENCH_BASE_IR_CACHE"
    cache=$BENCH_BASE_IR_CACHE/$(printf '%s\n' "$(readlink -f "$vsrun")" "${@//$out/OUT}" | sha256sum | cut -c1-16)
    [ -s "$cache" ] && { cat "$cache"; return 0; }
  fi
  mkdir -p "$dir"
  valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" "$vsrun" "$@" --out "$dir/r" \
    --force --quiet --no-plots --no-telemetry --threads 1 >"$dir/log" 2>&1 || { cat "$dir/log" >&2; return 1; }
  callgrind_annotate --inclusive=yes "$dir/cg.out" >"$dir/annotated" 2>/dev/null
  local sweep tuning
  sweep=$(awk '/vs::run_sweep\(/ && !n++ {gsub(",", "", $1); print $1}' "$dir/annotated")
  tuning=$(awk '/resolve_gains/ && !n++ {gsub(",", "", $1); print $1}' "$dir/annotated")
  local line
  line="${sweep:-0} ${tuning:-0} $(sum_manifests "$dir/r" iterations)"
  [ -n "$cache" ] && echo "$line" >"$cache"
  echo "$line"
}

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== A = $BUILD ($(git -C "$(cd "$BUILD/.." && pwd)" rev-parse --short HEAD)), B = baseline $BASE ($(git -C "$(cd "$BASE/.." && pwd)" rev-parse --short HEAD))"

# BENCH_NO_IR=1: skip the instruction counts (wall times and micro-benchmarks only).
if [ "${BENCH_NO_IR:-0}" != 1 ]; then
echo "== instruction counts (callgrind, 1 thread)"
cp "$ROOT/bench/bm_sweep.yaml" "$out/bm_sweep.yaml"
declare -A per_iter=()
for law in ibvs hvs 2.5d kd pcsh; do
  for side in A B; do
    vs=$BUILD/cli/vsrun; [ $side = B ] && vs=$BASE/cli/vsrun
    read -r sweep tuning iters < <(ir_run "$vs" "$out/cg_${law}_$side" "$out/bm_sweep.yaml" --set "controllers=[$law]")
    per_iter[$law$side]=$(awk -v s="$sweep" -v n="$iters" 'BEGIN {printf "%.0f", s / n}')
    printf '%-5s %s: %s instructions per sweep iteration (%d iterations), tuning %.3g instructions\n' \
      "$law" "$side" "${per_iter[$law$side]}" "$iters" "$tuning"
  done
done
# A with the closed-form homography and decomposition (options.homography_solver=closed_form,
# not the default: it changes the last digits of results; docs/PERFORMANCE.md).
if "$BUILD/cli/vsrun" validate "$out/bm_sweep.yaml" --set 'options.homography_solver=closed_form' >/dev/null 2>&1; then
  for law in hvs 2.5d kd; do
    read -r sweep tuning iters < <(ir_run "$BUILD/cli/vsrun" "$out/cg_${law}_cf" "$out/bm_sweep.yaml" \
      --set "controllers=[$law]" --set 'options.homography_solver=closed_form')
    per_iter[${law}cf]=$(awk -v s="$sweep" -v n="$iters" 'BEGIN {printf "%.0f", s / n}')
    printf '%-5s A closed_form: %s instructions per sweep iteration (%d iterations)\n' "$law" "${per_iter[${law}cf]}" "$iters"
  done
fi
for law in hvs 2.5d kd; do  # the target names these three (pcsh is below IBVS)
  awk -v l="$law" -v a="${per_iter[${law}A]}" -v i="${per_iter[ibvsA]}" \
    'BEGIN {printf "target %-5s <= 2x IBVS per iteration (BM_Sweep, 1 thread): %.2fx in instructions: %s\n", l, a / i, (a / i <= 2 ? "met" : "NOT met")}'
  [ -n "${per_iter[${law}cf]:-}" ] && awk -v l="$law" -v a="${per_iter[${law}cf]}" -v i="${per_iter[ibvsA]}" \
    'BEGIN {printf "target %-5s <= 2x IBVS per iteration, homography_solver closed_form: %.2fx in instructions: %s\n", l, a / i, (a / i <= 2 ? "met" : "NOT met")}'
done
for law in ibvs hvs 2.5d kd pcsh; do
  awk -v l="$law" -v a="${per_iter[${law}A]}" -v b="${per_iter[${law}B]}" \
    'BEGIN {printf "%-5s sweep iteration A/B: %.3f (instructions; the 2x target needs <= 0.5)\n", l, a / b}'
done

# Gain tuning, the serial part: three paper specs that tune the same gains (4.1, 4.2, 4.5), IBVS
# only, in one vsrun; a one-magnitude grid so that tuning is nearly all of it.
paper=("$ROOT"/specs/paper/sec4_1_optical_axis_rotation_noise.yaml
       "$ROOT"/specs/paper/sec4_2_optical_axis_translation_noise.yaml
       "$ROOT"/specs/paper/sec4_5_optical_axis_rotation_depth.yaml)
small=(--set 'controllers=[ibvs]' --set 'expect=[]' --set 'task.magnitudes=[0.5]' --set 'noise.trials=1' --set 'noise.sigma_px=[0]')
read -r sA gA nA < <(ir_run "$BUILD/cli/vsrun" "$out/tune_A" "${paper[@]}" "${small[@]}")
read -r sB gB nB < <(ir_run "$BASE/cli/vsrun" "$out/tune_B" "${paper[@]}" "${small[@]}")
awk -v a="$gA" -v b="$gB" 'BEGIN {printf "gain tuning, 3 specs sharing gains, IBVS: A %.4g, B %.4g instructions (A/B %.3f)\n", a, b, a / b}'

fi

if [ "$WALL" = 1 ]; then
  echo "== wall time (median of $RUNS, A and B interleaved; load average before each run in brackets)"
  # With the kernel's session groups on, the cores are shared per login session, not per
  # thread: on a shared machine a second thread then gains vsrun no CPU, and the scaling line
  # below measures the share, not the code.
  [ "$(cat /proc/sys/kernel/sched_autogroup_enabled 2>/dev/null)" = 1 ] &&
    echo "(sched_autogroup_enabled = 1: other sessions' load caps this one's CPU share whatever its thread count)"
  set_five=("$ROOT"/specs/paper/sec4_[1-8]_*.yaml)
  run_set() {  # vsrun threads controllers -> "us_per_iteration"
    local d=$out/w
    rm -rf "$d"
    local t0 t1
    t0=$(date +%s.%N)
    "$1" "${set_five[@]}" --set "controllers=$3" --set 'expect=[]' --out "$d" --threads "$2" --force \
      --quiet --no-plots --no-telemetry >/dev/null
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" -v n="$(sum_manifests "$d" iterations)" 'BEGIN {printf "%.4f", 1e6 * (b - a) / n}'
  }
  for set in '[ibvs,hvs,2.5d,kd,pcsh]' '[ibvs]'; do
    for cfg in "A 2" "B 2" "A 1"; do : >"$out/wall_${cfg// /_}"; done
    loads=""
    for ((r = 0; r < RUNS; ++r)); do
      for cfg in "A 2" "B 2" "A 1"; do
        read -r side t <<<"$cfg"
        vs=$BUILD/cli/vsrun; [ $side = B ] && vs=$BASE/cli/vsrun
        loads+=" $(load)"
        run_set "$vs" "$t" "$set" >>"$out/wall_${side}_$t"; echo >>"$out/wall_${side}_$t"
      done
    done
    a2=$(median <"$out/wall_A_2") b2=$(median <"$out/wall_B_2") a1=$(median <"$out/wall_A_1")
    echo "set $set: us per servo iteration, wall: A 2 threads $a2, B 2 threads $b2, A 1 thread $a1 [load$loads]"
    awk -v a="$a2" -v b="$b2" -v s="$set" 'BEGIN {printf "target set %s 2 threads: >= 2x less wall per iteration than B: %.2fx: %s\n", s, b / a, (b / a >= 2 ? "met" : "NOT met")}'
    awk -v a2="$a2" -v a1="$a1" -v s="$set" 'BEGIN {printf "target set %s thread scaling 1 -> 2 >= 1.9x: %.2fx: %s (wall; under load not a measurement)\n", s, a1 / a2, (a1 / a2 >= 1.9 ? "met" : "NOT met")}'
  done
fi

[ -x "$BUILD/bench/vsbench_micro" ] || { echo "(no $BUILD/bench/vsbench_micro: micro-benchmarks skipped)"; exit 0; }
# The medians of one vsbench_micro as "name cpu_us wall_us" lines (times in microseconds).
micro() {
  "$1" --benchmark_filter='ControllerCommand/|ControllerCommandClosedForm/|ArmIbvsIteration' \
    --benchmark_repetitions="$(( RUNS < 2 ? 2 : RUNS ))" --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
    --benchmark_format=csv 2>/dev/null | awk -F, '$1 ~ /_median"?$/ {
      gsub("\"", "", $1); sub("_median$", "", $1)
      f = ($5 == "ns") ? 1e-3 : ($5 == "ms" ? 1e3 : ($5 == "s" ? 1e6 : 1))
      printf "%s %.6g %.6g\n", $1, $4 * f, $3 * f}'
}
echo "== micro-benchmarks (CPU and wall, median of $(( RUNS < 2 ? 2 : RUNS )) repetitions; A, then B on the same machine)"
echo "(load before A: $(load))"
micro "$BUILD/bench/vsbench_micro" >"$out/micro_A"
# The absolute targets (one command() <= 0.8 us, the arm <= 0.5 ms) were set on another machine:
# B's own time on this one says how much slower or faster this machine is.
: >"$out/micro_B"
if [ -x "$BASE/bench/vsbench_micro" ]; then
  echo "(load before B: $(load))"
  micro "$BASE/bench/vsbench_micro" >"$out/micro_B"
else
  echo "(no $BASE/bench/vsbench_micro: no same-machine baseline; build it with --target vsbench_micro)"
fi
awk 'FILENAME == ARGV[1] {b_cpu[$1] = $2; next}
  {
    name = $1; cpu = $2; wall = $3
    ratio = (name in b_cpu) ? sprintf(", B %.3f %s CPU, A/B %.2f", b_cpu[name] * (name ~ /Arm/ ? 1e-3 : 1), (name ~ /Arm/ ? "ms" : "us"), cpu / b_cpu[name]) : ", no B"
    if (name ~ /ControllerCommand/)
      printf "target one command() <= 0.8 us: %s %.3f us CPU (%.3f us wall)%s: %s\n", name, cpu, wall, ratio, (cpu <= 0.8 ? "met" : "NOT met")
    else if (name ~ /Arm/)
      printf "target arm <= 0.5 ms per iteration, 1 thread: %s %.3f ms CPU (%.3f ms wall)%s: %s\n", name, cpu * 1e-3, wall * 1e-3, ratio, (cpu * 1e-3 <= 0.5 ? "met" : "NOT met")
  }' "$out/micro_B" "$out/micro_A"
echo "(load after: $(load); wall-time verdicts are only as good as the load average says; instruction counts are repeatable)"
