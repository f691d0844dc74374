#!/usr/bin/env bash
# Prints the map-level SA / DA / AA (as the DynamicMap benchmark scores a cleaned map) and the
# per-scan means of `dor clean` with the defaults, without and with --map-vote 0.1, on generated
# 40-scan drives and on the labelled KITTI scans (when ../shared/data is there).
# Usage: scripts/map_eval_table.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dor=${1:-$root/build}/bin/dor
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

score() {  # name, clean args...
  local name=$1
  shift
  rm -rf "$work/out"
  "$dor" clean "$@" --out "$work/out" > /dev/null 2>&1
  local plain per_scan voted
  plain=$("$dor" eval --map "$work/out" | sed -n 's/^map ([^)]*): //p')
  per_scan=$("$dor" eval --map "$work/out" | sed -n 's/^per scan [^:]*: //p')
  "$dor" clean --merge "$work/out" --map-vote 0.1 > /dev/null
  voted=$("$dor" eval --map "$work/out" | sed -n 's/^map ([^)]*): //p')
  printf '%-28s map %s | voted %s | per scan %s\n' "$name" "$plain" "$voted" "$per_scan"
}

for drive in "1 straight" "2 straight" "3 straight" "1 curve"; do
  read -r seed motion <<< "$drive"
  "$dor" demo --frames 40 --seed "$seed" --motion "$motion" --out "$work/seq" > /dev/null
  score "generated seed $seed $motion" --kitti "$work/seq"
  rm -rf "$work/seq"
done
kitti=$root/../shared/data/kitti-odometry/sequences/00
if [ -d "$kitti" ]; then
  score "KITTI 00 scans 0-2" --kitti "$kitti" --to 2
else
  echo "KITTI: skipped, no $kitti"
fi
