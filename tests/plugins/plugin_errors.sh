#!/usr/bin/env bash
# A plugin entry that cannot be loaded is a spec error at the entry (file:line:column, exit 2)
# before any episode runs, and nothing is written: a file that is not a library, a FIFO (which
# must not block validate), a library without the entry point, a plugin of another ABI
# version, a plugin refusing its options. A good plugin runs; validate names its library and
# sha256 first; --no-external refuses it; a plugin path given with --set is the spec's folder's.
#   plugin_errors.sh VSRUN STILL_PLUGIN WRONG_ABI_PLUGIN NO_ENTRY_LIBRARY
set -u
vsrun=$1 still=$2 wrong_abi=$3 no_entry=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

spec() {  # spec NAME PLUGIN [OPTIONS]
  cat > "$tmp/$1.yaml" <<YAML
name: $1
task: {magnitudes: [30]}
controllers:
  - ibvs
  - {name: mine, plugin: "$2"${3:+, options: $3}}
gains: {auto: false, ibvs: 0.1, mine: 0.1}
YAML
}

expect_refused() {  # expect_refused NAME PATTERN
  local out rc
  out=$("$vsrun" "$tmp/$1.yaml" --out "$tmp/results" --no-plots --no-telemetry -q 2>&1)
  rc=$?
  if [[ $rc -ne 2 ]]; then echo "FAIL $1: exit $rc, expected 2: $out"; fail=1; fi
  if ! grep -qE -- "$2" <<<"$out"; then echo "FAIL $1: message '$out' lacks /$2/"; fail=1; fi
  if [[ -e "$tmp/results/$1" ]]; then echo "FAIL $1: results written"; fail=1; fi
  # vsrun validate finds the same.
  out=$("$vsrun" validate "$tmp/$1.yaml" 2>&1)
  rc=$?
  if [[ $rc -ne 2 ]] || ! grep -qE -- "$2" <<<"$out"; then
    echo "FAIL $1 (validate): exit $rc: $out"; fail=1
  fi
  echo "ok $1: $(head -1 <<<"$out")"
}

spec not_a_library "$tmp/not_a_library.yaml"
expect_refused not_a_library "not_a_library.yaml:5:5: controllers\[1\]\.plugin: cannot load '.*not_a_library.yaml' as a plugin: "
spec missing "does/not/exist.so"
expect_refused missing "missing.yaml:5:5: controllers\[1\]\.plugin: cannot load '$tmp/does/not/exist.so' as a plugin"
mkfifo "$tmp/fifo.so"
spec fifo "$tmp/fifo.so"
timeout 20 "$vsrun" validate "$tmp/fifo.yaml" >/dev/null 2>&1
if [[ $? -eq 124 ]]; then
  echo "FAIL fifo: validate blocked on a FIFO"; fail=1
else
  expect_refused fifo "fifo.yaml:5:5: controllers\[1\]\.plugin: cannot load '$tmp/fifo.so' as a plugin: not a regular file"
fi
spec no_entry "$no_entry"
expect_refused no_entry "no_entry.yaml:5:5: controllers\[1\]\.plugin: '.*' is not a vsbench plugin \(it exports no vsbench_plugin_entry"
spec wrong_abi "$wrong_abi"
expect_refused wrong_abi "wrong_abi.yaml:5:5: controllers\[1\]\.plugin: '.*' was built for plugin ABI [0-9]+, this vsrun has [0-9]+: rebuild it"
spec refused "$still" "{refuse: 1}"
expect_refused refused "refused.yaml:5:5: controllers\[1\]\.options: the plugin 'still' refuses its options: refuse: this law refuses it"

# The library is named with its sha256 before it is loaded; --no-external refuses it.
spec named "$still"
out=$("$vsrun" validate "$tmp/named.yaml" 2>&1)
sha=$(sha256sum "$still" | cut -d' ' -f1)
if ! grep -qF "  controllers[1] 'mine': plugin $still sha256 $sha" <<<"$out"; then
  echo "FAIL named: validate did not name the library and its sha256: $out"; fail=1
fi
out=$("$vsrun" validate "$tmp/named.yaml" --no-external 2>&1)
rc=$?
if [[ $rc -ne 2 ]] || ! grep -qF "named.yaml:5:5: controllers[1].plugin: '$still' is code from outside vsbench, refused by --no-external" <<<"$out"; then
  echo "FAIL no-external: exit $rc: $out"; fail=1
fi
echo "ok named, no-external"

# A relative path is relative to the spec's folder; a good plugin runs (the still camera
# never moves: its error stays put, which the steady-state rule ends, section 3.2).
mkdir -p "$tmp/sub/lib"
cp "$still" "$tmp/sub/lib/libstill.so"
spec good "lib/libstill.so"
mv "$tmp/good.yaml" "$tmp/sub/good.yaml"
if ! "$vsrun" "$tmp/sub/good.yaml" --out "$tmp/results" --no-plots --no-telemetry -q; then
  echo "FAIL good: the plugin did not run"; fail=1
else
  grep -q '^mine,.*,steady,' "$tmp/results/good/episodes.csv" || { echo "FAIL good: mine did not end steady"; fail=1; }
  grep -q '^ibvs,.*,converged,' "$tmp/results/good/episodes.csv" || { echo "FAIL good: ibvs did not converge"; fail=1; }
  echo "ok good"
fi
# A plugin entry given with --set: its relative path is the spec's folder's, from anywhere.
cat > "$tmp/sub/bare.yaml" <<YAML
name: bare
task: {magnitudes: [30]}
controllers: [ibvs]
gains: {auto: false, ibvs: 0.1, set_mine: 0.1}
YAML
if ! (cd / && "$vsrun" "$tmp/sub/bare.yaml" --out "$tmp/results" --no-plots --no-telemetry -q \
        --set 'controllers+=[{name: set_mine, plugin: lib/libstill.so}]'); then
  echo "FAIL set: the plugin given with --set did not run"; fail=1
else
  grep -q '^set_mine,.*,steady,' "$tmp/results/bare/episodes.csv" || { echo "FAIL set: set_mine did not run"; fail=1; }
  echo "ok set"
fi
exit $fail
