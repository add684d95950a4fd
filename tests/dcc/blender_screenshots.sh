#!/usr/bin/env bash
# ctest dcc.blender_screenshots: Blender with its interface under Xvfb, a fresh user config
# (no splash, preferences not saved) and scripts folder, running blender_screenshots.py.
#   blender_screenshots.sh ZIP SPH_SIM OUT WORK
# OUT gets the PNGs of docs/blender.md (SPH_DOCS_IMAGES=docs/images regenerates the docs').
set -euo pipefail
zip=$1 sim=$2 out=${SPH_DOCS_IMAGES:-$3} work=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/config" "$work/scripts" "$out"
export BLENDER_USER_CONFIG=$work/config BLENDER_USER_SCRIPTS=$work/scripts
blender -b --factory-startup --python-expr "import bpy; p = bpy.context.preferences; \
p.view.show_splash = False; p.use_preferences_save = False; bpy.ops.wm.save_userpref()" >/dev/null
exec timeout 280 xvfb-run -a -s "-screen 0 1280x800x24" \
    blender --enable-event-simulate -P "$here/blender_screenshots.py" -- "$zip" "$sim" "$out" "$work/run"
