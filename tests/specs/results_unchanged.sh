#!/usr/bin/env bash
# Results-digest test: every specs/paper/*.yaml runs through the real vsrun on the reduced grid
# of results_unchanged.grid, and the sha256 of its episode table (episodes.csv, or homography.csv
# for the homography study) with the wall-time column (wall_us, time_us) removed is compared with
# results_unchanged.sha256. A change meant to leave results alone must pass unchanged; a change
# of results on purpose regenerates the digests with --update and says why in its commit.
#
#   results_unchanged.sh VSRUN SOURCE_DIR OUT_DIR [--update]
#
# Exit 0: every digest matches (or, with --update, the digest file was rewritten; the specs whose
# digest changed are printed). Exit 1: a digest differs or is missing, a spec has no grid line, a
# grid line names no spec, or vsrun failed.
set -u
vsrun=$1 src=$2 out=$3 mode=${4:-check}
grid_file=$src/tests/specs/results_unchanged.grid
digest_file=$src/tests/specs/results_unchanged.sha256
status=0
fail() { echo "results_unchanged: $*" >&2; status=1; }

[[ -x $vsrun ]] || { echo "results_unchanged: no vsrun at '$vsrun'" >&2; exit 1; }
[[ -f $grid_file ]] || { echo "results_unchanged: no $grid_file" >&2; exit 1; }
mkdir -p "$out" || exit 1

declare -A grid=()
while IFS= read -r line; do
  [[ -z $line || $line == \#* ]] && continue
  grid[${line%%:*}]=${line#*: }
done < "$grid_file"

declare -A want=()
if [[ -f $digest_file ]]; then
  while read -r sha stem; do
    [[ -z $sha || $sha == \#* ]] && continue
    want[$stem]=$sha
  done < "$digest_file"
elif [[ $mode != --update ]]; then
  fail "no digest file $digest_file (create it with --update)"
fi

# The episode table without its wall-time column; columns are found by name in the header.
strip_wall() {
  awk -F, 'BEGIN { OFS = "," }
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_us" || $i == "time_us") drop[i] = 1 }
    { line = ""; sep = ""
      for (i = 1; i <= NF; ++i) if (!(i in drop)) { line = line sep $i; sep = "," }
      print line }' "$1"
}

declare -A got=()
specs=("$src"/specs/paper/*.yaml)
for spec in "${specs[@]}"; do
  stem=$(basename "$spec" .yaml)
  if [[ -z ${grid[$stem]+x} ]]; then
    fail "$stem: no line in $(basename "$grid_file") (add its reduced grid)"
    continue
  fi
  sets=()
  for kv in ${grid[$stem]}; do sets+=(--set "$kv"); done
  # The expectations are written for the full grids; the digest is of the episodes alone. (A
  # homography study has no expectations: the key is the servo study's.)
  grep -q '^study: homography' "$spec" || sets+=(--set 'expect=[]')
  if ! "$vsrun" "$spec" "${sets[@]}" --out "$out" --force --no-plots --quiet \
       --no-telemetry --threads 2 > "$out/$stem.log" 2>&1; then
    fail "$stem: vsrun failed (log: $out/$stem.log)"
    cat "$out/$stem.log" >&2
    continue
  fi
  table=$out/$stem/episodes.csv
  [[ -f $table ]] || table=$out/$stem/homography.csv
  if [[ ! -f $table ]]; then
    fail "$stem: vsrun wrote no episodes.csv or homography.csv"
    continue
  fi
  got[$stem]=$(strip_wall "$table" | sha256sum | cut -d' ' -f1)
done
for stem in "${!grid[@]}"; do
  [[ -f $src/specs/paper/$stem.yaml ]] || fail "$stem: grid line for a spec that does not exist"
done

if [[ $mode == --update ]]; then
  (( status == 0 )) || exit 1
  {
    echo "# sha256 of each paper spec's episode table on its reduced grid (results_unchanged.grid),"
    echo "# wall-time column removed, copied from a run of vsrun: it finds a change of results and backs"
    echo "# none (what does: tests/specs/README.md). Regenerate on purpose only, saying why:"
    echo "#   tests/specs/results_unchanged.sh VSRUN . OUT --update"
    for stem in $(printf '%s\n' "${!got[@]}" | sort); do echo "${got[$stem]} $stem"; done
  } > "$digest_file"
  changed=0
  for stem in $(printf '%s\n' "${!got[@]}" | sort); do
    if [[ -z ${want[$stem]:-} ]]; then echo "new: $stem"; changed=1
    elif [[ ${want[$stem]} != "${got[$stem]}" ]]; then echo "changed: $stem"; changed=1; fi
  done
  for stem in "${!want[@]}"; do [[ -n ${got[$stem]+x} ]] || echo "removed: $stem"; done
  (( changed )) || echo "no spec's results changed"
  echo "wrote $digest_file"
  exit 0
fi

for stem in $(printf '%s\n' "${!got[@]}" | sort); do
  if [[ -z ${want[$stem]:-} ]]; then
    fail "$stem: no digest in $(basename "$digest_file")"
  elif [[ ${want[$stem]} != "${got[$stem]}" ]]; then
    fail "$stem: episodes changed (digest ${got[$stem]}, expected ${want[$stem]}; table in $out/$stem/)"
  fi
done
for stem in "${!want[@]}"; do
  [[ -f $src/specs/paper/$stem.yaml ]] || fail "$stem: digest for a spec that does not exist"
done
(( status == 0 )) && echo "results_unchanged: ${#got[@]} paper specs, episodes unchanged"
exit $status
