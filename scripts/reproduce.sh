#!/usr/bin/env bash
# Reproduce the paper: run every spec under specs/paper/ into results/ and write the
# reproduction report docs/REPRODUCTION.md from their expectations.csv.
#
#   scripts/reproduce.sh [VSRUN] [extra vsrun options, e.g. --threads 2]
#
# VSRUN defaults to the first built vsrun found under build*/cli/. A spec whose expected finding
# fails makes vsrun exit 3 after writing its results; the script runs the remaining specs, writes
# the report, and exits 3 at the end. A spec that errors otherwise (crash, bad spec) is reported
# and skipped; the script then exits with that code at the end.
set -u
cd "$(dirname "$0")/.."
VSRUN="${1:-}"
if [[ -n "$VSRUN" && "$VSRUN" != -* ]]; then shift; else
  VSRUN="$(ls -1 build*/cli/vsrun 2>/dev/null | head -n1)"
fi
[[ -x "$VSRUN" ]] || { echo "reproduce.sh: no vsrun binary (build the vsrun target first)" >&2; exit 2; }

failed=0
error=0
start=$(date +%s)
for spec in specs/paper/*.yaml; do
  echo "== $spec"
  "$VSRUN" "$spec" --out results --no-plots --no-telemetry --force --quiet "$@"
  rc=$?
  if [[ $rc -eq 3 ]]; then failed=1
  elif [[ $rc -ne 0 ]]; then echo "reproduce.sh: $spec failed with exit code $rc (skipped)" >&2; error=$rc; fi
done
"$VSRUN" report results -o docs/REPRODUCTION.md --force
rc=$?
echo "reproduce.sh: wall time $(( $(date +%s) - start )) s"
[[ $error -ne 0 ]] && exit $error
[[ $failed -eq 1 || $rc -eq 3 ]] && exit 3
exit $rc
