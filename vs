#!/usr/bin/env bash
# vsbench set-up and entry points (`./vs help` lists them). On a fresh Debian (bookworm) machine:
#   ./vs run     install what is missing, build vsrun, vsspy and the telemetry types, run the quickstart
#   ./vs test    install what is missing, build every target, run every test (ctest)
#   ./vs setup   install and build every target
# Everything the project needs is installed from here; nothing by hand.
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD=${VS_BUILD_DIR:-$ROOT/build}
JOBS=${VS_JOBS:-$(nproc)}

# What `./vs run` needs: the build of vsrun and vsspy (cmake also wants GoogleTest and Google
# Benchmark to configure), the quickstart and its figures.
APT_PACKAGES=(
  build-essential cmake pkg-config git ca-certificates
  libglib2.0-dev libeigen3-dev libopencv-dev libceres-dev libyaml-cpp-dev nlohmann-json3-dev
  libssl-dev liblcm-dev liblcm-bin libode-dev libgtest-dev libbenchmark-dev
  libcli11-dev iproute2 python3 python3-venv python3-pip
  ccache  # compiler cache: a rebuild after a checkout or in a second worktree reuses objects
  python3-dev pybind11-dev  # Python control laws: vsrun embeds the interpreter (cli/python_bridge)
)
# And what every target and test needs besides (`./vs setup`, `./vs test`).
APT_PACKAGES_ALL=(
  default-jdk-headless liblcm-java  # the LCM types' jar for lcm-spy (core/telemetry)
  libjchart2d-java  # cli/vs-lcm-spy: the stock LCM spy GUI needs jchart2d
  slurm-wlm munge slurm-client  # vsrun slurm's end-to-end test
  clang libclang-rt-14-dev  # scripts/sanitize.sh: clang's ASan/UBSan and libFuzzer (tests/fuzz)
)

log() { printf '\033[1m[vs]\033[0m %s\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    log "need root to run: $*"; return 1; fi
}

