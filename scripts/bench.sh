#!/usr/bin/env bash
# DOR beside the paper's pipeline written with PCL's classes and Open3D (dor_compare_bench), and
# the peak memory of `dor run` on the KITTI pair and a generated 2 M-point pair. Builds what is
# needed, writes docs/bench.md and copies it into the README between its bench markers.
#   scripts/bench.sh [dor_compare_bench options, e.g. --runs 9 --inputs kitti,120k]
# Run it on an idle machine: the times are wall-clock.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
data=${DOR_SHARED_DATA:-$root/../shared/data}
kitti=$data/kitti-odometry/sequences/00

"$root/scripts/dor.sh" build

work=$(mktemp -d)
table=$(mktemp "$root/docs/bench.md.XXXXXX")
readme=$(mktemp "$root/README.md.XXXXXX")
trap 'rm -rf "$work" "$table" "$readme"' EXIT

"$build/bin/dor_compare_bench" --data "$data" --out "$work/compare.md" "$@"

# Peak resident memory of one `dor run`, in MB (GNU time reports KB).
peak_mb() {
  /usr/bin/time -f %M -o "$work/rss" "$build/bin/dor" run "$@" --out "$work/run" > /dev/null 2>&1
  echo $(($(cat "$work/rss") / 1024))
}
{
  cat "$work/compare.md"
  echo
  echo "### Peak memory of \`dor run\` (pipeline, reading and writing included)"
  echo
  echo "| input | points a frame | peak RSS MB |"
  echo "|---|---|---|"
  if [ -d "$kitti/velodyne" ]; then
    echo "| KITTI 00, scans 0→1 | 124,668 | $(peak_mb --kitti "$kitti" --pair 0 1) |"
  fi
  "$build/bin/dor" demo --seed 2 --points-scale 16 --out "$work/demo2m" > /dev/null
  points=$(($(stat -c %s "$work/demo2m/velodyne/000000.bin") / 16))
  echo "| generated, seed 2, points × 16 | $(echo "$points" | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta') | $(peak_mb --kitti "$work/demo2m" --pair 0 1) |"
} > "$table"
chmod 644 "$table"
mv "$table" "$root/docs/bench.md"

awk -v table="$root/docs/bench.md" '
  /<!-- bench:end -->/ { skip = 0 }
  !skip { print }
  /<!-- bench:begin -->/ {
    while ((getline line < table) > 0) {
      if (line ~ /^## /) continue
      sub(/^### /, "#### ", line)
      print line
    }
    skip = 1
  }
' "$root/README.md" > "$readme"
chmod --reference="$root/README.md" "$readme"
mv "$readme" "$root/README.md"
echo "== wrote $root/docs/bench.md and the README's performance section"
