#!/usr/bin/env bash
# The scenario matrix on the report seeds: builds what is needed (scripts/dor.sh build), then
# writes docs/matrix.md (the table the README shows) and BUILD_DIR/matrix.json (every run).
# Further arguments go to `dor matrix`, e.g. --sensors vlp-16 or --set decision.moving_speed=1.
# Tune on the tuning seeds (`dor matrix`, the default), never on these.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}

"$root/scripts/dor.sh" build
"$build/bin/dor" matrix --seeds report --out "$root/docs/matrix.md" --json "$build/matrix.json" "$@"
