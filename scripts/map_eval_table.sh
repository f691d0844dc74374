#!/usr/bin/env bash
# Prints the map-level SA / DA / AA (as the DynamicMap benchmark scores a cleaned map) and the
# per-scan means of `dor clean` with the default parameters, for the map built with the defaults
# (voxels voted out and seen through left out), with each of those rules alone and with neither,
# on generated 40-scan drives and on the labelled KITTI scans (when the shared data is there).
# Usage: scripts/map_eval_table.sh [BUILD_DIR]   (DOR_SHARED_DATA=DIR: where kitti-odometry/ is)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dor=${1:-$root/build}/bin/dor
kitti=${DOR_SHARED_DATA:-$root/../shared/data}/kitti-odometry/sequences/00
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

map_score() {  # merge options...
  "$dor" clean --merge "$work/out" "$@" > /dev/null 2>&1
  "$dor" eval --map "$work/out" | sed -n 's/^map ([^)]*): //p'
}

score() {  # name, clean args...
  local name=$1
  shift
  rm -rf "$work/out"
  "$dor" clean "$@" --out "$work/out" > /dev/null 2>&1
  local per_scan
  per_scan=$("$dor" eval --map "$work/out" | sed -n 's/^per scan [^:]*: //p')
  echo "$name"
  echo "  defaults          $(map_score)"
  echo "  vote only         $(map_score --map-seen-through 0)"
  echo "  seen through only $(map_score --map-vote 0)"
  echo "  neither           $(map_score --map-vote 0 --map-seen-through 0)"
  echo "  per scan          $per_scan"
}

for drive in "1 straight" "2 straight" "3 straight" "1 curve"; do
  read -r seed motion <<< "$drive"
  "$dor" demo --frames 40 --seed "$seed" --motion "$motion" --out "$work/seq" > /dev/null
  score "generated, seed $seed, $motion" --kitti "$work/seq"
  rm -rf "$work/seq"
done
if [ -d "$kitti" ]; then
  score "KITTI 00, scans 0-2" --kitti "$kitti" --to 2
else
  echo "KITTI: skipped, no $kitti"
fi
