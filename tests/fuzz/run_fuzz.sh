#!/usr/bin/env bash
# A bounded libFuzzer run of one front door: the spec (seeded with every spec in the
# repository), or a reader of results files (episodes, journal, shard, report, compare: seeded
# with real results the fuzzer writes of its own small spec, tests/fuzz/results_fuzz.cpp).
#   bash run_fuzz.sh FUZZER SOURCE_DIR SCRATCH_DIR [SECONDS] [spec|episodes|journal|shard|report|compare]
# Exits non-zero when the fuzzer finds a crash (the input is left in SCRATCH_DIR/crash-*:
# fix the bug, then keep the input under tests/fuzz/regressions/ (spec) or as a test).
set -euo pipefail
fuzzer=$1 src=$2 scratch=$3 seconds=${4:-30} kind=${5:-spec}
rm -rf "$scratch"
mkdir -p "$scratch/corpus" "$scratch/seeds"
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
if [ "$kind" = spec ]; then
  n=0
  while IFS= read -r -d '' f; do
    cp "$f" "$scratch/seeds/$n.yaml"
    n=$((n + 1))
  done < <(find "$src/specs" "$src/tests" -name '*.yaml' -print0)
  for f in "$src"/tests/fuzz/regressions/*; do
    [ -f "$f" ] && cp "$f" "$scratch/seeds/"
  done
  echo "run_fuzz: $n specs and $(ls "$src"/tests/fuzz/regressions | wc -l) regression inputs as seeds, ${seconds} s"
  # 64 KiB: room for alias structures that expand past the spec's node limit.
  extra=(-max_len=65536 -dict="$src/tests/fuzz/spec.dict")
else
  # The reader's files (results_fuzz.cpp writes each input to a file) go under the scratch folder.
  export TMPDIR="$scratch/tmp"
  mkdir -p "$TMPDIR"
  VS_FUZZ_WRITE_SEEDS="$scratch/seeds" "$fuzzer" -runs=0 "$scratch/corpus" > "$scratch/seeds.log" 2>&1 ||
    { cat "$scratch/seeds.log"; echo "run_fuzz: cannot write the $kind seeds" >&2; exit 1; }
  echo "run_fuzz: $kind reader, $(ls "$scratch/seeds" | wc -l) seeds from a real run, ${seconds} s"
  extra=(-max_len=65536)
fi
# -timeout: one input taking over 10 s is a hang; -rss_limit_mb: memory blow-ups are crashes.
# detect_leaks=0: a leak is not a crash of the front door, and LeakSanitizer's exit at the end
# would make a clean run fail on third-party caches (yaml-cpp, OpenCV).
set +e
"$fuzzer" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 "${extra[@]}" \
  -artifact_prefix="$scratch/" -print_final_stats=1 \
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
