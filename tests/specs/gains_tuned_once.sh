#!/usr/bin/env bash
# Gains tuned once per vsrun: paper specs run together in one vsrun (which reuses the gains it
# tuned for an earlier spec when everything tuning reads agrees) give the same tuned gains and the
# same episode table (but wall_us) as each spec run alone (which tunes from scratch). The set mixes
# specs that share tuned gains (sections 4.1, 4.2, 4.5: same camera, target, options, halting
# rules) with one that must not: 4.1 again with options.interaction: desired, an option tuning
# reads. Its IBVS tunes to other gains than 4.1's (checked), so a reuse across the option would
# change its table and gains from its run alone. (4.1's hvs_refined, 2.5d_refined and kd_refined
# are keyed apart too, but tune to the linear laws' gains: noise-free, the DLT is exact, so they
# could not show a wrong reuse.)
#
#   gains_tuned_once.sh VSRUN SOURCE_DIR OUT_DIR          exit 0: identical; 1: not
set -u
vsrun=$1 src=$2 out=$3
status=0
rm -rf "$out" && mkdir -p "$out/together" "$out/alone" || exit 1
specs=(sec4_1_optical_axis_rotation_noise sec4_2_optical_axis_translation_noise
       sec4_5_optical_axis_rotation_depth)
paths=()
for s in "${specs[@]}"; do paths+=("$src/specs/paper/$s.yaml"); done
desired=sec4_1_desired_interaction
sed -e "s/^name: sec4_1_optical_axis_rotation_noise$/name: $desired/" \
    -e 's/^gains: auto$/gains: auto\noptions: {interaction: desired}/' \
    "$src/specs/paper/sec4_1_optical_axis_rotation_noise.yaml" > "$out/$desired.yaml" || exit 1
grep -q '^options: {interaction: desired}$' "$out/$desired.yaml" ||
  { echo "gains_tuned_once: could not derive $desired from sec4_1 (its gains: line?)" >&2; exit 1; }
specs+=("$desired")
paths+=("$out/$desired.yaml")
sets=(--set 'expect=[]' --set 'task.magnitudes=[0.1,0.5]' --set 'noise.trials=1' --set 'noise.sigma_px=[0,0.5]')
common=(--force --no-plots --quiet --no-telemetry --threads 2)
"$vsrun" "${paths[@]}" "${sets[@]}" --out "$out/together" "${common[@]}" > "$out/together.log" 2>&1 ||
  { cat "$out/together.log" >&2; exit 1; }
for p in "${paths[@]}"; do
  "$vsrun" "$p" "${sets[@]}" --out "$out/alone" "${common[@]}" >> "$out/alone.log" 2>&1 ||
    { cat "$out/alone.log" >&2; exit 1; }
done
strip_wall() {
  awk -F, 'BEGIN { OFS = "," }
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_us") drop[i] = 1 }
    { line = ""; sep = ""
      for (i = 1; i <= NF; ++i) if (!(i in drop)) { line = line sep $i; sep = "," }
      print line }' "$1"
}
gains() { python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))["gains"], sort_keys=True))' "$1"; }
for s in "${specs[@]}"; do
  cmp -s <(strip_wall "$out/together/$s/episodes.csv") <(strip_wall "$out/alone/$s/episodes.csv") ||
    { echo "gains_tuned_once: $s: episodes.csv differs when run with the other specs" >&2; status=1; }
  [[ $(gains "$out/together/$s/manifest.json") == "$(gains "$out/alone/$s/manifest.json")" ]] ||
    { echo "gains_tuned_once: $s: tuned gains differ when run with the other specs" >&2; status=1; }
done
# The check above can see a reuse across options only if the option changes the tuned gains.
ibvs_gains() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["gains"]["ibvs"]["gains"])' "$1"; }
[[ $(ibvs_gains "$out/alone/${specs[0]}/manifest.json") != "$(ibvs_gains "$out/alone/$desired/manifest.json")" ]] ||
  { echo "gains_tuned_once: interaction: desired tunes IBVS to the gains of interaction: current; pick an option that changes them" >&2; status=1; }
exit $status
