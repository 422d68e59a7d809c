#!/usr/bin/env bash
# The C++ plugin example (examples/cpp_plugin) built OUT OF TREE against the installed package
# (cmake --install, then find_package(vsbench) with only the install prefix known) and run
# through vsrun. Checks:
#   - without options the plugin's law is IBVS: its episodes are byte-identical to the
#     built-in ibvs's (but the controller name and wall_us), noise included;
#   - with a limit, no recorded twist exceeds it, and the limit slows the large rotations down;
#   - a plugin option the law does not know is refused at the spec entry (exit 2).
#   plugin_example.sh BUILD_DIR SOURCE_DIR CMAKE
set -eu
build=$1 src=$2 cmake=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$cmake" --install "$build" --prefix "$tmp/prefix" >/dev/null
# A fresh configure that knows nothing of this tree but the install prefix.
"$cmake" -S "$src/examples/cpp_plugin" -B "$tmp/plugin" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
"$cmake" --build "$tmp/plugin" >/dev/null
lib="$tmp/plugin/libibvs_velocity_limit.so"
test -f "$lib"

vsrun="$tmp/prefix/bin/vsrun"
spec="$src/examples/cpp_plugin/ibvs_velocity_limit.yaml"
"$vsrun" "$spec" --out "$tmp/results" --no-plots --no-telemetry -q \
  --set "controllers[1].plugin=$lib" --set "controllers[2].plugin=$lib"
dir="$tmp/results/ibvs_velocity_limit"

python3 - "$dir" <<'PY'
import csv, glob, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/episodes.csv")))
def key(r): return (r["magnitude"], r["depth"], r["sigma_px"], r["trial"])
def body(r): return {k: v for k, v in r.items() if k not in ("controller", "wall_us")}
by = {}
for r in rows: by.setdefault(r["controller"], {})[key(r)] = r
ibvs, unlimited, limited = by["ibvs"], by["ibvs_unlimited"], by["ibvs_vlimit"]
assert len(ibvs) == len(unlimited) == len(limited) == 50, {k: len(v) for k, v in by.items()}
same = sum(body(ibvs[k]) == body(unlimited[k]) for k in ibvs)
assert same == len(ibvs), f"unlimited plugin differs from ibvs in {len(ibvs) - same} episodes"
noisy = [k for k in ibvs if float(k[2]) > 0]
assert len(set(ibvs[k]["iterations"] for k in noisy)) > 1  # noise reached the law
slower = sum(int(limited[k]["iterations"]) > int(ibvs[k]["iterations"]) for k in ibvs
             if float(k[0]) >= 90)
assert slower == 30, f"the limit slowed {slower} of 30 large-rotation episodes"
(traj,) = glob.glob(f"{d}/trajectories/ibvs_vlimit_*.csv")
t = list(csv.DictReader(open(traj)))
vmax = max(math.sqrt(sum(float(r[c]) ** 2 for c in ("vx", "vy", "vz"))) for r in t)
wmax = max(math.sqrt(sum(float(r[c]) ** 2 for c in ("wx", "wy", "wz"))) for r in t)
assert vmax <= 0.01 * (1 + 1e-12) and wmax <= 0.05 * (1 + 1e-12), (vmax, wmax)
assert vmax > 0.0099, vmax  # the limit was reached, not just respected
print(f"ok: {same} episodes identical to ibvs; limited |v| max {vmax:.6f} m, |w| max {wmax:.6f} rad")
PY

# A target of N points reaches the plugin: on a 3 x 3 grid the unlimited plugin is still the
# built-in ibvs episode for episode, and its trajectory has one u, v column pair per point.
"$vsrun" "$spec" --out "$tmp/grid" --no-plots --no-telemetry -q --set 'expect=[]' \
  --set "controllers[1].plugin=$lib" --set "controllers[2].plugin=$lib" \
  --set 'target={square: {n_per_side: 3}}' --set 'record=[{controller: ibvs_unlimited, magnitude: 30}]'
python3 - "$tmp/grid/ibvs_velocity_limit" <<'PY'
import csv, glob, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/episodes.csv")))
def body(r): return {k: v for k, v in r.items() if k not in ("controller", "wall_us")}
by = {}
for r in rows: by.setdefault(r["controller"], []).append(body(r))
assert len(by["ibvs"]) == len(by["ibvs_unlimited"]) == 50
assert by["ibvs"] == by["ibvs_unlimited"], "the plugin differs from ibvs on the 9-point grid"
assert sum(r["outcome"] == "converged" for r in by["ibvs"]) >= 30
(traj,) = glob.glob(f"{d}/trajectories/ibvs_unlimited_*_0.5_0.csv")
head = next(csv.reader(open(traj)))
assert "u8" in head and "gv8" in head and "u9" not in head, head
print("ok: on a 3 x 3 grid the unlimited plugin is ibvs in all 50 episodes")
PY

set +e
out=$("$vsrun" validate "$spec" --set "controllers[1].plugin=$lib" --set "controllers[2].plugin=$lib" \
  --set "controllers[2].options.v_max=0.01" 2>&1)
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "FAIL: unknown plugin option: exit $rc: $out"; exit 1; }
grep -q "ibvs_velocity_limit.yaml:.*controllers\[2\]\.options: the plugin 'ibvs_velocity_limit' refuses its options: unknown option 'v_max'" <<<"$out" \
  || { echo "FAIL: $out"; exit 1; }
echo "ok: $out"
