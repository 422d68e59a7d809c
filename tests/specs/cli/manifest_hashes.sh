#!/usr/bin/env bash
# Each shard's manifest.json records the sha256 of every file the shard wrote and the spec's hash
# (its resolved spec and the code of laws from outside the core); merge checks both. An edited
# outcome, iteration count or trajectory, an episodes.csv of a spec differing only in
# halt.max_iterations, and a shard run with other plugin code are each refused: exit 2, a message
# naming the shard and file, nothing written.
#   manifest_hashes.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"
V() { "$VSRUN" "$@" -q --no-plots --no-telemetry; }
cat > h.yaml <<'Y'
name: h
task: {kind: optical_axis_rotation, magnitudes: [30, 90]}
controllers: [ibvs]
noise: {sigma_px: [0, 0.5], trials: 2}
gains: {auto: false, ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}
record: [{magnitude: 90, sigma_px: 0}]
Y
sed 's/^task:/halt: {max_iterations: 400}\ntask:/' h.yaml > h_iters.yaml
for k in 1 2; do V h.yaml --out good --shard $k/2 || fail "shard $k/2 of h.yaml did not run"; done
V h_iters.yaml --out other --shard 1/2 || fail "shard 1/2 of h_iters.yaml did not run"
grep -q '"episodes.csv": "[0-9a-f]\{64\}"' good/h/shards/1-of-2/manifest.json; check "a shard's manifest lists its files' sha256" 0 $?
grep -q '"manifest_version": 2' good/h/shards/1-of-2/manifest.json; check "... and its format version" 0 $?

# refused DESCRIPTION PATTERN: merge of the copy in ./t exits 2, says PATTERN, writes nothing.
refused() {
  "$VSRUN" merge t/h --no-plots 2>err.txt >/dev/null; check "$1: merge exit" 2 $?
  grep -q -- "$2" err.txt; local rc=$?; check "$1: says '$2' ($(head -c 300 err.txt))" 0 $rc
  [ "$(ls -A t/h)" = shards ]; check "$1: nothing written" 0 $?
}
fresh() { rm -rf t; mkdir t; cp -r good/h t/h; }
fresh; "$VSRUN" merge t/h --no-plots >/dev/null 2>&1; check "the untouched shards merge" 0 $?
grep -q '"trajectories/' t/h/manifest.json; check "... the merged manifest lists the trajectories" 0 $?

E=t/h/shards/1-of-2/episodes.csv
fresh; sed -i '2s/,converged,/,timeout,/' $E
refused "an edited outcome" "shards/1-of-2/episodes.csv is not the file that shard wrote"
fresh; awk -F, -v OFS=, 'NR==2{$9=$9+1}1' $E > e.tmp && cp e.tmp $E
refused "an edited iteration count" "shards/1-of-2/episodes.csv is not the file that shard wrote"
fresh; cp other/h/shards/1-of-2/episodes.csv $E
refused "episodes.csv of a spec differing only in halt.max_iterations" "shards/1-of-2/episodes.csv is not the file"
fresh; rm -r t/h/shards/1-of-2; cp -r other/h/shards/1-of-2 t/h/shards/
refused "a whole shard of that spec" "is from a different spec than shards/1-of-2"
fresh; T=$(ls t/h/shards/*/trajectories/*.csv | head -1); sed -i '3s/^1,/1,0/' "$T"
refused "an edited trajectory" "trajectories/.* is not the file that shard wrote"
fresh; echo "mine" > t/h/shards/2-of-2/NOTES.txt
refused "a file the shard did not write" "files its manifest.json does not list: NOTES.txt"

# A plugin's library is part of the spec: a shard run with other plugin code is another spec.
PLUGIN=$(dirname "$VSRUN")/../tests/plugins/libvs_test_plugin_still.so
test -f "$PLUGIN"; check "the test plugin is built ($PLUGIN)" 0 $?
cp "$PLUGIN" law.so
cat > p.yaml <<'Y'
name: p
task: {kind: optical_axis_rotation, magnitudes: [30]}
controllers: [ibvs, {name: mine, plugin: law.so}]
noise: {trials: 2}
gains: {auto: false, ibvs: 0.1, mine: 0.1}
Y
V p.yaml --out plug --shard 1/2; check "shard 1 with the plugin" 0 $?
grep -q '"law_code"' plug/p/shards/1-of-2/manifest.json; check "... its manifest names the law code" 0 $?
printf '\0' >> law.so  # the same library with one byte more: other code as far as a hash knows
V p.yaml --out plug --shard 2/2; check "shard 2 with other plugin bytes" 0 $?
"$VSRUN" merge plug/p --no-plots 2>err.txt >/dev/null; check "merge of shards with other law code" 2 $?
grep -q "shards/2-of-2 is from a different spec than shards/1-of-2 .* and the same law code" err.txt; rc=$?
check "... says so ($(cat err.txt))" 0 $rc
finish
