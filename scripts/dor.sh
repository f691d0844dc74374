#!/usr/bin/env bash
# DOR set-up: installs what is missing (Debian 12, as root), configures, builds, then
#   scripts/dor.sh run   opens dor-gui on the built-in demo scene (without a display: renders
#                        its views headless and prints where the images are)
#   scripts/dor.sh test  runs every test (GUI tests under Xvfb); on CI (CI=true) or with CHECKS=1
#                        also the sanitizer builds and the fuzzers (checks() below; CHECKS=0:
#                        without them)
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

# Phase times, printed at the end (and when a phase fails) so that a CI log shows where the time went.
phase_names=() phase_times=() phase_name="" phase_start=$SECONDS
phase() {
  end_phase
  phase_name=$1 phase_start=$SECONDS
  echo "== $(date +%T) $1"
}
end_phase() {
  [ -n "$phase_name" ] || return 0
  phase_names+=("$phase_name") phase_times+=($((SECONDS - phase_start)))
  phase_name=""
}
print_phases() {
  end_phase
  [ ${#phase_names[@]} -gt 0 ] || return 0
  echo "== time per phase:"
  for i in "${!phase_names[@]}"; do printf '%6d s  %s\n' "${phase_times[$i]}" "${phase_names[$i]}"; done
  printf '%6d s  total\n' "$SECONDS"
}
trap print_phases EXIT

# What the sanitizer builds share: clang (the fuzzers need it), -O1 (half the compile time of
# -O3, and what the sanitizers' documentation suggests), line tables for the reports, no
# benchmarks.
sanitizer_build_options=(
  -DCMAKE_BUILD_TYPE=Release
  "-DCMAKE_C_FLAGS_RELEASE=-O1 -gline-tables-only -DNDEBUG"
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only -DNDEBUG"
  -DDOR_BUILD_BENCH=OFF
)
configure_with_clang() {
  CC=clang-14 CXX=clang++-14 cmake -S "$root" "${sanitizer_build_options[@]}" "$@" >/dev/null
}

# The checks that follow the tests on CI (CI=true) or with CHECKS=1, in folders next to $build:
# - AddressSanitizer + UndefinedBehaviorSanitizer: the core, the CLI, the GUI, their tests and the
#   libFuzzer targets, in one build; every test runs under it (the GUI's under Xvfb) but the four
#   whole `dor clean` drives below, which re-run what shorter tests already run under it.
#   LeakSanitizer's suppressions, for third-party leaks only, are in tests/sanitizers/lsan.supp;
# - the libFuzzer targets of that build, each for FUZZ_TIME s (60), two at a time on two cores
#   (scripts/fuzz.sh);
# - ThreadSanitizer: the tests of the core's parallel stages and of the GUI's background runner
#   (tests/sanitizers), only those targets built.
# README, Testing, has each phase's time on a clean clone.
asan_left_out='^(Clean\.FourShardsAndAMergeGiveTheSameBytesAsOneRun|slurm_clean|Clean\.CleansEveryScanAndPrintsProgressAndThroughput|Clean\.AKilledRunResumesToTheSameBytes)$'
asan_env() {
  export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1
  export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0
  export UBSAN_OPTIONS=print_stacktrace=1
}
checks() {
  local asan=$build-asan tsan=$build-tsan
  phase "ASan+UBSan: build (core, CLI, GUI, tests, fuzzers) in $asan"
  configure_with_clang -B "$asan" -DDOR_SANITIZE=address,undefined -DDOR_BUILD_FUZZERS=ON
  cmake --build "$asan" -j "$jobs"
  phase "ASan+UBSan: the tests without a GUI"
  (asan_env && cd "$asan" && ctest --output-on-failure -j "$jobs" -LE gui -E "$asan_left_out")
  phase "ASan+UBSan: the GUI tests"
  # Mesa's GL driver, loaded for good, so that LeakSanitizer finds what it keeps (see lsan.supp).
  local gl_driver
  gl_driver=$(find /usr/lib/*/dri -name swrast_dri.so 2>/dev/null | head -1)
  (asan_env && cd "$asan" &&
    LD_PRELOAD=$gl_driver with_display ctest --output-on-failure -j "$jobs" -L gui -E "$asan_left_out")
  phase "fuzzers: each for ${FUZZ_TIME:-60} s, $jobs at a time"
  FUZZ_BUILD_DIR=$asan "$root/scripts/fuzz.sh" "${FUZZ_TIME:-60}"
  phase "ThreadSanitizer: build of its tests in $tsan"
  configure_with_clang -B "$tsan" -DDOR_SANITIZE=thread -DDOR_BUILD_GUI=OFF
  cmake --build "$tsan" -j "$jobs" --target dor_tsan_tests dor_tsan_gui_tests
  phase "ThreadSanitizer: the tests of the parallel stages and the GUI's runner"
  (cd "$tsan" && ctest --output-on-failure -j "$jobs" -L tsan)
  end_phase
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
    phase "build in $build"
    configure_and_build
    phase "every test"
    (cd "$build" && with_display ctest --output-on-failure -j "$jobs")
    end_phase
    if [ "${CHECKS:-}" = 1 ] || { [ "${CI:-}" = true ] && [ "${CHECKS:-}" != 0 ]; }; then checks; fi
    ;;
  *)
    echo "usage: scripts/dor.sh [build|run|test]" >&2
    exit 2
    ;;
esac
