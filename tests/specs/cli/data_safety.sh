#!/usr/bin/env bash
# No spec, name, link or second process can lose a user's data or write outside the results
# root: hostile names, a merge over user files, file:// telemetry, planted links, --resume
# without a journal, two runs of one study, a commit killed halfway, two specs of one name.
# The results root holds another study, user files and a planted link throughout; the last
# check is that every command left them untouched.
#   data_safety.sh VSRUN TESTS_SPECS_DIR SCRATCH
set -u
. "$(dirname "$0")/lib.bash"
rm -rf "$S"; mkdir -p "$S"; cd "$S"
V() { "$VSRUN" "$@" --no-plots -q; }
M() { "$VSRUN" merge "$@" --no-plots; }

spec() { # name [extra yaml line, replacing telemetry: if it is one]
  local extra=${2:-telemetry: {enabled: false\}}
  case $extra in telemetry:*) ;; *) extra="telemetry: {enabled: false}
$extra" ;; esac
  printf 'name: %s\ntask: {kind: optical_axis_rotation, magnitudes: [30, 60]}\ncontrollers: [ibvs]\ngains: {ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}\n%s\n' "$1" "$extra"
}

# The user's results root: another study, notes, figures, and a link to a file outside it.
R=$S/root
mkdir -p "$R/other/figures" "$S/outside"
echo "my other study" > "$R/other/episodes.csv"; echo fig > "$R/other/figures/a.png"
echo "my notes" > "$R/NOTES.md"
echo "precious" > "$S/outside/thesis.tex"
ln -s "$S/outside/thesis.tex" "$R/planted"
snapshot() { (cd "$S" && find root outside \( -name 'hs*' -o -name '.hs*' \) -prune -o -printf '%p %y %l\n' | sort
              find root/other root/NOTES.md outside -type f -exec sha256sum {} + | sort); }
snapshot > before.txt

# 1. A name is one safe path component: `.`, `..` and hidden names are spec errors.
for n in . .. .hidden; do
  spec "$n" > bad_name.yaml
  "$VSRUN" validate bad_name.yaml 2>err.txt >/dev/null; check "name '$n' refused" 2 $?
  grep -q "bad_name.yaml:1:7: name" err.txt; check "name '$n' error has file:line:column" 0 $?
  V bad_name.yaml --out "$R" --shard 1/2 2>/dev/null; check "sharded run of name '$n' refused" 2 $?
done
test ! -e "$S/shards" && test ! -e "$R/shards"; check "no shards outside the study" 0 $?
M "$R/.." 2>err.txt >/dev/null; check "merge of the root's parent refused" 2 $?
M "$R/." 2>/dev/null >/dev/null; check "merge of the root refused" 2 $?
V slurm bad_name.yaml --tasks 2 --out "$R" 2>/dev/null >/dev/null; check "slurm of name '..'... refused" 2 $?

# 2. Merge never removes files it did not write, unless --force.
spec hs_merge > m.yaml
V m.yaml --out "$R" --shard 1/2 >/dev/null && V m.yaml --out "$R" --shard 2/2 >/dev/null
check "shards ran" 0 $?
echo "mine" > "$R/hs_merge/NOTES.md"; mkdir -p "$R/hs_merge/figures"; echo f > "$R/hs_merge/figures/x.png"
M "$R/hs_merge" 2>err.txt >/dev/null; check "merge over user files refused" 2 $?
grep -q "NOTES.md" err.txt; check "the refusal names the user's files" 0 $?
test -f "$R/hs_merge/NOTES.md" && test -f "$R/hs_merge/figures/x.png"; check "user files kept" 0 $?
M "$R/hs_merge" --force >/dev/null; check "merge --force" 0 $?
test -f "$R/hs_merge/episodes.csv" && test ! -e "$R/hs_merge/NOTES.md"; check "--force replaced them" 0 $?
M "$R/hs_merge" --force >/dev/null; check "re-merge --force of merged results" 0 $?

# 3. A spec may not name a file for telemetry; --lcm-log creates one, never replaces unasked.
spec hs_tel 'telemetry: {enabled: true, url: "file:///'"$S"'/outside/thesis.tex?mode=w"}' > tel.yaml
V tel.yaml --out "$R" 2>err.txt >/dev/null; check "file:// telemetry URL refused" 2 $?
grep -q "tel.yaml:5:[0-9]*: telemetry.url" err.txt; check "URL error has file:line:column" 0 $?
V m.yaml --out "$R" --lcm-url "file://$S/outside/thesis.tex?mode=w" 2>/dev/null >/dev/null
check "--lcm-url file:// refused" 2 $?
V m.yaml --out "$R" --lcm-url "tcpq://127.0.0.1:1" 2>err.txt >/dev/null
check "--lcm-url tcpq:// refused" 2 $?
check "... in one line" 1 "$(wc -l < err.txt)"
spec hs_log > log.yaml
V log.yaml --out "$R" --lcm-log "$S/outside/thesis.tex" 2>err.txt >/dev/null; check "--lcm-log onto an existing file refused" 2 $?
grep -q "exists" err.txt; check "... says it exists" 0 $?
test ! -e "$R/hs_log"; check "... before anything ran" 0 $?
V log.yaml --out "$R" --lcm-log "$R/planted" 2>/dev/null >/dev/null; check "--lcm-log onto a link refused" 2 $?

