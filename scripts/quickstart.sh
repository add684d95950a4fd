#!/usr/bin/env bash
# Quick start, command one: installs what is missing, builds, and runs the main job: the
# default scene through the whole pipeline (simulate -> VDB frames -> meshes -> pictures).
#   scripts/quickstart.sh [SCENE.json]      (default: scenes/dam_break.json)
# Output: out/<scene>/frames/*.vdb (and the obstacles' *_obstacles*.ply), meshes/*.ply,
# whitewater/*.ply (spray, foam and bubbles), renders/*.png (obstacles drawn in grey,
# whitewater in white) and out/<scene>/<scene>.mp4
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${1:-$root/scenes/dam_break.json}
"$root/scripts/install-deps.sh"
SPH_BUILD_TARGETS=${SPH_BUILD_TARGETS:-all} "$root/scripts/build.sh"

bin=${SPH_BUILD_DIR:-$root/build}/tools
stem=$(basename "$scene" .json)
out=${SPH_OUT:-$root/out}/$stem
rm -rf "$out/frames" "$out/meshes" "$out/whitewater" "$out/renders"
mkdir -p "$out"
"$bin/sph_sim/sph_sim" "$scene" -o "$out/frames" ${SPH_SIM_ARGS:-}
"$bin/sph_surface/sph_surface" "$out/frames/${stem}"_*.vdb -o "$out/meshes"
# Spray, foam and bubbles from the frames' particles, removed where they leave the container.
"$bin/sph_whitewater/sph_whitewater" "$out/frames/${stem}"_*.vdb -o "$out/whitewater" \
    --container "$scene"
# sph_sim writes the obstacles' surface beside the frames: once when none moves, else one a frame.
obstacles=()
if [[ -f "$out/frames/${stem}_obstacles_0001.ply" ]]; then
    obstacles=(--obstacles "$out/frames")
elif [[ -f "$out/frames/${stem}_obstacles.ply" ]]; then
    obstacles=(--obstacles "$out/frames/${stem}_obstacles.ply")
fi
# The scene's container is drawn as an outline, and the camera framed on it.
"$bin/sph_render/sph_render" "$out/meshes" -o "$out/renders" --video "$out/$stem.mp4" \
    --container "$scene" --whitewater "$out/whitewater" ${obstacles[@]+"${obstacles[@]}"}
echo "quickstart: pictures in $out/renders, video $out/$stem.mp4"
