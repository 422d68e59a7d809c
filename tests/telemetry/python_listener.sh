#!/bin/sh
# The example Python listener (examples/python/telemetry_listener.py, vsbench.telemetry's
# generated types over the lcm package) hears a fast real sweep whole: 10,800 short episodes
# on two threads, every row received. Run inside in_netns.sh route (own network namespace).
# usage: python_listener.sh PYTHON VSRUN REPO
set -eu
PY=$1 VSRUN=$2 REPO=$3
tmp=$(mktemp -d /tmp/vs_pylisten.XXXXXX)
trap 'kill $pid 2>/dev/null || true; rm -rf "$tmp"' EXIT
cat > "$tmp/spec.yaml" <<'SPEC'
name: py_listener
task: {kind: optical_axis_rotation, magnitudes: {from: 10, to: 90, step: 10}}
controllers: [ibvs, pcsh]
depth: [true]
noise: {sigma_px: [0.2, 0.5], trials: 300}
SPEC
PYTHONPATH="$REPO/python" "$PY" "$REPO/examples/python/telemetry_listener.py" --timeout 60 > "$tmp/out" 2>&1 &
pid=$!
for _ in $(seq 200); do grep -q listening "$tmp/out" && break; sleep 0.05; done
grep -q listening "$tmp/out" || { cat "$tmp/out"; echo "listener did not start" >&2; exit 1; }
"$VSRUN" "$tmp/spec.yaml" --out "$tmp/res" --threads 2 --quiet --no-plots --force
rc=0; wait $pid || rc=$?
cat "$tmp/out" | tail -3
[ $rc = 0 ] || { echo "listener exited $rc" >&2; exit 1; }
rows=$(($(wc -l < "$tmp/res/py_listener/episodes.csv") - 1))
grep -qx "episodes received=$rows sent=$rows lost=0" "$tmp/out" ||
  { echo "expected: episodes received=$rows sent=$rows lost=0" >&2; exit 1; }
