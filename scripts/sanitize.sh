#!/usr/bin/env bash
# The unit tests and a representative subset of the spec-driven and CLI tests under
# AddressSanitizer + UndefinedBehaviorSanitizer (top-level option VS_SANITIZE), in a build of
# its own. With clang (Debian: clang, libclang-rt-14-dev) the same build also has the spec
# fuzzer (tests/fuzz/), whose bounded run is part of the subset.
#   scripts/sanitize.sh [extra ctest args]
# Environment: VS_ASAN_BUILD_DIR (default build-asan), VS_JOBS (default nproc),
#   VS_FUZZ_SECONDS (default 30), VS_SANITIZE_TESTS (a ctest -R regex replacing the subset).
# `./vs test` runs this after the ordinary tests when CI=true or VS_SANITIZE=1.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${VS_ASAN_BUILD_DIR:-$ROOT/build-asan}
JOBS=${VS_JOBS:-$(nproc)}
log() { printf '\033[1m[sanitize]\033[0m %s\n' "$*" >&2; }

compiler=()
debug=-g1
if command -v clang++ >/dev/null; then
  compiler=(-DCMAKE_CXX_COMPILER=clang++)
  debug=-gline-tables-only  # file:line in reports at little build cost
fi
launcher=()
if command -v ccache >/dev/null; then  # as ./vs builds: paths hashed relative to the checkout's parent
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$ROOT")} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
fi
t0=$(date +%s)
log "configuring $BUILD (VS_SANITIZE=ON${compiler:+, clang++})"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DVS_SANITIZE=ON "${compiler[@]}" "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$debug" -DVS_FUZZ_SECONDS="${VS_FUZZ_SECONDS:-30}" >/dev/null
targets=(vs_unit_tests vsrun vs_compare_table)
# (grep reads the whole list: with -q it would close the pipe early and, under pipefail, fail)
if [ "$(cmake --build "$BUILD" --target help | grep -c vs_spec_fuzz)" != 0 ]; then
  targets+=(vs_spec_fuzz vs_episodes_fuzz vs_journal_fuzz vs_shard_fuzz vs_report_fuzz vs_compare_fuzz)
fi
log "building ${targets[*]}"
cmake --build "$BUILD" -j"$JOBS" --target "${targets[@]}"
t1=$(date +%s)

# The subset: every unit test (GoogleTest names hold a '.'), the spec test of the IBVS findings
# with its table, the CLI tests that exercise the file handling (exit codes, I/O faults, resume
# after SIGKILL/SIGINT), and the bounded fuzz runs (the spec and the results readers). Left
# out: the paper-scale specs (minutes each without sanitizers), shards + merge (2.5 min under ASan; merge.cpp's unit tests stay in),
# Slurm, LCM over the network, vsplot (Python).
subset=${VS_SANITIZE_TESTS:-'(\.|^spec_ibvs_task1_findings|^cli_(exit_codes|io_faults|resume)$|^fuzz_(spec|episodes|journal|shard|report|compare)$)'}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}
log "running the sanitized subset"
cd "$BUILD"
rc=0
ctest --output-on-failure -j"$JOBS" -R "$subset" -E '^telemetry\.' "$@" || rc=$?
t2=$(date +%s)
log "build $((t1 - t0)) s, tests $((t2 - t1)) s"
exit $rc
