#!/usr/bin/env bash
# DOR set-up: installs what is missing (Debian 12, as root), configures, builds, then
#   scripts/dor.sh run   opens dor-gui on the built-in demo scene (without a display: renders
#                        its views headless and prints where the images are)
#   scripts/dor.sh test  runs every test (GUI tests under Xvfb); with CHECKS=1 also the
#                        sanitizer builds and the fuzzers (see checks() below)
#   scripts/dor.sh build only builds
# BUILD_DIR (default: build) and JOBS (default: nproc) can be set in the environment.
set -euo pipefail

mode=${1:-build}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libpcl-dev libvtk9-qt-dev qtbase5-dev
  nlohmann-json3-dev libnanoflann-dev libcli11-dev libtbb-dev libgtest-dev libbenchmark-dev
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  slurm-wlm munge
  xvfb xauth libgl1-mesa-dri libqt5svg5
  clang-14 libclang-rt-14-dev
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  echo "== installing: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  echo "== building in $build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$build" -j "$jobs"
}

# Runs a command with a display: the current one, or a private Xvfb.
with_display() {
  if [ -n "${DISPLAY:-}" ]; then
    "$@"
  else
    xvfb-run -a -s "-screen 0 1920x1080x24" "$@"
  fi
}

# The checks CHECKS=1 adds to the tests, each in its own build folder next to $build:
# - AddressSanitizer + UndefinedBehaviorSanitizer (clang): the core, the CLI, the GUI, their
#   tests and the fuzz targets, every test run; then every fuzz target for FUZZ_TIME s (60);
# - ThreadSanitizer: the tests of the core's parallel stages (tests/sanitizers).
checks() {
  local asan=$build-asan tsan=$build-tsan
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer in $asan"
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$asan" -DCMAKE_BUILD_TYPE=Release \
    -DDOR_SANITIZE=address,undefined -DDOR_BUILD_FUZZERS=ON -DDOR_BUILD_BENCH=OFF
  cmake --build "$asan" -j "$jobs"
  (cd "$asan" && ASAN_OPTIONS=detect_leaks=1 with_display ctest --output-on-failure -j "$jobs")
  echo "== fuzzing"
  FUZZ_BUILD_DIR=$asan "$root/scripts/fuzz.sh" "${FUZZ_TIME:-60}"
  echo "== ThreadSanitizer in $tsan"
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$tsan" -DCMAKE_BUILD_TYPE=Release \
    -DDOR_SANITIZE=thread -DDOR_BUILD_GUI=OFF -DDOR_BUILD_BENCH=OFF
  cmake --build "$tsan" -j "$jobs" --target dor_tsan_tests
  (cd "$tsan" && ctest --output-on-failure -j "$jobs" -L tsan)
}

case "$mode" in
  build)
    install_missing
    configure_and_build
    ;;
  run)
    install_missing
    configure_and_build
    shift || true
    if [ -n "${DISPLAY:-}" ]; then
      echo "== opening dor-gui (F1 lists the shortcuts)"
      "$build/bin/dor-gui" "$@"
    else
      # A window on an invisible private display would look hung: draw the images instead.
      out="$build/demo-out"
      echo "== no display (DISPLAY is not set): dor-gui cannot open its window here."
      echo "== rendering the views headless instead (dor-gui --headless) into $out"
      "$build/bin/dor-gui" --headless --out "$out" "$@"
      echo "== images: $out/grid.png (all four views), $out/a.png, b.png, clusters.png, removed.png"
      echo "== results: $out/report.json, static_a.pcd, dynamic_a.pcd, labels_a.bin, labels_b.bin"
      echo "== for the window, run this on a desktop, or with ssh -X, or under xvfb-run with a VNC viewer"
    fi
    ;;
  test)
    install_missing
    configure_and_build
    (cd "$build" && with_display ctest --output-on-failure -j "$jobs")
    # Not yet on every CI run: their time on a 2-core runner is still to be fitted in the budget.
    if [ "${CHECKS:-}" = 1 ]; then checks; fi
    ;;
  *)
    echo "usage: scripts/dor.sh [build|run|test]" >&2
    exit 2
    ;;
esac
