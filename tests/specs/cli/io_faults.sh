#!/usr/bin/env bash
# I/O faults: an unwritable output folder, a full one, a results folder that exists
# without --force, a spec on a missing path. Each gives a clear message and the documented exit
# code (2: refused before running, nothing written; 1: the run failed), and leaves nothing
# partial behind: no results folder, no staging folder (.<name>.tmp-<pid>).
#   bash io_faults.sh VSRUN TESTS_SPECS_DIR SCRATCH_DIR
# The full and read-only folders are small tmpfs mounts (root); without the right to mount,
# those checks are skipped with a note and the rest still run.
set -uo pipefail
. "$(dirname "$0")/lib.bash"
MNT=$S/mnt
cleanup() { mountpoint -q "$MNT" 2>/dev/null && umount "$MNT"; }
trap cleanup EXIT
cleanup
rm -rf "$S" && mkdir -p "$S"
V() { "$VSRUN" "$@" --quiet --no-plots --no-telemetry; }

# 13 x 3 x 2 x 12 = 936 episodes: episodes.csv (~110 kB) and the journal do not fit in 64 kB.
cat > "$S/io.yaml" <<'YAML'
name: io
seed: 5
task:
  kind: optical_axis_rotation
  magnitudes: {from: 30, to: 210, step: 15}
controllers: [ibvs]
depth: [true, goal, initial]
noise:
  sigma_px: [0.0, 0.5]
  trials: 12
gains:
  auto: false
  ibvs: 0.1
YAML

# Runs vsrun, checks its exit code and that its message matches.
expect() {  # WANT_RC PATTERN WHAT -- vsrun args...
  local want=$1 pat=$2 what=$3 out rc
  shift 4
  out=$(V "$@" 2>&1); rc=$?
  [ "$rc" = "$want" ] || fail "$what: exit $rc, want $want ($out)"
  echo "$out" | grep -q -- "$pat" || fail "$what: message '$out' lacks '$pat'"
}
# Nothing of the run in DIR but what is listed.
only() {  # DIR WHAT [allowed names...]
  local dir=$1 what=$2
  shift 2
  local left
  left=$(ls -A "$dir" 2>/dev/null | grep -v -x -F "$(printf '%s\n' "$@" '')" | tr '\n' ' ')
  [ -z "$left" ] || fail "$what: left behind in $dir: $left"
}

V "$S/io.yaml" --out "$S/ref" >/dev/null || fail "the reference run"

# --- A spec on a missing path, or not a file: exit 2, the path named, nothing created.
expect 2 "$S/nope.yaml" "missing spec" -- "$S/nope.yaml" --out "$S/out-missing"
expect 2 "$S/nope.yaml" "missing spec (validate)" -- validate "$S/nope.yaml"
mkdir -p "$S/adir.yaml"
expect 2 "adir.yaml" "a folder as the spec" -- "$S/adir.yaml" --out "$S/out-missing"
[ ! -e "$S/out-missing" ] || fail "a missing spec created the output folder"
# A missing spec among good ones: nothing runs at all.
expect 2 "$S/nope.yaml" "missing spec with a good one" -- "$S/io.yaml" "$S/nope.yaml" --out "$S/out-missing"
[ ! -e "$S/out-missing" ] || fail "a missing second spec let the first one run"

# --- A results folder that exists, without --force: exit 2, the folder untouched.
cp -r "$S/ref" "$S/exists"
echo "mine" > "$S/exists/io/notes.txt"
expect 2 "already exists (use --force" "existing results" -- "$S/io.yaml" --out "$S/exists"
diff -r "$S/ref/io" "$S/exists/io" | grep -v -q "Only in $S/exists/io: notes.txt" &&
  fail "a refused run changed the existing results"
[ -f "$S/exists/io/notes.txt" ] || fail "a refused run removed the existing folder's files"
only "$S/exists" "existing results" io
# With --force it is replaced whole (the stray file goes).
V "$S/io.yaml" --out "$S/exists" --force >/dev/null || fail "--force over existing results"
[ ! -e "$S/exists/io/notes.txt" ] || fail "--force kept a file of the old folder"
only "$S/exists" "--force" io

