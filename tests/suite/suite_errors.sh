#!/usr/bin/env bash
# vsrun suite's bad input: each gets a clear message and exit 2 with nothing written, and a
# suite whose content changed without a new version is found by --list (exit 1) and refused.
#   suite_errors.sh VSRUN SOURCE_DIR WORK_DIR
set -u
vsrun=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "suite_errors: $*" >&2; exit 1; }
py="$src/examples/python/mean_ibvs.py:MeanIbvs"
printf 'import no_such_module_anywhere\nclass Law: pass\n' > "$work/broken.py"

# expect_refusal NAME MESSAGE ARGS...: exit 2, MESSAGE on stderr, nothing under out/.
expect_refusal() {
  local name=$1 message=$2; shift 2
  "$vsrun" suite "$@" --out "$work/out" --threads 2 -q > "$work/$name.out" 2> "$work/$name.err"
  local rc=$?
  [[ $rc == 2 ]] || { cat "$work/$name.err" >&2; fail "$name: exit $rc, expected 2"; }
  grep -qF -- "$message" "$work/$name.err" || { cat "$work/$name.err" >&2; fail "$name: no '$message'"; }
  [[ -z $(ls -A "$work/out" 2>/dev/null) ]] || { ls -A "$work/out" >&2; fail "$name: something was written"; }
}
expect_refusal unknown_suite "no suite 'quik' (did you mean 'quick'?)" quik --law "mine=$py"
expect_refusal unknown_law "no built-in law 'ibv' (did you mean 'ibvs'?)" quick --law ibv
expect_refusal unknown_variant "'hsv' is no built-in law" quick --law "x=hsv"
expect_refusal missing_file "no such file nowhere.py" quick --law "x=nowhere.py:Law"
expect_refusal no_import "no_such_module_anywhere" quick --law "x=$work/broken.py:Law"
expect_refusal unknown_option "interaction" quick --law "x=hvs" --option x.interaction=mean
expect_refusal option_of_nothing "no law 'y' given with --law" quick --law "x=ibvs" --option y.a=1
expect_refusal twice "'x' is given twice" quick --law "x=ibvs" --law "x=kd"
mkdir -p "$work/out/quick"
"$vsrun" suite quick --law "x=ibvs" --out "$work/out" -q > "$work/exists.out" 2> "$work/exists.err"
[[ $? == 2 ]] || fail "existing output: not exit 2"
grep -q "exists" "$work/exists.err" || { cat "$work/exists.err" >&2; fail "existing output: no message"; }
[[ -z $(ls -A "$work/out/quick") ]] || fail "existing output: written into"
rmdir "$work/out/quick"

# The stored digests hold for the suites of the tree ...
"$vsrun" suite --list > "$work/list.out" 2> "$work/list.err" || { cat "$work/list.err" >&2; fail "--list: exit $?"; }
for s in quick paper extended; do grep -q "^$s  version " "$work/list.out" || fail "--list: no $s"; done
grep -q "CHANGED\|NOT RECORDED" "$work/list.out" && fail "--list: a digest differs"
# ... and a change of content without a new version is found, and the suite refused.
mkdir -p "$work/tree/specs" && cp -r "$src/specs/suites" "$src/specs/paper" "$src/specs/examples" "$work/tree/specs/" || exit 1
sed -i 's/noise.trials=10/noise.trials=11/' "$work/tree/specs/suites/quick.yaml"
VSBENCH_SUITES="$work/tree/specs/suites" "$vsrun" suite --list > "$work/changed.out" 2> "$work/changed.err"
[[ $? == 1 ]] || fail "--list after a change: not exit 1"
grep -q "^quick  version 1 .* CHANGED" "$work/changed.out" || { cat "$work/changed.out" >&2; fail "--list: change not found"; }
grep -q "give the suite a new version" "$work/changed.err" || fail "--list: no way out"
VSBENCH_SUITES="$work/tree/specs/suites" expect_refusal changed "is not the one recorded" quick --law "x=ibvs"
# A spec the suite names counts as its content too.
cp "$src/specs/suites/quick.yaml" "$work/tree/specs/suites/quick.yaml"
echo "# a comment" >> "$work/tree/specs/paper/sec4_3_camera_y_rotation_noise.yaml"
VSBENCH_SUITES="$work/tree/specs/suites" "$vsrun" suite --list > "$work/changed2.out" 2>/dev/null
grep -q "^quick  version 1 .* CHANGED" "$work/changed2.out" || fail "--list: a spec's change not found"
grep -q "^paper  version 1 .* CHANGED" "$work/changed2.out" || fail "--list: a spec's change not found (paper)"
echo "suite_errors: ok"
