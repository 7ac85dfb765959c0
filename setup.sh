#!/usr/bin/env bash
# TSurfaces: install dependencies, build, run the demo or the tests.
#
#   ./setup.sh deps    install the Debian 12 packages that are missing
#   ./setup.sh build   deps + configure (once) + build            (default)
#   ./setup.sh demo    build + run the main example into build/demo/
#   ./setup.sh test    build + run every test with ctest
#
# Environment: BUILD_DIR (default: build), JOBS (default: nproc),
#              CMAKE_ARGS (extra arguments for the first configure).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"

BUILD_DIR="${BUILD_DIR:-build}"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

PACKAGES=(
  cmake g++ make
  libinsighttoolkit5-dev libeigen3-dev libfftw3-dev libgdcm-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  insighttoolkit5-examples
  python3-numpy python3-scipy python3-nibabel python3-skimage python3-matplotlib
  clang-format
)

log() { printf '[setup] %s\n' "$*"; }

is_installed() {
  dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed'
}

do_deps() {
  if ! command -v dpkg >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
    echo "setup.sh: dpkg/apt-get not found; install these packages by hand: ${PACKAGES[*]}" >&2
    exit 1
  fi
  local missing=()
  local p
  for p in "${PACKAGES[@]}"; do
    is_installed "$p" || missing+=("$p")
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    log "all packages already installed"
    return 0
  fi
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "setup.sh: not root and sudo is missing; cannot install: ${missing[*]}" >&2
      exit 1
    fi
    sudo=(sudo)
  fi
  log "installing: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y --no-install-recommends "${missing[@]}"
}

do_build() {
  do_deps
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring $BUILD_DIR"
    # shellcheck disable=SC2086
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
  fi
  log "building with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j"$JOBS"
}

do_demo() {
  do_build
  local out="$BUILD_DIR/demo"
  mkdir -p "$out"
  log "running $BUILD_DIR/examples/TSurfacesEvolveExample $out/"
  "$BUILD_DIR/examples/TSurfacesEvolveExample" "$out/"
  log "demo outputs are in $ROOT/$out/"
}

do_test() {
  do_build
  log "running tests"
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS"
}

case "${1:-build}" in
  deps) do_deps ;;
  build) do_build ;;
  demo) do_demo ;;
  test) do_test ;;
  -h | --help | help)
    sed -n '2,10p' "$0"
    ;;
  *)
    echo "usage: $0 [deps|build|demo|test]" >&2
    exit 2
    ;;
esac
