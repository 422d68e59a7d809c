#!/usr/bin/env bash
# vs_compare_table can fail: a value outside its tolerance, a changed text column, a missing row
# exit 1; an expected file that could compare nothing (no rows, a tolerance on no column or not
# a number, a row of the wrong width, a repeated key) exits 2; the table itself exits 0.
#   compare_table_checks.sh VS_COMPARE_TABLE OUT_DIR
set -u
cmp=$1 out=$2
mkdir -p "$out" || exit 1
status=0
expect() {  # expect CODE NAME EXPECTED_TEXT
  printf '%s' "$3" >"$out/$2.csv"
  "$cmp" "$out/$2.csv" "$out/actual.csv" >"$out/$2.log" 2>&1
  local rc=$?
  if [[ $rc != "$1" ]]; then
    echo "compare_table_checks: $2: exit $rc, expected $1:" >&2
    cat "$out/$2.log" >&2
    status=1
  fi
}
head='# key: controller,magnitude
# tolerance: mean_iterations=1
controller,magnitude,outcome_word,mean_iterations
'
cat >"$out/actual.csv" <<'CSV'
controller,magnitude,outcome_word,mean_iterations,extra
ibvs,30,converged,28,1
ibvs,60,converged,33,2
CSV
expect 0 same "${head}ibvs,30,converged,28
ibvs,60,converged,33
"
expect 0 within "${head}ibvs,30,converged,29
"
expect 1 beyond "${head}ibvs,30,converged,29.5
"
expect 1 text "${head}ibvs,30,retreat,28
"
expect 1 missing_row "${head}ibvs,90,converged,28
"
expect 1 not_a_number "${head}ibvs,30,converged,x28
"
expect 1 missing_column "# key: controller,magnitude
controller,magnitude,n_converged
ibvs,30,1
"
expect 2 no_rows "$head"
expect 2 no_key "# tolerance: mean_iterations=1
controller,magnitude,outcome_word,mean_iterations
ibvs,30,converged,28
"
expect 2 tolerance_no_column "# key: controller,magnitude
# tolerance: mean_iteration=1
controller,magnitude,outcome_word,mean_iterations
ibvs,30,converged,28
"
expect 2 tolerance_no_number "# key: controller,magnitude
# tolerance: mean_iterations=one
controller,magnitude,outcome_word,mean_iterations
ibvs,30,converged,28
"
expect 2 short_row "${head}ibvs,30,converged
"
expect 2 repeated_key "${head}ibvs,30,converged,28
ibvs,30,converged,28
"
exit $status
