#!/usr/bin/env bash
# vsbench set-up and entry points. On a fresh Debian (bookworm) machine:
#   ./vs run     install what is missing, build vsrun (Release), run specs/examples/quickstart.yaml
#   ./vs test    install what is missing, build every target, run every test (ctest)
#   ./vs setup   install and build every target
# Everything the project needs is installed from here; nothing by hand.
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD=${VS_BUILD_DIR:-$ROOT/build}
JOBS=${VS_JOBS:-$(nproc)}

APT_PACKAGES=(
  build-essential cmake pkg-config git ca-certificates
  libglib2.0-dev libeigen3-dev libopencv-dev libceres-dev libyaml-cpp-dev nlohmann-json3-dev
  libssl-dev liblcm-dev liblcm-bin liblcm-java libode-dev libgtest-dev libbenchmark-dev
  libcli11-dev default-jdk-headless iproute2 python3 python3-venv python3-pip
  ccache  # compiler cache: a rebuild after a checkout or in a second worktree reuses objects
  slurm-wlm munge slurm-client
  libjchart2d-java  # cli/vs-lcm-spy: the stock LCM spy GUI needs jchart2d
  clang libclang-rt-14-dev  # scripts/sanitize.sh: clang's ASan/UBSan and libFuzzer (tests/fuzz)
  python3-dev pybind11-dev  # Python control laws: vsrun embeds the interpreter (cli/python_bridge)
)

log() { printf '\033[1m[vs]\033[0m %s\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    log "need root to run: $*"; return 1; fi
}

install_packages() {
  local missing=() installed
  # One dpkg-query for all of them (a query per package was a third of a second per run).
  # (dpkg-query fails when it knows a package not at all, i.e. one never installed.)
  installed=" $({ dpkg-query -W -f='${Package} ${Status}\n' "${APT_PACKAGES[@]}" 2>/dev/null || true; } \
    | awk '/ install ok installed$/ { printf "%s ", $1 }')"
  for p in "${APT_PACKAGES[@]}"; do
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

# ccache when present: paths below the checkout's parent are hashed relative to the build folder,
# so a second checkout (a worktree) of the same code compiles from the cache.
CCACHE_ARGS=()
if command -v ccache >/dev/null; then
  CCACHE_ARGS=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$ROOT")} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
  export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
fi

build() {
  # build [TARGET...]: only those targets (`run` needs vsrun alone), or every target.
  log "configuring and building ${*:-every target} in $BUILD"
  # Configured once: `cmake --build` configures again by itself when a CMakeLists.txt changes;
  # again here when the Python environment is newer (configured without it, the Python tests
  # only fail, saying what is missing).
  local stamp="$BUILD/.vs_configured"
  if ! grep -qx 'CMAKE_BUILD_TYPE:STRING=Release' "$BUILD/CMakeCache.txt" 2>/dev/null \
     || [ ! -f "$stamp" ] || [ "$ROOT/.venv/.requirements.sha" -nt "$stamp" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "${CCACHE_ARGS[@]}" >/dev/null
    touch "$stamp"
  fi
  if [ $# -gt 0 ]; then
    cmake --build "$BUILD" -j"$JOBS" --target "$@"
  else
    cmake --build "$BUILD" -j"$JOBS"
  fi
}

setup() {
  install_packages
  python_env
  multicast_route
  build "$@"
}

cmd=${1:-run}
shift || true
case "$cmd" in
  setup) setup ;;
  run)
    setup vsrun
    "$BUILD/cli/vsrun" specs/examples/quickstart.yaml --out "$ROOT/results" --force "$@"
    log "results: $ROOT/results/quickstart/ (episodes.csv, summary.csv, manifest.json, figures/, README.md)"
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
    install_packages
    "$ROOT/scripts/sanitize.sh" "$@"
    ;;
  *) echo "usage: ./vs [run|test|setup|sanitize]" >&2; exit 2 ;;
esac
