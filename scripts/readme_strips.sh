#!/usr/bin/env bash
# Renders the README's gallery: for each example scene a strip of 4 frames side by side,
# docs/images/strip_<scene>.png, through sph_sim -> sph_surface -> sph_render at a coarse
# resolution (a few minutes in all on 2 cores; obstacles in grey, from sph_sim's obstacle
# meshes). Needs ImageMagick's `convert`.
#
#   bash scripts/readme_strips.sh            # every scene of the specs below
#   bash scripts/readme_strips.sh forces     # only some (scene stems)
#
# Tools: $SPH_SIM, $SPH_SURFACE, $SPH_RENDER, else build/, build-lead/, build-surfacing/,
# build-render/ of this repository. Everything but docs/images/strip_*.png goes to a temporary
# directory under /tmp, removed at the end (SPH_KEEP=1 keeps it).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
images="$repo/docs/images"
size="240x180"
maxBytes=$((150 * 1024))

die() { echo "readme_strips: error: $*" >&2; exit 1; }
say() { echo "readme_strips: $*" >&2; }

findTool() {  # name envVar
    local name="$1" var="$2" build
    if [[ -n "${!var:-}" ]]; then
        [[ -x "${!var}" ]] || die "\$$var=${!var}: not an executable file"
        echo "${!var}"; return
    fi
    for build in build build-lead build-surfacing build-render; do
        if [[ -x "$repo/$build/tools/$name/$name" ]]; then
            echo "$repo/$build/tools/$name/$name"; return
        fi
    done
    die "$name: not found in build*/tools/$name/ (build it, or set \$$var)"
}

command -v convert >/dev/null \
    || die "ImageMagick's convert not found (apt-get install -y imagemagick)"
sim="$(findTool sph_sim SPH_SIM)"
surface="$(findTool sph_surface SPH_SURFACE)"
render="$(findTool sph_render SPH_RENDER)"

work="$(mktemp -d /tmp/sph_strips.XXXXXX)"
cleanup() {
    if [[ "${SPH_KEEP:-0}" == 1 ]]; then say "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
mkdir -p "$images"

# scene stem | frames | fps | frames shown | --set overrides | sph_render options (optional)
specs=(
    "dam_break|45|60|1 12 24 45|particles.spacing=0.0103"
    "dam_break_surface_tension|45|60|1 12 24 45|particles.spacing=0.0103"
    "cube_to_sphere|24|240|1 4 8 24|particles.spacing=0.0067"
    # the sphere sits under the water: see-through water shows it
    "forces|150|60|30 90 126 150|particles.spacing=0.024|--alpha 0.4"
    # from above, into the glass and the tub
    "glass|90|60|1 15 30 90|particles.spacing=0.008|--camera 30,50"
    # the paddle (half a turn a second, symmetric under a half turn) at 45, 90, 135 and 0 degrees
    "mixer|72|24|6 12 42 72|particles.spacing=0.012|--camera 30,60"
    "wave_tank|120|30|30 60 90 120|particles.spacing=0.02|--camera 25,30"
    # the tap's jet and the glass filling, from above
    "faucet|90|30|10 30 60 90|particles.spacing=0.006|--camera 30,55"
    # over the ramp, past the pillar and out of the open end
    "obstacle_course|60|30|8 20 35 60|particles.spacing=0.02|--camera 35,35"
)

selected=("$@")
for spec in "${specs[@]}"; do
    IFS='|' read -r stem frames fps shown sets look <<<"$spec"
    if (( ${#selected[@]} )) && [[ " ${selected[*]} " != *" $stem "* ]]; then continue; fi
    scene="$repo/scenes/$stem.json"
    [[ -f "$scene" ]] || die "$scene: no such scene"
    dir="$work/$stem"
    mkdir -p "$dir"
    setArgs=(--set "time.fps=$fps")
    for s in $sets; do setArgs+=(--set "$s"); done
    say "$stem: sph_sim scenes/$stem.json --frames $frames ${setArgs[*]}"
    start=$SECONDS
    "$sim" "$scene" -o "$dir/frames" --overwrite --frames "$frames" "${setArgs[@]}" -q >"$dir/sim.log" 2>&1 \
        || die "$stem: sph_sim failed: $(tail -n 3 "$dir/sim.log")"
    simSeconds=$((SECONDS - start))
    vdbs=()
    for f in $shown; do
        vdbs+=("$dir/frames/$(printf '%s_%04d.vdb' "$stem" "$f")")
    done
    "$surface" "${vdbs[@]}" -o "$dir/meshes" >"$dir/surface.log" 2>&1 \
        || die "$stem: sph_surface failed: $(tail -n 3 "$dir/surface.log")"
    # The obstacles sph_sim wrote beside the frames: one mesh when none moves, else one a frame
    # (sph_render picks the shown frames' ones out of the folder by number).
    obstacles=()
    if [[ -f "$dir/frames/${stem}_obstacles_0001.ply" ]]; then
        obstacles=(--obstacles "$dir/frames")
    elif [[ -f "$dir/frames/${stem}_obstacles.ply" ]]; then
        obstacles=(--obstacles "$dir/frames/${stem}_obstacles.ply")
    fi
    # All four meshes in one folder: sph_render frames one camera on all of them (and on their
    # obstacles).
    "$render" "$dir/meshes" -o "$dir/renders" --size "$size" $look -q --container "$scene" \
        ${obstacles[@]+"${obstacles[@]}"} >"$dir/render.log" 2>&1 \
        || die "$stem: sph_render failed: $(tail -n 3 "$dir/render.log")"
    labelled=()
    for f in $shown; do
        png="$dir/renders/$(printf '%s_%04d.png' "$stem" "$f")"
        [[ -f "$png" ]] || die "$stem: sph_render wrote no $png"
        label="$(awk -v f="$f" -v fps="$fps" 'BEGIN { printf "t = %.3g s", f / fps }')"
        convert "$png" -fill white -pointsize 14 -annotate +6+18 "$label" "$png.lab.png"
        labelled+=("$png.lab.png")
    done
    out="$images/strip_$stem.png"
    convert "${labelled[@]}" +append -strip "$dir/strip.png"
    if (( $(stat -c %s "$dir/strip.png") > maxBytes )); then
        convert "$dir/strip.png" -colors 255 "$dir/strip.png"
    fi
    mv "$dir/strip.png" "$out.tmp" && mv "$out.tmp" "$out"
    particles="$(tail -n 1 "$dir/frames/$stem.stats.jsonl" \
        | sed 's/.*"particles":\([0-9]*\).*/\1/')"
    say "$stem: $particles particles at the end, sph_sim ${simSeconds} s ->" \
        "docs/images/strip_$stem.png ($(stat -c %s "$out") bytes)"
done
