#!/usr/bin/env bash
# A bounded libFuzzer run of the spec front door, seeded with every spec in the repository.
#   bash run_fuzz.sh FUZZER SOURCE_DIR SCRATCH_DIR [SECONDS]
# Exits non-zero when the fuzzer finds a crash (the input is left in SCRATCH_DIR/crash-*:
# fix the bug, then keep the input under tests/fuzz/regressions/).
set -euo pipefail
fuzzer=$1 src=$2 scratch=$3 seconds=${4:-30}
rm -rf "$scratch"
mkdir -p "$scratch/corpus" "$scratch/seeds"
n=0
while IFS= read -r -d '' f; do
  cp "$f" "$scratch/seeds/$n.yaml"
  n=$((n + 1))
done < <(find "$src/specs" "$src/tests" -name '*.yaml' -print0)
for f in "$src"/tests/fuzz/regressions/*; do
  [ -f "$f" ] && cp "$f" "$scratch/seeds/"
done
echo "run_fuzz: $n specs and $(ls "$src"/tests/fuzz/regressions | wc -l) regression inputs as seeds, ${seconds} s"
# -timeout: one input taking over 10 s is a hang; -rss_limit_mb: memory blow-ups are crashes.
# detect_leaks=0: a leak is not a crash of the front door, and LeakSanitizer's exit at the end
# would make a clean run fail on third-party caches (yaml-cpp, OpenCV).
set +e
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$fuzzer" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
  -dict="$src/tests/fuzz/spec.dict" -artifact_prefix="$scratch/" -print_final_stats=1 \
  "$scratch/corpus" "$scratch/seeds" > "$scratch/fuzz.log" 2>&1
rc=$?
set -e
# The log without libFuzzer's per-input progress lines.
grep -v -E '^#[0-9]+.*(NEW|REDUCE|pulse|RELOAD)' "$scratch/fuzz.log" || true
found=$(find "$scratch" -maxdepth 1 \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
if [ "$rc" != 0 ] || [ "$found" != 0 ]; then
  echo "run_fuzz: FAILED (exit $rc, $found inputs kept in $scratch)" >&2
  exit 1
fi
echo "run_fuzz: no crash"