# 4. A planted journal link is never followed.
spec hs_link > link.yaml
ln -s "$S/outside/thesis.tex" "$R/.hs_link.journal"
V link.yaml --out "$R" 2>err.txt >/dev/null; check "planted journal link refused" 2 $?
grep -q "link" err.txt; check "... says it is a link" 0 $?
test -L "$R/.hs_link.journal" && test ! -e "$R/hs_link"; check "... link kept, nothing written" 0 $?
ln -s "$S/outside/thesis.tex" "$R/.hs_link2.lock"; spec hs_link2 > link2.yaml
V link2.yaml --out "$R" 2>/dev/null >/dev/null; check "planted lock link refused" 2 $?
# A dangling link as the results folder: found before the sweep, no journal left (item 13).
ln -s "$S/nowhere" "$R/hs_dangling"; spec hs_dangling > dangling.yaml
V dangling.yaml --out "$R" --force 2>err.txt >/dev/null; check "dangling link as the results folder" 2 $?
test ! -e "$R/.hs_dangling.journal" && test -L "$R/hs_dangling"; check "... no journal, link kept" 0 $?

# 5. --resume without a journal is an error, and does not replace another spec's results.
spec hs_res 'seed: 7' > seed7.yaml; spec hs_res 'seed: 8' > seed8.yaml
V seed7.yaml --out "$R" >/dev/null; check "seed 7 ran" 0 $?
cp "$R/hs_res/manifest.json" seed7.manifest
V seed8.yaml --out "$R" --resume 2>err.txt >/dev/null; check "--resume without a journal" 2 $?
grep -q "no journal" err.txt; check "... says so" 0 $?
cmp -s seed7.manifest "$R/hs_res/manifest.json"; check "... seed 7 results kept" 0 $?
# With a journal of seed 8 but finished results of seed 7: refused without --force.
# (The journal header names the metrics of a record: episodes.csv's columns after the outcome.)
printf 'vsbench-journal 3 %s 2 %s\n' "$("$VSRUN" seed8.yaml --out "$S/probe" --no-plots -q >/dev/null; grep -o '"spec_sha256": "[0-9a-f]*"' "$S/probe/hs_res/manifest.json" | cut -d'"' -f4)" \
  "$(head -1 "$S/probe/hs_res/episodes.csv" | cut -d, -f9-)" > "$R/.hs_res.journal"
V seed8.yaml --out "$R" --resume 2>err.txt >/dev/null; check "--resume over another spec's results" 2 $?
grep -q "another spec" err.txt; check "... says so" 0 $?
cmp -s seed7.manifest "$R/hs_res/manifest.json"; check "... seed 7 results kept" 0 $?
V seed8.yaml --out "$R" --resume --force >/dev/null; check "--resume --force replaces" 0 $?
rm -rf "$R/hs_res"

# 6. A second vsrun of the same study fails at once, naming the first's PID.
cat > long.yaml <<'Y'
name: hs_long
task: {kind: optical_axis_rotation, magnitudes: {from: 5, to: 175, step: 5}}
controllers: [ibvs, kd, 2.5d]
gains: {ibvs: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1], kd: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1], 2.5d: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}
noise: {sigma_px: 1, trials: 400}
telemetry: {enabled: false}
Y
"$VSRUN" long.yaml --out "$R" --no-plots -q --threads 1 2>/dev/null >/dev/null & first=$!
for _ in $(seq 100); do [ -s "$R/.hs_long.journal" ] && break; sleep 0.1; done
V long.yaml --out "$R" --force 2>err.txt >/dev/null; check "second run of one study" 2 $?
grep -q "PID $first" err.txt; rc=$?; check "... names the first's PID ($(cat err.txt))" 0 $rc
V long.yaml --out "$R" --resume 2>/dev/null >/dev/null; check "second run with --resume" 2 $?
head -c 1000 "$R/.hs_long.journal" | head -1 | grep -q "^vsbench-journal [0-9][0-9]* [0-9a-f]* 42000 [a-z_,]*$"; check "first journal header intact" 0 $?
kill -INT $first; wait $first; check "first run interrupted" 130 $?
rm -f "$R/.hs_long.journal"

# 7. A commit killed between the two renames leaves the old copy aside: it is restored, never
# deleted (the staging folder of a dead process, with .old).
spec hs_old > old.yaml
V old.yaml --out "$R" >/dev/null; cp "$R/hs_old/manifest.json" old.manifest
mv "$R/hs_old" "$R/.hs_old.tmp-999999999.old"
V old.yaml --out "$R" 2>err.txt >/dev/null; check "run after a torn --force commit" 2 $?
cmp -s old.manifest "$R/hs_old/manifest.json"; check "... the old copy is back in place" 0 $?
V old.yaml --out "$R" --force >/dev/null; check "--force commit" 0 $?
ls -a "$R" | grep -q "hs_old\.tmp"; check "... leaves no staging folder" 1 $?

# 13. Two specs with one name: refused before anything runs.
spec hs_twin 'seed: 1' > twin1.yaml; spec hs_twin 'seed: 2' > twin2.yaml
V twin1.yaml twin2.yaml --out "$R" 2>err.txt >/dev/null; check "two specs of one name" 2 $?
test ! -e "$R/hs_twin"; check "... nothing written" 0 $?
V twin1.yaml twin2.yaml --out "$R" --force 2>/dev/null >/dev/null; check "... also with --force" 2 $?

# The root's other contents survived every command above.
snapshot > after.txt
diff before.txt after.txt >/dev/null; rc=$?
check "the results root's other files untouched $(diff before.txt after.txt | head -5 | tr '\n' ' ')" 0 $rc
finish