install_packages() {
  # install_packages [all]: what `./vs run` needs, or (all) what every target needs.
  local wanted=("${APT_PACKAGES[@]}") missing=() installed
  if [ "${1:-}" = all ]; then wanted+=("${APT_PACKAGES_ALL[@]}"); fi
  # One dpkg-query for all of them (a query per package was a third of a second per run).
  # (dpkg-query fails when it knows a package not at all, i.e. one never installed.)
  installed=" $({ dpkg-query -W -f='${Package} ${Status}\n' "${wanted[@]}" 2>/dev/null || true; } \
    | awk '/ install ok installed$/ { printf "%s ", $1 }')"
  for p in "${wanted[@]}"; do
    [[ "$installed" == *" $p "* ]] || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing ${#missing[@]} Debian packages: ${missing[*]}"
    as_root apt-get update -qq
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

python_env() {
  # vsplot (figures) runs in a project-local virtual environment.
  if [ ! -x "$ROOT/.venv/bin/python" ]; then
    log "creating .venv for vsplot"
    /usr/bin/python3 -m venv "$ROOT/.venv"
  fi
  local stamp="$ROOT/.venv/.requirements.sha"
  local want
  want=$(cat "$ROOT"/cli/requirements-plot.txt 2>/dev/null | sha256sum | cut -d' ' -f1)
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    log "installing vsplot's Python packages"
    "$ROOT/.venv/bin/pip" install -q --disable-pip-version-check -r "$ROOT/cli/requirements-plot.txt" pytest
    echo "$want" > "$stamp"
  fi
  # The vsbench package (python/), editable: the venv imports it from this checkout.
  if ! "$ROOT/.venv/bin/python" -c 'import vsbench' 2>/dev/null; then
    log "installing the vsbench Python package into .venv"
    "$ROOT/.venv/bin/pip" install -q --disable-pip-version-check -e "$ROOT/python"
  fi
}

multicast_route() {
  # LCM telemetry uses UDP multicast with ttl=0; loopback has no multicast route by default.
  as_root ip route replace 224.0.0.0/4 dev lo 2>/dev/null || log "warning: could not add the multicast route on lo (telemetry will warn)"
}

configure_args() {
  # ccache when present: paths below the checkout's parent are hashed relative to the build
  # folder, so a second checkout (a worktree, a clean CI checkout) compiles from the cache.
  # It is installed with the packages, so this runs after install_packages.
  CONFIGURE_ARGS=(-DCMAKE_BUILD_TYPE=Release)
  if command -v ccache >/dev/null; then
    CONFIGURE_ARGS+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$ROOT")} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}

# The build's own lines, without those that only say a target is up to date: a build with
# nothing to do prints nothing. Returns the build's exit status.
quiet_build() {
  local status_file rc
  status_file=$(mktemp)
  { if cmake --build "$BUILD" -j"$JOBS" "$@" 2>&1; then rc=0; else rc=$?; fi; echo "$rc" >"$status_file"; } \
    | { grep --line-buffered -v -E '^\[ *[0-9]+%\] Built target ' || true; }
  rc=$(cat "$status_file"); rm -f "$status_file"
  return "$rc"
}

build() {
  # build [TARGET...]: only those targets (`run` needs a few), or every target.
  # Configured once: `cmake --build` configures again by itself when a CMakeLists.txt changes;
  # again here when the Python environment is newer (configured without it, the Python tests
  # only fail, saying what is missing).
  local stamp="$BUILD/.vs_configured"
  if ! grep -qx 'CMAKE_BUILD_TYPE:STRING=Release' "$BUILD/CMakeCache.txt" 2>/dev/null \
     || [ ! -f "$stamp" ] || [ "$ROOT/.venv/.requirements.sha" -nt "$stamp" ]; then
    log "configuring $BUILD"
    configure_args
    cmake -S "$ROOT" -B "$BUILD" "${CONFIGURE_ARGS[@]}" >/dev/null
    touch "$stamp"
  fi
  if [ $# -gt 0 ]; then
    quiet_build --target "$@"
  else
    quiet_build
  fi
  link_commands
}

link_commands() {
  # vsrun, vsplot and vsspy on PATH inside the project's environment (`source .venv/bin/activate`).
  local bin="$ROOT/.venv/bin"
  [ -d "$bin" ] || return 0
  ln -sfn "$BUILD/cli/vsrun" "$bin/vsrun"
  ln -sfn "$ROOT/cli/vsplot" "$bin/vsplot"
  ln -sfn "$BUILD/cli/vsspy/vsspy" "$bin/vsspy"
}

usage() {
  cat <<'EOF'
usage: ./vs [COMMAND] [ARGS...]
  run [ARGS]   install what is missing, build vsrun, vsspy and the Python telemetry types (and
               lcm-spy's jar where a JDK is present), run specs/examples/quickstart.yaml (ARGS go
               to vsrun, e.g. --threads 1); the default command
  test [ARGS]  install what is missing, build every target, run every test (ARGS go to ctest);
               with CI=true or VS_SANITIZE=1 also the sanitizer step
  setup        install what is missing and build every target (tests, benchmarks, fuzzers, plugins)
  sanitize     the sanitizer step alone: build and test under ASan/UBSan in build-asan
  help         this text
After `./vs run` or `./vs setup`, `source .venv/bin/activate` puts vsrun, vsplot and vsspy on PATH.
Environment: VS_BUILD_DIR (default build/), VS_JOBS (default: the number of cores).
EOF
}

setup() {
  # setup [TARGET...]: the packages those targets need (every package without targets), the
  # Python environment, the multicast route, the build.
  if [ $# -gt 0 ]; then install_packages; else install_packages all; fi
  python_env
  multicast_route
  build "$@"
}

cmd=${1:-run}
shift || true
case "$cmd" in
  setup) setup ;;
  run)
    run_targets=(vsrun vsspy vs_lcmtypes_python)
    if command -v javac >/dev/null; then run_targets+=(vsbench_lcmtypes_jar); fi
    setup "${run_targets[@]}"
    "$BUILD/cli/vsrun" specs/examples/quickstart.yaml --out "$ROOT/results" --force "$@"
    log "results: $ROOT/results/quickstart/ (episodes.csv, summary.csv, manifest.json, figures/, README.md)"
    log "vsrun, vsplot and vsspy on PATH: source .venv/bin/activate"
    ;;
  test)
    setup
    (cd "$BUILD" && ctest --output-on-failure -j"$JOBS" "$@")
    # Sanitizer step: unit tests + a subset of the spec/CLI tests + a bounded fuzz run
    # under ASan/UBSan, in build-asan. On in CI; elsewhere with VS_SANITIZE=1; off with =0.
    if [ "${VS_SANITIZE:-$([ "${CI:-}" = true ] && echo 1 || echo 0)}" = 1 ]; then
      log "sanitizer step (scripts/sanitize.sh; VS_SANITIZE=0 skips it)"
      "$ROOT/scripts/sanitize.sh"
    fi
    ;;
  sanitize)
    install_packages all
    "$ROOT/scripts/sanitize.sh" "$@"
    ;;
  help|-h|--help) usage ;;
  *) usage >&2; exit 2 ;;
esac
