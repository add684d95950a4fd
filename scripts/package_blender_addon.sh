#!/usr/bin/env bash
# Packages the Blender add-on (blender/sphvdb) into the zip Blender installs
# (Edit > Preferences > Add-ons > Install...). The build makes the same zip as
# build/sphvdb_blender.zip.
#   package_blender_addon.sh [OUT.zip]     default: sphvdb_blender.zip in the current folder
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-sphvdb_blender.zip}")
command -v cmake >/dev/null || { echo "package_blender_addon.sh: needs cmake (bash scripts/install-deps.sh)" >&2; exit 2; }
rm -f "$out"
(cd "$root/blender" && cmake -E tar cf "$out" --format=zip sphvdb)
echo "package_blender_addon.sh: wrote $out"
