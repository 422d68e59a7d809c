#!/usr/bin/env bash
# What the figures cost: interpreter start and imports, the default figure set against
# `vsplot --all` in one process, and the quickstart end to end (vsrun with its figures).
# Runs are interleaved (A, B, A, B, ...) so that a machine loaded by others loads both alike;
# each line gives wall and CPU (user+sys) seconds, and the medians close each block.
# The machine is shared: every block prints the load average when it starts, and CPU seconds
# are the number to compare across runs (wall seconds only at a load well below the CPUs).
# With --base DIR (a checkout of another commit, e.g. `git worktree add /tmp/base main`), its
# cli/vsplot draws the same default set in the same loop, interleaved: an A/B of the figure code.
#   scripts/bench_figures.sh [--reps N] [--section SPEC | --no-section] [--base DIR]
#   (needs build/cli/vsrun and .venv)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
REPS=3
SECTION=specs/paper/sec4_1_optical_axis_rotation_noise.yaml
BASE=
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) REPS=$2; shift 2 ;;
    --section) SECTION=$2; shift 2 ;;
    --no-section) SECTION=; shift ;;
    --base) BASE=$(cd "$2" && pwd); shift 2 ;;
    *) echo "usage: $0 [--reps N] [--section SPEC | --no-section] [--base DIR]" >&2; exit 2 ;;
  esac
done
VSRUN=${VSRUN:-$ROOT/build/cli/vsrun}
PY=$ROOT/.venv/bin/python
[ -x "$VSRUN" ] && [ -x "$PY" ] || { echo "needs $VSRUN and $PY (./vs setup)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
load() { echo "   (load average $(cut -d' ' -f1-3 /proc/loadavg))"; }

# timed LABEL CMD...: one line "LABEL wall_s cpu_s", appended to $OUT/times
timed() {
  local label=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$OUT/t" "$@" >/dev/null 2>"$OUT/err" || {
    echo "$label failed:" >&2; cat "$OUT/err" >&2; exit 1; }
  read -r wall user sys < "$OUT/t"
  local cpu
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  printf '%-34s wall %6.2f s  cpu %6.2f s\n' "$label" "$wall" "$cpu"
  echo "$label $wall $cpu" >> "$OUT/times"
}

medians() {
  "$PY" - "$OUT/times" <<'EOF'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    label, wall, cpu = line.rsplit(None, 2)
    rows.setdefault(label, []).append((float(wall), float(cpu)))
for label, v in rows.items():
    print(f"median {label:27s} wall {statistics.median(w for w, _ in v):6.2f} s  "
          f"cpu {statistics.median(c for _, c in v):6.2f} s  ({len(v)} runs)")
EOF
  rm -f "$OUT/times"
}

"$VSRUN" specs/examples/quickstart.yaml --out "$OUT" --force --no-plots --no-telemetry --quiet
Q=$OUT/quickstart
echo "== quickstart results: interpreter, imports, figures"; load
for _ in $(seq "$REPS"); do
  timed "python start" "$PY" -c pass
  timed "imports (matplotlib, pandas)" "$PY" -c \
    "import matplotlib; matplotlib.use('Agg'); import pandas, numpy; from matplotlib.figure import Figure"
  timed "vsplot default set, 2 processes" "$PY" cli/vsplot "$Q" -q --jobs 2
  [ -z "$BASE" ] || timed "base: vsplot default set, 2 procs" "$PY" "$BASE/cli/vsplot" "$Q" -q --jobs 2
  timed "vsplot default set, 1 process" "$PY" cli/vsplot "$Q" -q --jobs 1
  [ -z "$BASE" ] || timed "base: vsplot default set, 1 proc" "$PY" "$BASE/cli/vsplot" "$Q" -q --jobs 1
  timed "vsplot --all, 1 process" "$PY" cli/vsplot "$Q" -q --all --jobs 1
  timed "vsplot --all, 2 processes" "$PY" cli/vsplot "$Q" -q --all --jobs 2
done
"$PY" cli/vsplot "$Q" -q --out "$OUT/default" --no-readme
"$PY" cli/vsplot "$Q" -q --all --out "$OUT/all" --no-readme
echo "files written: default set $(ls "$OUT/default" | wc -l), --all $(ls "$OUT/all" | wc -l)"
medians; load

echo "== the quickstart end to end (vsrun, 2 threads, with its figures)"; load
for _ in $(seq "$REPS"); do
  timed "vsrun quickstart + figures" "$VSRUN" specs/examples/quickstart.yaml --out "$OUT/e2e" \
    --force --no-telemetry --quiet --threads 2
done
medians; load

[ -n "$SECTION" ] || exit 0
echo "== a paper section's figures: $SECTION"
"$VSRUN" "$SECTION" --out "$OUT/sec" --force --no-plots --no-telemetry --quiet --threads 2 || [ $? = 3 ]
S=$(ls -d "$OUT"/sec/*/ | head -1)
for _ in $(seq "$REPS"); do
  timed "section: vsplot default set" "$PY" cli/vsplot "$S" -q
  timed "section: vsplot --all" "$PY" cli/vsplot "$S" -q --all
done
medians; load
