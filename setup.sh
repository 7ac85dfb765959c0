#!/usr/bin/env bash
# TSurfaces: install dependencies, build, run the demo or the tests.
#
#   ./setup.sh deps    install the Debian 12 packages that are missing
#   ./setup.sh build   deps + configure (once) + build            (default)
#   ./setup.sh demo    build + segment ITK's example MR images with tsurfaces into build/demo/
#   ./setup.sh test    build + run every test with ctest, then the fuzz targets' short runs (clang's libFuzzer,
#                      with ASan + UBSan, in $SANITIZE_DIR)
#   ./setup.sh fuzz    deps + only the fuzz targets' build and short runs
#   ./setup.sh sanitize  deps + build everything with clang, ASan and UBSan in $SANITIZE_DIR and run every test
#
# Environment: BUILD_DIR (default: build), SANITIZE_DIR (default: build-sanitize), JOBS (default: nproc),
#              CMAKE_ARGS (extra arguments for the first configure).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"

BUILD_DIR="${BUILD_DIR:-build}"
SANITIZE_DIR="${SANITIZE_DIR:-build-sanitize}"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

PACKAGES=(
  cmake g++ make
  libinsighttoolkit5-dev libeigen3-dev libfftw3-dev libgdcm-tools zlib1g-dev libjpeg-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  insighttoolkit5-examples
  python3-numpy python3-scipy python3-nibabel python3-skimage python3-matplotlib python3-pil
  libvtk9-dev python3-vtk9 xvfb python3-distributed
  clang-format clang libclang-rt-14-dev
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
  local data=/usr/share/doc/insighttoolkit5-examples/examples/Data
  local tool="$BUILD_DIR/tools/tsurfaces/tsurfaces"
  mkdir -p "$out"
  # The main job: T-snakes and a T-surface on ITK's example MR images (seeds and intensity models are the
  # ITK Software Guide's for the proton-density slice; see README.md for the 3D volume's).
  log "white matter of BrainProtonDensitySlice.png (T-snake)"
  "$tool" segment "$data/BrainProtonDensitySlice.png" -o "$out/brain_white_matter.vtk" \
    --label "$out/brain_white_matter_label.png" --report "$out/brain_white_matter.json" \
    --overlay "$out/brain_white_matter_overlay.png" --seed 60,116 --mean 165 --stddev 5 --k 3
  log "ventricle of BrainProtonDensitySlice.png (T-snake)"
  "$tool" segment "$data/BrainProtonDensitySlice.png" -o "$out/brain_ventricle.vtk" \
    --label "$out/brain_ventricle_label.png" --report "$out/brain_ventricle.json" \
    --overlay "$out/brain_ventricle_overlay.png" --seed 81,112 --mean 230 --stddev 10 --k 2
  log "body outline of RatLungSlice1.mha (shrink-wrapping T-snake)"
  "$tool" segment "$data/RatLungSlice1.mha" -o "$out/rat_lung_body.vtk" --report "$out/rat_lung_body.json" \
    --overlay "$out/rat_lung_body_overlay.png" --shrink --threshold 30
  log "white matter of KmeansTest_T1UCharRaw.nii.gz (T-surface, 2 x 2 x 3 mm, rotated)"
  "$tool" segment "$data/KmeansTest_T1UCharRaw.nii.gz" -o "$out/t1_white_matter.vtk" \
    --label "$out/t1_white_matter_label.nii.gz" --report "$out/t1_white_matter.json" \
    --overlay "$out/t1_white_matter_overlay.png" --seed 90,197,122 --mean 108 --stddev 6 --k 2
  if command -v xvfb-run >/dev/null 2>&1 && "$tool" --version | grep -q "VTK"; then
    log "the T1 white matter surface rendered over the volume's slices (VTK, off screen under xvfb-run)"
    xvfb-run -a "$tool" segment "$data/KmeansTest_T1UCharRaw.nii.gz" -o "$out/t1_white_matter.vtp" \
      --render "$out/t1_white_matter_render.png" --seed 90,197,122 --mean 108 --stddev 6 --k 2 --quiet
  fi
  log "the engine alone: topology changes without an image"
  "$BUILD_DIR/examples/TSurfacesEvolveExample" "$out/"
  log "demo outputs (meshes, label images, reports, overlay pictures) are in $ROOT/$out/"
}

do_test() {
  do_build
  log "running tests"
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS"
  do_fuzz
}

# The sanitizer build: clang (libFuzzer is clang's), ASan + UBSan, -O1 with line tables for the reports. The
# sanitizers end a test at their first report; reports inside ITK (its leaks on damaged files, a null-pointer offset
# in ConnectedComponentImageFilter) are suppressed (test/sanitizers/).
configure_sanitized() {
  if [ ! -f "$SANITIZE_DIR/CMakeCache.txt" ]; then
    log "configuring $SANITIZE_DIR (clang, AddressSanitizer, UndefinedBehaviorSanitizer, libFuzzer)"
    cmake -S . -B "$SANITIZE_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_COMPILER=clang++ -DTSurfaces_USE_SANITIZERS=ON -DTSurfaces_BUILD_FUZZERS=ON \
      -DTSurfaces_BUILD_BENCHMARKS=OFF -DTSurfaces_BUILD_EXAMPLES=OFF
  fi
  export ASAN_OPTIONS=detect_leaks=1
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$ROOT/test/sanitizers/ubsan.supp"
  export LSAN_OPTIONS="suppressions=$ROOT/test/sanitizers/lsan.supp:print_suppressions=0"
}

# The fuzz targets alone (about a minute to build, two and a half minutes to run).
do_fuzz() {
  configure_sanitized
  log "building the fuzz targets"
  cmake --build "$SANITIZE_DIR" -j"$JOBS" --target TSurfacesInputFilesFuzzer TSurfacesCommandLineFuzzer
  log "running the fuzz targets"
  ctest --test-dir "$SANITIZE_DIR" --output-on-failure -L '^fuzz$' -R '^fuzz[.]'
}

do_sanitize() {
  do_deps
  configure_sanitized
  log "building everything with the sanitizers, $JOBS jobs"
  cmake --build "$SANITIZE_DIR" -j"$JOBS"
  log "running every test with the sanitizers"
  ctest --test-dir "$SANITIZE_DIR" --output-on-failure -j"$JOBS"
}

case "${1:-build}" in
  deps) do_deps ;;
  build) do_build ;;
  demo) do_demo ;;
  test) do_test ;;
  fuzz)
    do_deps
    do_fuzz
    ;;
  sanitize) do_sanitize ;;
  -h | --help | help)
    sed -n '2,14p' "$0"
    ;;
  *)
    echo "usage: $0 [deps|build|demo|test|fuzz|sanitize]" >&2
    exit 2
    ;;
esac
