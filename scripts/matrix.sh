#!/usr/bin/env bash
# The scenario matrix on the report seeds: builds what is needed (scripts/dor.sh build), writes
# docs/matrix.md (the reported table) and BUILD_DIR/matrix.json (every run), and copies the
# overall and per-sensor figures into the README between its matrix markers.
# Further arguments go to `dor matrix`, e.g. --sensors vlp-16 or --set decision.motion.moving_speed=1.
# Tune on the tuning seeds (`dor matrix`, the default), never on these.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}

"$root/scripts/dor.sh" build
"$build/bin/dor" matrix --seeds report --out "$root/docs/matrix.md" --json "$build/matrix.json" "$@"

summary=$(mktemp)
readme=$(mktemp "$root/README.md.XXXXXX")
trap 'rm -f "$summary" "$readme"' EXIT
awk '/^## Overall/ { on = 1 } /^## By case/ { on = 0 } on { sub(/^## /, "#### "); print }' \
  "$root/docs/matrix.md" > "$summary"
awk -v summary="$summary" '
  /<!-- matrix:end -->/ { skip = 0 }
  !skip { print }
  /<!-- matrix:begin -->/ { while ((getline line < summary) > 0) print line; skip = 1 }
' "$root/README.md" > "$readme"
chmod --reference="$root/README.md" "$readme"
mv "$readme" "$root/README.md"
