#!/usr/bin/env bash
# cmake --install puts dor, dor-gui, the desktop entry, its icon and the presets where a desktop
# and `dor --preset` find them. Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
fail=0
for file in bin/dor bin/dor-gui share/applications/dor-gui.desktop \
            share/icons/hicolor/scalable/apps/dor-gui.svg; do
  [ -e "$prefix/$file" ] || { echo "missing: $file"; fail=1; }
done
grep -q '^Exec=dor-gui' "$prefix/share/applications/dor-gui.desktop" || { echo "desktop entry: no Exec=dor-gui"; fail=1; }
grep -q '^Icon=dor-gui$' "$prefix/share/applications/dor-gui.desktop" || { echo "desktop entry: no Icon=dor-gui"; fail=1; }
source_presets=$(cd "$(dirname "$0")/../../resources/presets" && ls *.json | sort | tr '\n' ' ')
installed_presets=$(cd "$prefix/share/dor/presets" && ls *.json | sort | tr '\n' ' ')
[ "$source_presets" = "$installed_presets" ] || { echo "presets: installed '$installed_presets', shipped '$source_presets'"; fail=1; }
# The installed dor finds the installed presets: one added there is offered.
echo '{}' > "$prefix/share/dor/presets/installed-only.json"
"$prefix/bin/dor" run --help | grep -q 'installed-only' ||
  { echo "the installed dor does not look in share/dor/presets"; fail=1; }
[ $fail = 0 ] && echo "installed layout complete"
exit $fail