# --- An output path through a regular file (unwritable even for root): exit 2.
echo x > "$S/afile"
expect 2 "cannot create" "output under a file" -- "$S/io.yaml" --out "$S/afile/sub"
expect 2 "cannot create" "output is a file" -- "$S/io.yaml" --out "$S/afile"
[ "$(cat "$S/afile")" = x ] || fail "the file given as --out was changed"

# --- A journal planted as a link: refused (exit 2), the link kept, nothing else written.
mkdir -p "$S/devfull"
ln -s /dev/full "$S/devfull/.io.journal"
expect 2 "does not write through links" "journal planted as a link" -- "$S/io.yaml" --out "$S/devfull"
only "$S/devfull" "journal planted as a link" .io.journal

# --- Not writable: a read-only mount (or a mode-555 folder when not root): the run failed
# (exit 1), the spec is fine (exit 2 is a spec or usage error).
mkdir -p "$MNT"
if mount -t tmpfs -o size=64k tmpfs "$MNT" 2>/dev/null; then
  HAVE_MOUNT=1
  mount -o remount,ro "$MNT"
  expect 1 "Read-only file system" "read-only output folder" -- "$S/io.yaml" --out "$MNT"
  expect 1 "Read-only file system" "read-only output folder (a subfolder)" -- "$S/io.yaml" --out "$MNT/sub"
  mount -o remount,rw "$MNT"
  only "$MNT" "read-only output folder"
else
  HAVE_MOUNT=0
  echo "io_faults: SKIP the tmpfs checks (cannot mount here)"
  if [ "$(id -u)" != 0 ]; then
    mkdir -p "$S/ro" && chmod 555 "$S/ro"
    expect 1 "Permission denied" "mode-555 output folder" -- "$S/io.yaml" --out "$S/ro"
    only "$S/ro" "mode-555 output folder"
  fi
fi

# --- A full output folder: the run fails (exit 1) with the file it could not write; no results
# folder, no staging folder. The journal stays, and once there is room --resume finishes with
# the results of a run that never failed (a journal line torn by ENOSPC must not be misread).
if [ $HAVE_MOUNT = 1 ]; then
  expect 1 "cannot write .*: No space left on device" "full output folder" -- "$S/io.yaml" --out "$MNT" --threads 2
  [ ! -e "$MNT/io" ] || fail "full output folder: a results folder was committed"
  [ -z "$(find "$MNT" -maxdepth 1 -name '.io.tmp-*')" ] || fail "full output folder: staging left behind"
  only "$MNT" "full output folder" .io.journal
  mount -o remount,size=4m "$MNT"
  V "$S/io.yaml" --out "$MNT" --resume >/dev/null 2>&1 || fail "--resume once there is room"
  cmp -s <(cut -d, -f1-13,15- "$MNT/io/episodes.csv") <(cut -d, -f1-13,15- "$S/ref/io/episodes.csv") ||
    fail "full disk + --resume: episodes.csv differs from the reference: $(diff <(cut -d, -f1-13,15- "$MNT/io/episodes.csv") <(cut -d, -f1-13,15- "$S/ref/io/episodes.csv") | head -4)"
  cmp -s "$MNT/io/summary.csv" "$S/ref/io/summary.csv" || fail "full disk + --resume: summary.csv differs"
  only "$MNT" "after the resume" io
  umount "$MNT"
fi

# --- A report is a file written beside its destination and renamed into place: onto a device
# (/dev/full) it is refused, exit 2, saying why.
printf 'name: rep\ntask: {magnitudes: [30]}\ncontrollers: [ibvs]\ngains: {ibvs: 0.1}\nexpect: [{id: e, claim: c, outcome: converged}]\n' > "$S/rep.yaml"
V "$S/rep.yaml" --out "$S/rep" >/dev/null 2>&1 || fail "a run for the report"
"$VSRUN" report "$S/rep" --output /dev/full >/dev/null 2>"$S/rep.err"; rc=$?
[ $rc = 2 ] || fail "report onto /dev/full: exit $rc, expected 2"
grep -q "/dev/full exists and is not a regular file" "$S/rep.err" ||
  fail "report onto /dev/full does not say why: $(cat "$S/rep.err")"

finish
