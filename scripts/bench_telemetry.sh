#!/usr/bin/env bash
# What telemetry costs a sweep: vsrun with telemetry on and off (--no-telemetry), interleaved in
# pairs (on/off, then off/on, ...) so that the load of a shared machine falls on both alike.
# Prints per run the wall time, the CPU time (user + sys of the whole process) and the context
# switches, then the medians and the median of the per-pair ratios on/off.
# usage: scripts/bench_telemetry.sh [--pairs N] [--threads T] [--spec SPEC] [--listen]
#                                   [--base BASE_BUILD] [BUILD_DIR]
#   --pairs N      A/B pairs (default 5)
#   --threads T    vsrun --threads (default 2)
#   --spec SPEC    default specs/paper/sec4_3_camera_y_rotation_noise.yaml
#   --listen       a vsspy (of the same build) listens to each run with telemetry on (a receiver
#                  on the loopback: the kernel then copies every datagram to it, on the sender's
#                  time); its count of episodes received and lost is printed with the run
#   --base BUILD   also run BUILD's vsrun (a build of another commit) on and off, in the same
#                  rotation, for a before/after side by side
#   BUILD_DIR      default build (needs vsrun; vsspy for --listen)
# Needs GNU time (/usr/bin/time, Debian package `time`) and the multicast route on lo
# (docs/TELEMETRY.md); without the route telemetry is off and the comparison says nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
PAIRS=5 THREADS=2 SPEC=specs/paper/sec4_3_camera_y_rotation_noise.yaml LISTEN=0 BASE="" BUILD=build
while [ $# -gt 0 ]; do
  a=$1; shift
  case "$a" in
    --pairs) PAIRS=${1:?}; shift ;;
    --threads) THREADS=${1:?}; shift ;;
    --spec) SPEC=${1:?}; shift ;;
    --listen) LISTEN=1 ;;
    --base) BASE=${1:?}; shift ;;
    -*) sed -n '2,17p' "$0" >&2; exit 2 ;;
    *) BUILD=$a ;;
  esac
done
[ -x /usr/bin/time ] || { echo "bench_telemetry: needs GNU time (apt-get install time)" >&2; exit 2; }
for b in "$BUILD" ${BASE:+"$BASE"}; do
  [ -x "$b/cli/vsrun" ] || { echo "bench_telemetry: $b/cli/vsrun not built" >&2; exit 2; }
done
OUT=$(mktemp -d /tmp/vs_bench_telemetry.XXXXXX)
SPY_PID=""
cleanup() { [ -n "$SPY_PID" ] && kill "$SPY_PID" 2>/dev/null; rm -rf "$OUT"; }
trap cleanup EXIT

# Configurations: name, build, flags.
CONFIGS=("on $BUILD" "off $BUILD --no-telemetry")
[ -n "$BASE" ] && CONFIGS+=("base_on $BASE" "base_off $BASE --no-telemetry")

run() {  # run NAME BUILD [FLAGS...]: appends "name wall cpu ctxsw" to $OUT/rows
  local name=$1 build=$2; shift 2
  local spy=""
  if [ $LISTEN = 1 ] && [ "${1:-}" != --no-telemetry ]; then
    "$build/cli/vsspy/vsspy" --plain --timeout 600 > "$OUT/spy" 2>&1 &
    SPY_PID=$!
    for _ in $(seq 100); do [ -s "$OUT/spy" ] && break; sleep 0.05; done
  fi
  /usr/bin/time -o "$OUT/time" -f "%e %U %S %w %c" "$build/cli/vsrun" "$SPEC" --out "$OUT/res" \
    --force --quiet --no-plots --threads "$THREADS" "$@" >"$OUT/log" 2>&1 || {
    rc=$?; [ $rc = 3 ] || { cat "$OUT/log" >&2; exit 1; }; }  # 3: expectations failed, fine here
  grep -q "telemetry off" "$OUT/log" && { echo "bench_telemetry: $(grep 'telemetry off' "$OUT/log")" >&2; exit 1; }
  # GNU time writes "Command exited with non-zero status N" first when vsrun exits 3.
  read -r wall user sys vcs ivcs < <(tail -n 1 "$OUT/time")
  local cpu
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  if [ -n "$SPY_PID" ]; then
    wait "$SPY_PID" || true
    SPY_PID=""
    spy="  vsspy: $(grep -o 'episodes=[0-9]*' "$OUT/spy" | tail -1) of $(grep -o 'done=[0-9]*' "$OUT/spy" | tail -1)"
  fi
  printf '%-9s wall %6.2f s  cpu %6.2f s  context switches %6d  load %s%s\n' "$name" "$wall" "$cpu" \
    $((vcs + ivcs)) "$(cut -d' ' -f1 /proc/loadavg)" "$spy"
  echo "$name $wall $cpu $((vcs + ivcs))" >> "$OUT/rows"
}

echo "== $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== $SPEC, --threads $THREADS, $PAIRS pairs$([ $LISTEN = 1 ] && echo ', vsspy listening')"
n=${#CONFIGS[@]}
for ((p = 0; p < PAIRS; ++p)); do
  for ((k = 0; k < n; ++k)); do
    # Rotate the order from pair to pair so that no configuration always runs first.
    read -r -a c <<< "${CONFIGS[$(((k + p) % n))]}"
    run "${c[@]}"
  done
done

echo "== medians"
awk -v n="$n" '
  function median(a, m,   i, j, t) {
    for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
  }
  { k = $1; c[k]++; wall[k, c[k]] = $2; cpu[k, c[k]] = $3; cs[k, c[k]] = $4; if (!(k in seen)) { seen[k] = 1; order[++no] = k } }
  END {
    for (i = 1; i <= no; ++i) {
      k = order[i]; m = c[k]
      for (j = 1; j <= m; ++j) { w[j] = wall[k, j]; u[j] = cpu[k, j]; s[j] = cs[k, j] }
      printf "%-9s wall %6.2f s  cpu %6.2f s  context switches %6d\n", k, median(w, m), median(u, m), median(s, m)
    }
    for (i = 1; i <= no; ++i) {
      k = order[i]; if (k !~ /on$/) continue
      off = k; sub(/on$/, "off", off); if (!(off in seen)) continue
      m = c[k] < c[off] ? c[k] : c[off]
      for (j = 1; j <= m; ++j) { rw[j] = wall[k, j] / wall[off, j]; rc[j] = cpu[k, j] / cpu[off, j] }
      printf "%-9s / %-9s  median of %d pair ratios: wall %+.1f %%, cpu %+.1f %%\n", k, off, m, 100 * (median(rw, m) - 1), 100 * (median(rc, m) - 1)
    }
  }' "$OUT/rows"
