#!/usr/bin/env bash
# DOR set-up: installs what is missing (Debian 12, as root), configures, builds, then
#   scripts/dor.sh run   opens dor-gui on the built-in demo scene (without a display: renders
#                        its views headless and prints where the images are)
#   scripts/dor.sh test  runs every test (GUI tests under Xvfb)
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
  xvfb xauth libgl1-mesa-dri libqt5svg5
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
    cd "$build"
    with_display ctest --output-on-failure -j "$jobs"
    ;;
  *)
    echo "usage: scripts/dor.sh [build|run|test]" >&2
    exit 2
    ;;
esac
