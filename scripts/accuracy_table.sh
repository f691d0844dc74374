#!/usr/bin/env bash
# Prints SA / DA / AA / IoU / object accuracy for the paper-faithful setting and the defaults on
# the real KITTI pairs (when ../shared/data is there) and on generated scenes.
# Usage: scripts/accuracy_table.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${1:-$root/build}/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo '{"change": {"visibility": {"enabled": false}}, "decision": {"motion": {"enabled": false}, "growth": {"enabled": false}}}' > "$work/paper.json"

score() {  # name, gt labels, points, run args...
  local name=$1 gt=$2 points=$3
  shift 3
  for setting in paper default; do
    local params=()
    [ "$setting" = paper ] && params=(--params "$work/paper.json")
    "$bin/dor" run "$@" "${params[@]}" --out "$work/out" > /dev/null 2>&1
    printf '%-34s %-8s %s\n' "$name" "$setting" \
      "$("$bin/dor" eval --labels "$work/out/labels_a.bin" --gt "$gt" --points "$points" | head -1)"
  done
}

kitti=$root/../shared/data/kitti-odometry/sequences/00
if [ -d "$kitti" ]; then
  gt=$kitti/labels/000000.label
  scan=$kitti/velodyne/000000.bin
  score "KITTI 00 0-1, poses" "$gt" "$scan" --kitti "$kitti" --pair 0 1
  score "KITTI 00 0-1, registration" "$gt" "$scan" --a "$scan" --b "$kitti/velodyne/000001.bin"
  score "KITTI 00 0-2, poses" "$gt" "$scan" --kitti "$kitti" --pair 0 2
else
  echo "KITTI: skipped, no $kitti"
fi
for motion in straight curve; do
  for gap in 0.1 0.3; do
    "$bin/dor" demo --out "$work/demo" --motion "$motion" --gap "$gap" > /dev/null
    score "generated $motion, gap $gap s" "$work/demo/labels/000000.label" "$work/demo/velodyne/000000.bin" \
      --kitti "$work/demo" --pair 0 1
    rm -rf "$work/demo"
  done
done
