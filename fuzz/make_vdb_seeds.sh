#!/usr/bin/env bash
# Regenerates fuzz/corpus/vdb/ (and points/): small real frame files (216 particles, 20-45 KB each) written by
# sph_sim from fuzz/seeds/tiny_dam.json, one for each kind of frame file sph_sim writes.
# Usage: fuzz/make_vdb_seeds.sh [SPH_SIM (default build/tools/sph_sim/sph_sim)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sim=${1:-$root/build/tools/sph_sim/sph_sim}
out=$root/fuzz/corpus/vdb
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$root/fuzz/seeds/tiny_dam.json
run() { # NAME FRAME ARGS...: keep frame FRAME of a run with ARGS as NAME_FRAME.vdb
    local name=$1 frame=$2
    shift 2
    "$sim" "$scene" -o "$work/$name$frame" -q --frames "$frame" "$@" >/dev/null
    cp "$work/$name$frame/tiny_dam_$(printf %04d "$frame").vdb" "$out/${name}_$(printf %04d "$frame").vdb"
}
mkdir -p "$out"
rm -f "$out"/*.vdb
run density 1 --set output.voxelSize=0.03 --no-surface --no-points --no-vel
run density 6 --set output.voxelSize=0.03 --no-surface --no-points --no-vel
run half 1 --half --set output.voxelSize=0.03 --no-surface --no-points --no-vel
run points 1 --set output.voxelSize=0.06 --no-surface --no-vel
run vel_points 1 --set output.voxelSize=0.06 --no-surface
# fuzz/corpus/points/: the points files of two of those runs (fuzz_points).
points=$root/fuzz/corpus/points
mkdir -p "$points"
rm -f "$points"/*.vdb
cp "$work/vel_points1/points/tiny_dam_0001.vdb" "$points/vel_points_0001.vdb"
cp "$work/points1/points/tiny_dam_0001.vdb" "$points/points_0001.vdb"
ls -l "$out" "$points"
