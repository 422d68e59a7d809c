#!/usr/bin/env bash
# Builds the probes of tests/layering/CMakeLists.txt: the allowed one must compile, each of the
# others must fail on its include (the compiler naming the header it cannot find), not for
# another reason.
#   layering.sh CMAKE BUILD_DIR LOG_DIR
set -u
cmake=$1 build=$2 logs=$3
mkdir -p "$logs" || exit 1
status=0
probe() {  # probe NAME allowed|HEADER
  local log=$logs/$1.log
  "$cmake" --build "$build" --target "vs_layering_$1" >"$log" 2>&1
  local rc=$?
  if [[ $2 == allowed ]]; then
    if [[ $rc != 0 ]]; then echo "FAIL: $1 should compile:"; tail -20 "$log"; status=1
    else echo "ok: $1 compiles"; fi
  elif [[ $rc == 0 ]]; then
    echo "FAIL: $1 compiled: the build let it include $2"; status=1
  elif ! grep -Eq "$2(: No such file or directory|' file not found)" "$log"; then
    echo "FAIL: $1 failed, but not on $2:"; tail -20 "$log"; status=1
  else
    echo "ok: $1 cannot include $2"
  fi
}
probe results_below allowed
probe results_above sweep/sweep.h
probe results_beside spec/spec.h
probe plant_beside control/controller.h
exit $status
